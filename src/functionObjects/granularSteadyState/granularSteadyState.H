/*---------------------------------------------------------------------------*\
  granularFoam: dense granular flow on OpenFOAM
  SPDX-License-Identifier: GPL-3.0-or-later
-------------------------------------------------------------------------------
Class
    Foam::functionObjects::runTimeControls::granularSteadyState

Group
    grpUtilitiesFunctionObjects

Description
    A runTimeCondition of OpenFOAM's runTimeControl function object: the
    steady state of a granular flow, from the wall normal stress that a
    granularWallStress function object samples and the forces that
    OpenFOAM's forces function objects compute.

    Every \c interval seconds of simulated time (from \c after on), the
    largest change of sigma_n on the sampled walls since the last check,
    divided by the largest |sigma_n|, is the change c.  The state is
    steady when, at one check, all of these hold:
    - c < tolerance;
    - with \c extrapolate: the change still to come if the changes decay
      geometrically, c r/(1 - r), is below the tolerance too, with r the
      larger of the last two ratios of successive changes (c/c0 and the
      one before; a decay that oscillates makes them alternate) and
      r >= 1 not decaying; or
      c < tolerance/100 on its own.  A slow approach (fine meshes) passes
      the plain test while the profile still has several times the
      tolerance to go;
    - with \c forceBalance > 0: the vertical forces balance the weight,
        \f[
            b = \frac{(F + M - W) \cdot W}{|W|^2},
            \qquad |b| < \mathrm{forceBalance}
        \f]
      with F the total force (pressure, viscous and porous) of the
      \c forces function objects' results of this time step, M the
      momentum carried out through their patches, sum(phi U), and W the
      weight g V (g from constant/g, V the mesh volume), all kinematic:
      F is divided by the forces' rhoInf.  The \c forces objects must take
      every boundary patch (not coupled, empty or wedge ones) once, so that
      F is the force of the material on its whole boundary.  An oscillating
      state whose wall stress happened to change little over one interval
      does not carry the weight and is not steady;
    - no wall normal stress below -negativeStressTolerance times the
      largest |sigma_n|: a steady granular state does not pull on its
      walls.  A state that meets everything else but this has converged
      to something that is not a granular discharge, and iterating on
      would not change it: it is written, and the run stops with an error
      naming the face centre (with failAtEnd no: it ends without one, not
      steady).

    Each check is logged on one line (the change, the decay ratio and the
    change still to come, b, the smallest sigma_n over the largest), and the
    reason when a check that changed little is still not steady.  When the
    state is steady the condition is met: runTimeControl writes and ends
    the run.  With \c failAtEnd (default), a run that reaches its end time
    (or is stopped) without the steady state stops with an error after its
    last write, naming the last check, so that the exit status is not 0.

    A steady iteration extrapolated along its slowest mode (the solver's
    PIMPLE extrapolation, which records the time index of its last jump in
    the mesh's data dictionary as steadyExtrapolation) jumps between two
    iterations: an interval with a jump in it is not a change of the
    iteration, so the check starts again from the state after the jump.
    The decay ratio before the jump, that of the iteration's slowest mode
    (the last one taken from a check that was not itself settling after an
    earlier jump), is then the smallest ratio the change still to come is
    computed with:
    right after a jump the faster modes it excites decay first, and the
    ratio of two changes alone would promise too little still to come.
    Nor is a state steady at the first three checks after a jump: the
    change it excites can pass through a small value before it decays.
    The same holds for the first checks of a run whose solver extrapolates
    (the data dictionary has the keyword from the start): a restart may
    begin just after a jump.

    The condition takes the forces and sigma_n of the current time step:
    the granularWallStress and forces function objects must come before
    the runTimeControl in \c functions and execute in every time step
    (executeControl timeStep, executeInterval 1: the default; checked).  A
    forces object may instead have executeControl none: the condition then
    executes it at each of its checks, and its postProcessing/ file has a
    line per check instead of per time step (a steady iteration, where the
    forces of every iteration cost 6% of the run, uses this).  The reference
    profile and the checks' history are kept with each write (the
    condition's entry in uniform/functionObjects/functionObjectProperties):
    a transient restarted from a write checks on the same times against the
    same reference as the run it continues, serially or on the same number
    of ranks (the entry holds every rank's reference: the file is read as
    the master's).  A write without that state (an older one, or one
    decomposed or reconstructed since, on another number of ranks) and a
    steady iteration that extrapolates start again: the first check is then
    one interval after the restart.

Usage
    Example (system/controlDict), with the function objects it reads:
    \verbatim
    functions
    {
        forcesWalls
        {
            type            forces;
            libs            ("libforces.so");
            patches         (binWall hopperWall);
            rho             rhoInf;
            rhoInf          1;
            CofR            (0 0 0);
        }
        forcesOpen
        {
            $forcesWalls;
            patches         (outlet top);
        }
        wallStress
        {
            type            granularWallStress;
            libs            ("libgranularFunctionObjects.so");
            writeControl    writeTime;
            patches         (binWall hopperWall);
        }
        steadyState
        {
            type            runTimeControl;
            libs            ("libutilityFunctionObjects.so"
                             "libgranularFunctionObjects.so");
            conditions
            {
                steadyDischarge
                {
                    type            granularSteadyState;
                    wallStress      wallStress;
                    forces          (forcesWalls forcesOpen);
                    tolerance       1e-3;
                    interval        20;
                    after           20;
                    extrapolate     yes;
                    forceBalance    0.01;
                }
            }
        }
    }
    \endverbatim

    Where the entries of the condition comprise:
    \table
        Property    | Description                             | Required | Default
        type        | type name: granularSteadyState          | yes      |
        wallStress  | name of the granularWallStress function object | yes |
        tolerance   | largest relative change of sigma_n over an interval | yes |
        interval    | time between the checks [s]             | yes      |
        after       | no check before this time [s]           | no       | 0
        extrapolate | also require the change still to come below tolerance | no | no
        forces      | names of the forces function objects    | if forceBalance > 0 |
        forceBalance | largest |b| (0: not checked)           | no       | 0
        negativeStressTolerance | largest -sigma_n over the largest abs(sigma_n) | no | 1e-3
        failAtEnd   | the end time reached without the steady state is an error | no | yes
        U           | name of the velocity field              | no       | U
        phi         | name of the flux field                  | no       | phi
        log         | log to standard output                  | no       | yes
    \endtable

    Bad settings (a non-positive tolerance or interval, a function object
    that is missing, of another type, listed after the runTimeControl or
    not executed in every time step, or forces that do not take every
    boundary patch once) stop with an error naming the keyword and the
    file.

See also
    Foam::functionObjects::runTimeControls::runTimeControl
    Foam::functionObjects::runTimeControls::runTimeCondition
    Foam::functionObjects::granularWallStress
    Foam::functionObjects::forces

SourceFiles
    granularSteadyState.C

\*---------------------------------------------------------------------------*/

#ifndef functionObjects_runTimeControls_granularSteadyState_H
#define functionObjects_runTimeControls_granularSteadyState_H

#include "runTimeCondition.H"
#include "volFieldsFwd.H"
#include "labelList.H"
#include "scalarField.H"

// * * * * * * * * * * * * * * * * * * * * * * * * * * * * * * * * * * * * * //

namespace Foam
{

class fvMesh;

namespace functionObjects
{
namespace runTimeControls
{

/*---------------------------------------------------------------------------*\
                    Class granularSteadyState Declaration
\*---------------------------------------------------------------------------*/

class granularSteadyState
:
    public runTimeCondition
{
    // Private data

        //- A copy of the condition's dictionary (for the error messages)
        const dictionary dict_;

        //- The mesh
        const fvMesh& mesh_;

        //- Name of the granularWallStress function object
        word wallStressName_;

        //- Name of its normal stress field
        word sigmaNName_;

        //- The walls it samples
        labelList patchIDs_;

        //- Tolerance on the relative change of sigma_n over an interval
        scalar tolerance_;

        //- The interval [s]
        scalar interval_;

        //- No check before this time [s]
        scalar after_;

        //- Also require the extrapolated change still to come
        bool extrapolate_;

        //- Names of the forces function objects
        wordList forcesNames_;

        //- Their rhoInf (the forces are rhoInf times kinematic ones)
        scalar forcesRho_;

        //- Patches the forces function objects take
        labelList forcesPatchIDs_;

        //- The forces function objects with executeControl none, which
        //  this condition executes at its checks
        wordList forcesOnCheck_;

        //- Tolerance on the force balance (0: not checked)
        scalar forceBalance_;

        //- Tolerance on negative sigma_n, relative to the largest
        scalar negativeTolerance_;

        //- Stop with an error at the end time without the steady state
        bool failAtEnd_;

        //- Names of the velocity and flux fields
        word UName_;
        word phiName_;

        //- Gravity [m/s2] (if forceBalance_ > 0)
        vector g_;

        //- Time of the reference profile, -1 if none
        scalar refTime_;

        //- Time index of the reference profile
        label refIndex_;

        //- Reference sigma_n on each sampled wall
        List<scalarField> ref_;

        //- The change over the last interval, -1 if none
        scalar lastChange_;

        //- Ratio c/c0 of the last check's change to the one before (-1:
        //  none)
        scalar lastRatio_;

        //- Smallest decay ratio after a jump of the iteration (0: none)
        scalar ratioFloor_;

        //- Checks after a jump (or the first reference of an extrapolated
        //  run) at which the state is not yet steady
        static const label settleChecks_ = 3;

        //- Checks still to come after a jump before the state may be steady
        label settle_;

        //- The last check, for the message at the end
        string lastCheck_;

        //- Whether the state of a restart was looked for
        bool restored_;


    // Private Member Functions

        //- The dictionary of function object name in controlDict's
        //  functions, checked to be of type fo and to come before this
        //  condition's runTimeControl; keyword: the entry that names it
        const dictionary& functionDict
        (
            const word& name,
            const word& fo,
            const word& keyword
        ) const;

        //- Check that function object name (dictionary foDict) has its
        //  results of every time step: executeControl timeStep with
        //  executeInterval 1 (the default); with onCheck also none (then
        //  this condition executes it at its checks: true)
        bool executedAtChecks
        (
            const word& name,
            const dictionary& foDict,
            const word& keyword,
            const bool onCheck
        ) const;

        //- Read the forces function objects (forcesNames_)
        void readForces();

        //- Execute the forces function objects with executeControl none
        void executeForces() const;

        //- Gravity: the registered g, else constant/g
        vector readGravity() const;

        //- The vertical force balance b
        scalar forceBalance() const;

        //- At the end time without the steady state: error or message
        bool notSteady();

        //- The reference and the check history into the condition's
        //  dictionary, which the write times keep
        //  (uniform/functionObjects/functionObjectProperties)
        void storeState();

        //- At the first check of a run: the state of the write it started
        //  from, if that has one for these walls and the solver does not
        //  extrapolate (a steady iteration settles after a restart instead)
        void restoreState();

        //- No copy construct
        granularSteadyState(const granularSteadyState&) = delete;

        //- No copy assignment
        void operator=(const granularSteadyState&) = delete;


public:

    //- Runtime type information
    TypeName("granularSteadyState");


    // Constructors

        //- Construct from components
        granularSteadyState
        (
            const word& name,
            const objectRegistry& obr,
            const dictionary& dict,
            stateFunctionObject& state
        );


    //- Destructor
    virtual ~granularSteadyState() = default;


    // Member Functions

        //- Check; true when the state is steady
        virtual bool apply();

        //- Write (nothing: the state is kept in memory)
        virtual void write();
};


// * * * * * * * * * * * * * * * * * * * * * * * * * * * * * * * * * * * * * //

} // End namespace runTimeControls
} // End namespace functionObjects
} // End namespace Foam

// * * * * * * * * * * * * * * * * * * * * * * * * * * * * * * * * * * * * * //

#endif

// ************************************************************************* //
