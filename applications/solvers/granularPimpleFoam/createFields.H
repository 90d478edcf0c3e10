// granularFoam: dense granular flow on OpenFOAM
// SPDX-License-Identifier: GPL-3.0-or-later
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

// Gravity, absorbed into the modified pressure p_rgh = p - g.(x - x_ref),
// with x_ref at the height constant/hRef (the free surface): required, as a
// missing file would put the free surface silently at 0
#include "readGravitationalAcceleration.H"
{
    IOobject hRefIO
    (
        "hRef",
        runTime.constant(),
        mesh,
        IOobject::MUST_READ,
        IOobject::NO_WRITE
    );
    if (!hRefIO.typeHeaderOk<uniformDimensionedScalarField>(true))
    {
        FatalIOError
        (
            FUNCTION_NAME, __FILE__, __LINE__, hRefIO.objectPath(), -1, -1
        )   << "Missing file " << hRefIO.objectPath() << nl
            << "    (uniformDimensionedScalarField: the height of the free"
            << " surface [m], where p = 0)" << exit(FatalIOError);
    }
}
#include "readhRef.H"
#include "gh.H"

// The physical (kinematic, absolute) pressure p = p_rgh + gh; registered,
// the granular model looks it up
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

// The face flux of the pressure equation at convergence (pEqn.H).  By
// default, as in pimpleFoam, it depends on the U relaxation factor.
// - PIMPLE { relaxationIndependentFlux yes; }: the flux of the unrelaxed
//   momentum equation, independent of the factor (Majumdar's correction);
// - PIMPLE { fluxRelaxationFactor beta; } (0 < beta <= 1): the flux of the
//   momentum equation relaxed by beta, whatever U's own factor, so that a
//   steady iteration can relax U less and keep the steady state of beta.
const bool relaxationIndependentFlux =
    pimple.dict().lookupOrDefault<bool>("relaxationIndependentFlux", false);
if (relaxationIndependentFlux)
{
    Info<< "Face flux independent of the U relaxation factor" << nl;
}
// 0: off
const scalar fluxRelaxationFactor =
    pimple.dict().lookupOrDefault<scalar>("fluxRelaxationFactor", 0);
if (pimple.dict().found("fluxRelaxationFactor"))
{
    granular::checkFraction
    (
        "fluxRelaxationFactor", fluxRelaxationFactor, pimple.dict()
    );
    if (relaxationIndependentFlux)
    {
        FatalIOErrorInFunction(pimple.dict())
            << "Keywords fluxRelaxationFactor and relaxationIndependentFlux"
            << " yes exclude each other: give one" << nl
            << "    in dictionary " << pimple.dict().name()
            << exit(FatalIOError);
    }
    Info<< "Face flux of the momentum equation relaxed by "
        << fluxRelaxationFactor << ", whatever U's relaxation factor" << nl;
}

// PIMPLE { finalSolverOnLastOuter yes; }: p_rgh's "Final" solver settings
// (p_rghFinal) only in the last outer corrector, as U and theta have theirs.
// Off by default: v1912's pimpleFoam selects them in the last inner
// corrector of every outer corrector (pimpleControl::finalInnerIter), so
// that each outer corrector solves p_rgh to p_rghFinal's tolerance.  On,
// the other outer correctors stop at p_rgh's relTol: the tutorial's 0.001
// gives the same steady states with 15-54% fewer p_rgh iterations
// (docs/numerics.md); 0.01 let two of the study's hardest silo cases go
// astray.
const bool finalSolverOnLastOuter =
    pimple.dict().lookupOrDefault<bool>("finalSolverOnLastOuter", false);
if (finalSolverOnLastOuter)
{
    Info<< "p_rgh's final solver settings in the last outer corrector only"
        << nl;
}

label pRefCell = 0;
scalar pRefValue = 0.0;
setRefCell(p, p_rgh, pimple.dict(), pRefCell, pRefValue);
#include "pRefCorrect.H"
mesh.setFluxRequired(p_rgh.name());

// The granular pseudo-fluid: viscosity law, theta and its equation
// (constant/transportProperties; granularModel.H)
granularModel granular(U, phi);

autoPtr<incompressible::turbulenceModel> turbulence
(
    incompressible::turbulenceModel::New(U, phi, granular)
);

// PIMPLE { extrapolation { ... } }: a steady iteration moved on along its
// slowest mode (steadyExtrapolation.H)
steadyExtrapolation extrapolation
(
    mesh,
    pimple.dict(),
    U,
    p_rgh,
    phi,
    granular.hasTheta()
  ? &mesh.lookupObjectRef<volScalarField>(granular.theta().name())
  : nullptr
);

#include "createMRF.H"
#include "createFvOptions.H"

// The initial fields must be finite (a binary file can hold a NaN)
#include "checkFields.H"
