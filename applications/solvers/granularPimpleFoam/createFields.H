// granularPimpleFoam: fields and models

Info<< "Reading field p_rgh\n" << endl;
volScalarField p_rgh
(
    IOobject
    (
        "p_rgh",
        runTime.timeName(),
        mesh,
        IOobject::MUST_READ,
        IOobject::AUTO_WRITE
    ),
    mesh
);

Info<< "Reading field U\n" << endl;
volVectorField U
(
    IOobject
    (
        "U",
        runTime.timeName(),
        mesh,
        IOobject::MUST_READ,
        IOobject::AUTO_WRITE
    ),
    mesh
);

#include "createPhi.H"

Info<< "Reading field theta\n" << endl;
volScalarField theta
(
    IOobject
    (
        "theta",
        runTime.timeName(),
        mesh,
        IOobject::MUST_READ,
        IOobject::AUTO_WRITE
    ),
    mesh
);

// The transport model (granularTemperature looks theta up, so after theta)
singlePhaseTransportModel laminarTransport(U, phi);

autoPtr<incompressible::turbulenceModel> turbulence
(
    incompressible::turbulenceModel::New(U, phi, laminarTransport)
);

// Parameters of the granular temperature equation (constant/transportProperties)
const dictionary& granularDict = laminarTransport;

const dimensionedScalar rho
(
    granular::readPositive("rho", dimDensity, granularDict)
);
const dimensionedScalar dp
(
    granular::readPositive("dp", dimLength, granularDict)
);
const dimensionedScalar mu
(
    granular::readPositive("mu", dimless, granularDict)
);
const dimensionedScalar kPrime
(
    granular::readPositive("kPrime", inv(dimTime), granularDict)
);
// Floor of theta: a documented bound (docs/numerics.md); nu there is at nuMax
const dimensionedScalar thetaMin
(
    granular::readPositiveOrDefault("thetaMin", sqr(dimVelocity), 1e-4, granularDict)
);
// Ceiling of theta: exceeding it is a failure (runaway heating), not a bound
const dimensionedScalar thetaMax
(
    granular::readPositiveOrDefault("thetaMax", sqr(dimVelocity), 100, granularDict)
);
if (thetaMax.value() <= thetaMin.value())
{
    FatalIOErrorInFunction(granularDict)
        << "Keyword thetaMax (" << thetaMax.value() << ") must exceed thetaMin ("
        << thetaMin.value() << ")" << nl << "    in dictionary "
        << granularDict.name() << exit(FatalIOError);
}

// solveTheta false freezes theta at its initial field (then nu is fixed too):
// a creeping-flow mode for start-ups and comparisons, not the full model
const bool solveTheta = granularDict.lookupOrDefault<bool>("solveTheta", true);
if (!solveTheta)
{
    Info<< "solveTheta false: theta is frozen at its initial field" << nl;
}

// Shear heating nu(theta)|gd|^2 in the theta equation: explicit (default), or
// Newton-linearised in theta ("linearisedHeating yes"), using
// dnu/dtheta = -nu thetaStar/theta^2 of the granularTemperature model's
// exponential, also where nu sits at its cap nuMax.  The linearised form makes
// the heating's fall with theta implicit (docs/numerics.md, Findings 11, 15);
// its terms cancel when the outer loop has converged, so the steady state is
// that of the explicit form.
const bool linearisedHeating =
    granularDict.lookupOrDefault<bool>("linearisedHeating", false);
dimensionedScalar heatingThetaStar("thetaStar", sqr(dimVelocity), 0);
if (linearisedHeating)
{
    const word model(granularDict.get<word>("transportModel"));
    if (model != "granularTemperature")
    {
        FatalIOErrorInFunction(granularDict)
            << "linearisedHeating needs transportModel granularTemperature,"
            << " not " << model << nl << "    in dictionary "
            << granularDict.name() << exit(FatalIOError);
    }
    const dictionary& coeffs = granularDict.subDict(model + "Coeffs");
    heatingThetaStar =
        granular::readPositive("thetaStar", sqr(dimVelocity), coeffs);
    Info<< "Shear heating Newton-linearised in theta" << nl;
}

// PIMPLE { relaxationIndependentFlux yes; }: the face flux of the pressure
// equation does not depend on the U relaxation factor at convergence
// (Majumdar's correction; pEqn.H).  Off by default, as in pimpleFoam.
const bool relaxationIndependentFlux =
    pimple.dict().lookupOrDefault<bool>("relaxationIndependentFlux", false);
if (relaxationIndependentFlux)
{
    Info<< "Face flux independent of the U relaxation factor" << nl;
}

// PIMPLE { finalSolverOnLastOuter yes; }: p_rgh's "Final" solver settings
// (p_rghFinal) only in the last outer corrector, as U and theta have theirs.
// Off by default: v1912's pimpleFoam selects them in the last inner
// corrector of every outer corrector (pimpleControl::finalInnerIter), so
// that each outer corrector solves p_rgh to p_rghFinal's tolerance.  On,
// the other outer correctors stop at p_rgh's relTol: the tutorial's 0.001
// gives the same steady states with 15-54% fewer p_rgh iterations
// (docs/numerics.md, Finding 27); 0.01 let two of the study's hardest silo
// cases go astray (Finding 24).
const bool finalSolverOnLastOuter =
    pimple.dict().lookupOrDefault<bool>("finalSolverOnLastOuter", false);
if (finalSolverOnLastOuter)
{
    Info<< "p_rgh's final solver settings in the last outer corrector only"
        << nl;
}

// Diffusivity of theta, dp^2 k' [m2/s]
const dimensionedScalar thetaDiffusivity("thetaDiffusivity", sqr(dp)*kPrime);

Info<< "Granular temperature equation: rho " << rho.value()
    << " dp " << dp.value() << " mu " << mu.value()
    << " kPrime " << kPrime.value() << " thetaMin " << thetaMin.value()
    << nl << endl;

// Initial theta must be positive (also checked by the viscosity model)
if (!(gMin(theta.primitiveField()) > 0))
{
    FatalErrorInFunction
        << "Initial field theta must be > 0 everywhere; its minimum is "
        << gMin(theta.primitiveField()) << nl
        << "    in file " << theta.objectPath() << exit(FatalError);
}

// Shear rate |gd| = sqrt(2)|symm(grad U)|, the heating and cooling rate
volScalarField gammaDot
(
    IOobject
    (
        "gammaDot",
        runTime.timeName(),
        mesh,
        IOobject::NO_READ,
        granularDict.lookupOrDefault<bool>("writeStrainRate", false)
      ? IOobject::AUTO_WRITE
      : IOobject::NO_WRITE
    ),
    Foam::sqrt(2.0)*mag(symm(fvc::grad(U)))
);

// Gravity, absorbed into the modified pressure p_rgh = p - g.(x - x_ref)
#include "readGravitationalAcceleration.H"
#include "readhRef.H"
#include "gh.H"

// The physical (kinematic, absolute) pressure p = p_rgh + gh
volScalarField p
(
    IOobject
    (
        "p",
        runTime.timeName(),
        mesh,
        IOobject::NO_READ,
        IOobject::AUTO_WRITE
    ),
    p_rgh + gh
);

label pRefCell = 0;
scalar pRefValue = 0.0;
setRefCell(p, p_rgh, pimple.dict(), pRefCell, pRefValue);
#include "pRefCorrect.H"
mesh.setFluxRequired(p_rgh.name());

#include "createMRF.H"
#include "createFvOptions.H"

// The initial fields must be finite (a binary file can hold a NaN)
#include "checkFields.H"
