// Granular temperature equation (Artoni et al. 2009, eq. 7), kinematic:
//
//   (3/2)(ddt(theta) + div(phi, theta))
//       = laplacian(dp^2 kPrime, theta) + |gd| (nu |gd| - mu max(p, 0))
//
// Shear heating nu |gd|^2 is explicit (or Newton-linearised in theta).
// Frictional cooling mu max(p,0) |gd| is implicit, written as
// (mu max(p,0) |gd|/theta_old) theta, which keeps theta positive.  theta is
// bounded below by thetaMin (documented in docs/numerics.md; the number of
// cells at the floor is reported).
{
    // The shear rate, the sources and their linearisation in one pass over
    // the cells (as field expressions each made a temporary field with its
    // boundary values, and the wedge patches hold twice as many values as
    // the cells: docs/performance.md)
    const tmp<volTensorField> tgradU(fvc::grad(U));
    const volTensorField& gradU = tgradU();
    {
        const scalar sqrt2 = Foam::sqrt(2.0);
        scalarField& gd = gammaDot.primitiveFieldRef();
        const tensorField& gU = gradU.primitiveField();
        forAll(gd, celli)
        {
            gd[celli] = sqrt2*mag(symm(gU[celli]));
        }
        volScalarField::Boundary& gdBf = gammaDot.boundaryFieldRef();
        forAll(gdBf, patchi)
        {
            gdBf[patchi] = sqrt2*mag(symm(gradU.boundaryField()[patchi]));
        }
    }

    // linearisedHeating: H(theta) ~ H(theta_k) + H'(theta_k)(theta - theta_k),
    // with H' = -H thetaStar/theta^2 <= 0, the derivative of the uncapped
    // exponential also where nu sits at nuMax: with the cap's zero
    // derivative, a cell leaving the cap got the whole of nuMax |gd|^2
    // explicitly and theta jumped past thetaMax in one solve
    // (docs/numerics.md, Finding 15).  At convergence theta = theta_k and the
    // two parts cancel.  With the cooling as in the header, the source is
    // Su + Sp theta with
    //   Sp = -(mu max(p, 0) |gd|/theta_k + H thetaStar/theta_k^2),
    //   Su = H + H thetaStar/theta_k.
    const tmp<volScalarField> tnu(laminarTransport.nu());
    volScalarField::Internal thetaSp
    (
        IOobject("thetaSp", runTime.timeName(), mesh),
        mesh,
        dimensionedScalar(inv(dimTime), Zero)
    );
    volScalarField::Internal thetaSu
    (
        IOobject("thetaSu", runTime.timeName(), mesh),
        mesh,
        dimensionedScalar(theta.dimensions()/dimTime, Zero)
    );
    {
        const scalarField& nuI = tnu().primitiveField();
        const scalarField& gd = gammaDot.primitiveField();
        const scalarField& pI = p.primitiveField();
        const scalarField& th = theta.primitiveField();
        const scalar muV = mu.value();
        const scalar tStar = linearisedHeating ? heatingThetaStar.value() : 0;
        forAll(thetaSp, celli)
        {
            const scalar heating = nuI[celli]*sqr(gd[celli]);
            const scalar dHeating = heating*tStar/sqr(th[celli]);
            thetaSp[celli] =
              - muV*max(pI[celli], scalar(0))*gd[celli]/th[celli] - dHeating;
            thetaSu[celli] = heating + dHeating*th[celli];
        }
    }

    fvScalarMatrix thetaEqn
    (
        1.5*(fvm::ddt(theta) + fvm::div(phi, theta) - fvm::Sp(fvc::div(phi), theta))
      - fvm::laplacian(thetaDiffusivity, theta)
     ==
        fvm::Sp(thetaSp, theta)
      + thetaSu
      + fvOptions(theta)
    );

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
                << gammaDot[hot.cell] << ", nu = " << tnu()[hot.cell] << ")"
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
