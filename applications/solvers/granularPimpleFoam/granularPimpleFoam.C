/*---------------------------------------------------------------------------*\
  granularFoam: dense granular flow on OpenFOAM
  SPDX-License-Identifier: GPL-3.0-or-later
-------------------------------------------------------------------------------
Application
    granularPimpleFoam

Group
    grpIncompressibleSolvers

Description
    Transient solver for dense granular flow as an incompressible
    pseudo-fluid: pimpleFoam plus gravity, with the viscosity of a granular
    model (Foam::granularModel, src/granularTransportModels).  Its
    run-time selectable viscosity law is either the exponential law of
    Artoni, Santomaso & Canu (Chem. Eng. Sci. 64, 2009), nu = dp^2 eta0
    exp(thetaStar/theta), with the granular temperature theta and its
    transport equation, or the mu(I) rheology (Jop, Forterre & Pouliquen,
    Nature 441, 2006), without theta.

    \verbatim
        div(U) = 0
        ddt(U) + div(U U) = -grad(p_rgh) + div(nu (grad U + grad U^T))
    \endverbatim

    Everything is kinematic (divided by the constant bulk density rho).
    Gravity is absorbed into the modified pressure p_rgh = p - g.(x - x_ref),
    with x_ref at the height hRef (constant/hRef; the free surface), so the
    momentum equation has no body force and hydrostatics is exact.  The
    physical pressure p = p_rgh + gh (kinematic, absolute; p = 0 at the free
    surface) is written and registered: the granular model reads it (the
    frictional cooling of theta, the pressure of mu(I)).

    The pressure-velocity coupling is pimpleFoam's, with its consistent
    (SIMPLEC) form (PIMPLE { consistent yes; }), which this viscous-dominated
    regime needs.  With PIMPLE { relaxationIndependentFlux yes; } the face
    flux of the pressure equation gets Majumdar's correction, so that the
    converged (steady) solution does not depend on the U relaxation factor.
    With PIMPLE { fluxRelaxationFactor beta; } the converged face flux is
    that of the momentum equation relaxed by beta, whatever U's own factor:
    a steady iteration can then relax U less (0.9) and keep the steady state
    of beta (0.7, the tutorial's transient), in fewer iterations
    (docs/performance.md).
    With PIMPLE { finalSolverOnLastOuter yes; } p_rgh is solved with
    p_rghFinal's settings in the last outer corrector only (v1912's
    pimpleFoam, and this solver by default, use them in every outer
    corrector's last pressure corrector); the others stop at p_rgh's
    relTol.  The tutorial uses it with relTol 0.001: the same steady states
    with 15-54% fewer p_rgh iterations (docs/numerics.md); with relTol 0.01
    the outer iteration went astray on two of the hardest silo cases.
    The granular model is corrected (theta solved, then nu updated) in each
    outer corrector after the pressure correctors.  With
    PIMPLE { extrapolation { interval 20; } } a steady iteration is moved on
    to where its slowest mode is heading whenever the last changes of U and
    theta show one mode decaying geometrically (steadyExtrapolation.H): the
    same fixed point in fewer iterations (docs/performance.md).

Usage
    \b granularPimpleFoam [OPTIONS]

    Environment:
      - \par GRANULARFOAM_MALLOC_DEFAULTS
        Set: glibc's allocator as it comes.  Unset (and none of glibc's own
        GLIBC_TUNABLES, MALLOC_*_ set): freed memory is kept for reuse
        instead of being unmapped and faulted in again (granularMalloc.H;
        the log says which).  The results are the same either way.

    PIMPLE keywords (system/fvSolution) besides pimpleFoam's:
    \table
        Property                 | Description              | Required | Default
        relaxationIndependentFlux | face flux of the unrelaxed U equation | no | no
        fluxRelaxationFactor     | face flux of the U equation relaxed by this factor, in (0, 1] | no | U's own factor
        finalSolverOnLastOuter   | p_rghFinal's settings in the last outer corrector only | no | no
        extrapolation            | steady iteration only: move it on along its slowest mode (steadyExtrapolation.H) | no | off
    \endtable
    relaxationIndependentFlux yes and fluxRelaxationFactor exclude each
    other.  A steady iteration (ddtSchemes steadyState, one outer corrector)
    with the steady state of U relaxed by 0.7:
    \verbatim
        PIMPLE
        {
            nOuterCorrectors     1;
            consistent           yes;
            fluxRelaxationFactor 0.7;
        }
        relaxationFactors
        {
            equations { U 0.9; UFinal 0.9; }
        }
    \endverbatim

    Case files:
    \table
        File                        | Contents
        0/U, 0/p_rgh                | initial and boundary conditions
        0/theta                     | the same, for a law with theta
        constant/transportProperties| the granular model (granularModel.H)
        constant/g                  | gravity [m/s2]
        constant/hRef               | free-surface height [m] (required)
        constant/turbulenceProperties | simulationType laminar;
    \endtable

\*---------------------------------------------------------------------------*/

#include "fvCFD.H"
#include "granularModel.H"
#include "turbulentTransportModel.H"
#include "steadyExtrapolation.H"
#include "pimpleControl.H"
#include "fvOptions.H"
#include "uniformDimensionedFields.H"
#include "granularParameters.H"
#include "granularFieldChecks.H"
#include "granularMalloc.H"

// * * * * * * * * * * * * * * * * * * * * * * * * * * * * * * * * * * * * * //

int main(int argc, char *argv[])
{
    // Before anything is allocated: reuse freed memory (granularMalloc.H)
    const char* mallocNote = granular::keepFreedMemory();

    argList::addNote
    (
        "Transient solver for dense granular flow: an incompressible"
        " pseudo-fluid with the viscosity of a granular model (the"
        " exponential law with a granular temperature, or mu(I))."
    );

    #include "postProcess.H"

    #include "addCheckCaseOptions.H"
    #include "setRootCaseLists.H"
    #include "createTime.H"
    #include "createMesh.H"

    Info<< "Memory allocator: " << mallocNote << nl << endl;

    #include "createControl.H"
    #include "createTimeControls.H"
    #include "initContinuityErrs.H"
    #include "createFields.H"
    #include "CourantNo.H"
    #include "setInitialDeltaT.H"

    turbulence->validate();

    // * * * * * * * * * * * * * * * * * * * * * * * * * * * * * * * * * * * //

    Info<< "\nStarting time loop\n" << endl;

    while (runTime.run())
    {
        #include "readTimeControls.H"
        #include "CourantNo.H"
        #include "setDeltaT.H"

        ++runTime;

        Info<< "Time = " << runTime.timeName() << nl << endl;

        // The velocity BCs at the new time (the outlet ramp), before any
        // gradient of U is taken: a cached grad(U) (fvSolution cache) is
        // then recomputed, as the matrix assembly updates them without
        // marking U as changed
        U.correctBoundaryConditions();

        // --- Pressure-velocity PIMPLE corrector loop
        while (pimple.loop())
        {
            #include "UEqn.H"

            // --- Pressure corrector loop
            while (pimple.correct())
            {
                #include "pEqn.H"
            }

            // --- The granular model: theta (if its viscosity law has one),
            // then the viscosity
            granular.correct();
            turbulence->correct();
        }

        // A steady iteration: moved on along its slowest mode when the last
        // changes show one (PIMPLE extrapolation; steadyExtrapolation.H)
        if (extrapolation.correct())
        {
            p == p_rgh + gh;
        }

        #include "checkFields.H"

        runTime.write();

        runTime.printExecutionTime(Info);
    }

    Info<< "End\n" << endl;

    return 0;
}


// ************************************************************************* //
