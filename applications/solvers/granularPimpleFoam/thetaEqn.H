// Granular temperature equation (Artoni et al. 2009, eq. 7), kinematic:
//
//   (3/2)(ddt(theta) + div(phi, theta))
//       = laplacian(dp^2 kPrime, theta) + |gd| (nu |gd| - mu max(p, 0))
//
// Shear heating nu |gd|^2 is explicit.  Frictional cooling mu max(p,0) |gd| is
// implicit, written as (mu max(p,0) |gd|/theta_old) theta, which keeps theta
// positive.  theta is bounded below by thetaMin (documented in
// docs/numerics.md; the number of cells at the floor is reported).
{
    gammaDot = Foam::sqrt(2.0)*mag(symm(fvc::grad(U)));

    const volScalarField nu(laminarTransport.nu());
    const volScalarField heating(nu*sqr(gammaDot));

    fvScalarMatrix thetaEqn
    (
        1.5*(fvm::ddt(theta) + fvm::div(phi, theta) - fvm::Sp(fvc::div(phi), theta))
      - fvm::laplacian(thetaDiffusivity, theta)
     ==
      - fvm::Sp(mu*max(p, dimensionedScalar(p.dimensions(), Zero))*gammaDot/theta, theta)
      + fvOptions(theta)
    );

    if (linearisedHeating)
    {
        // S(theta) ~ S(theta_k) + S'(theta_k)(theta - theta_k), with
        // S' = -S thetaStar/theta^2 <= 0, the derivative of the uncapped
        // exponential also where nu sits at nuMax: with the cap's zero
        // derivative, a cell leaving the cap got the whole of nuMax |gd|^2
        // explicitly and theta jumped past thetaMax in one solve
        // (docs/numerics.md, Finding 15).  At convergence theta = theta_k and
        // the two terms cancel.
        const volScalarField dHeating
        (
            heating*heatingThetaStar/sqr(theta)
        );
        thetaEqn += fvm::Sp(dHeating, theta) - heating - dHeating*theta;
    }
    else
    {
        thetaEqn -= heating;
    }

    thetaEqn.relax();
    fvOptions.constrain(thetaEqn);
    thetaEqn.solve();
    fvOptions.correct(theta);

    // Floor at thetaMin, reported
    label nFloor = 0;
    forAll(theta, celli)
    {
        if (!std::isfinite(theta[celli]))
        {
            FatalErrorInFunction
                << "theta is not finite (" << theta[celli] << ") in cell "
                << celli << " at " << mesh.C()[celli]
                << " at time " << runTime.timeName()
                << exit(FatalError);
        }
        if (theta[celli] < thetaMin.value())
        {
            theta[celli] = thetaMin.value();
            ++nFloor;
        }
    }
    reduce(nFloor, sumOp<label>());

    // Runaway: stop at once, before anything is written at this time
    const scalar thetaPeak = gMax(theta.primitiveField());
    if (thetaPeak > thetaMax.value())
    {
        // Each rank holding a cell above thetaMax says where; then all stop
        const granular::badValue hot = granular::firstBadValue
        (
            theta,
            [&](scalar v) { return v <= thetaMax.value(); }
        );
        if (hot.found && hot.cell >= 0)
        {
            Pout<< "theta = " << hot.value << " > thetaMax ";
            granular::writeWhere(Pout, theta, hot);
            Pout<< " (p = " << p[hot.cell] << ", |gd| = "
                << gammaDot[hot.cell] << ", nu = " << nu[hot.cell] << ")"
                << endl;
        }
        FatalErrorInFunction
            << "theta = " << thetaPeak << " exceeds thetaMax = "
            << thetaMax.value() << " at time " << runTime.timeName() << nl
            << "    (runaway shear heating; see docs/numerics.md)."
            << " The last complete write is kept." << exit(FatalError);
    }
    theta.correctBoundaryConditions();

    Info<< "theta: min " << gMin(theta.primitiveField())
        << " max " << gMax(theta.primitiveField())
        << " cells at thetaMin " << nFloor << endl;
}
