/*---------------------------------------------------------------------------*\
  granularFoam: dense granular flow on OpenFOAM
  SPDX-License-Identifier: GPL-3.0-or-later
\*---------------------------------------------------------------------------*/

#include "granularSteadyState.H"
#include "granularParameters.H"
#include "fvMesh.H"
#include "volFields.H"
#include "surfaceFields.H"
#include "uniformDimensionedFields.H"
#include "emptyFvPatch.H"
#include "wedgeFvPatch.H"
#include "wallPolyPatch.H"
#include "Time.H"
#include "functionObjectList.H"
#include "timeControlFunctionObject.H"
#include "OStringStream.H"
#include "addToRunTimeSelectionTable.H"

// * * * * * * * * * * * * * * Static Data Members * * * * * * * * * * * * * //

namespace Foam
{
namespace functionObjects
{
namespace runTimeControls
{
    defineTypeNameAndDebug(granularSteadyState, 0);
    addToRunTimeSelectionTable
    (
        runTimeCondition,
        granularSteadyState,
        dictionary
    );
}
}
}


// * * * * * * * * * * * * * Private Member Functions  * * * * * * * * * * * //

const Foam::dictionary&
Foam::functionObjects::runTimeControls::granularSteadyState::functionDict
(
    const word& name,
    const word& fo,
    const word& keyword
) const
{
    const dictionary& functions =
        mesh_.time().controlDict().subDict("functions");

    const entry* ePtr = functions.findEntry(name, keyType::LITERAL);

    if (!ePtr || !ePtr->isDict())
    {
        FatalIOErrorInFunction(dict_)
            << keyword << ": no function object " << name << " in "
            << functions.name() << exit(FatalIOError);
    }

    const dictionary& foDict = ePtr->dict();
    const word foType(foDict.lookupOrDefault<word>("type", word::null));

    if (foType != fo)
    {
        FatalIOErrorInFunction(dict_)
            << keyword << ": function object " << name << " is of type "
            << foType << ", not " << fo << exit(FatalIOError);
    }

    // Its results of this time step: it must execute before this condition
    const wordList order(functions.toc());
    const label foi = order.find(name);
    const label selfi = order.find(state_.name());

    if (selfi >= 0 && foi > selfi)
    {
        FatalIOErrorInFunction(dict_)
            << keyword << ": function object " << name << " comes after "
            << state_.name() << " in " << functions.name() << "; it must"
            << " come before, so that this condition reads its results of"
            << " the same time step" << exit(FatalIOError);
    }

    return foDict;
}


bool Foam::functionObjects::runTimeControls::granularSteadyState::
executedAtChecks
(
    const word& name,
    const dictionary& foDict,
    const word& keyword,
    const bool onCheck
) const
{
    const word control
    (
        foDict.lookupOrDefault<word>("executeControl", "timeStep")
    );
    const label interval
    (
        foDict.lookupOrDefault<label>("executeInterval", 1)
    );

    if (onCheck && control == "none")
    {
        return true;
    }
    if (control != "timeStep" || interval > 1)
    {
        FatalIOErrorInFunction(dict_)
            << keyword << ": function object " << name << " has executeControl "
            << control << " (executeInterval " << interval << "): this"
            << " condition needs its results of every check; give"
            << " executeControl timeStep with executeInterval 1 (the"
            << " default)";
        if (onCheck)
        {
            FatalIOError
                << ", or none (executed by this condition at its checks)";
        }
        FatalIOError<< exit(FatalIOError);
    }
    return false;
}


void Foam::functionObjects::runTimeControls::granularSteadyState::readForces()
{
    const polyBoundaryMesh& pbm = mesh_.boundaryMesh();

    labelList count(pbm.size(), Zero);
    forcesRho_ = -1;
    forcesOnCheck_.clear();

    for (const word& forcesName : forcesNames_)
    {
        const dictionary& fDict = functionDict(forcesName, "forces", "forces");
        if (executedAtChecks(forcesName, fDict, "forces", true))
        {
            forcesOnCheck_.append(forcesName);
        }

        // Kinematic forces times rhoInf (rho rhoInf; the incompressible way)
        const word rhoName(fDict.lookupOrDefault<word>("rho", "rho"));
        if (rhoName != "rhoInf")
        {
            FatalIOErrorInFunction(dict_)
                << "forces: function object " << forcesName << " has rho "
                << rhoName << "; the force balance needs rho rhoInf (the"
                << " incompressible forces, rhoInf times kinematic ones)"
                << exit(FatalIOError);
        }
        const scalar rhoInf = fDict.get<scalar>("rhoInf");
        if (forcesRho_ > 0 && mag(rhoInf - forcesRho_) > SMALL*forcesRho_)
        {
            FatalIOErrorInFunction(dict_)
                << "forces: function object " << forcesName << " has rhoInf "
                << rhoInf << ", the others " << forcesRho_
                << ": the forces must share one density" << exit(FatalIOError);
        }
        if (!(rhoInf > 0))
        {
            FatalIOErrorInFunction(dict_)
                << "forces: function object " << forcesName << " has rhoInf "
                << rhoInf << ": must be > 0" << exit(FatalIOError);
        }
        forcesRho_ = rhoInf;

        const wordReList patchNames(fDict.get<wordReList>("patches"));
        // A name that matches no patch (a typo) would leave its patch out
        // of the balance: named here, in the forces object's dictionary
        for (const wordRe& patchName : patchNames)
        {
            if (pbm.patchSet(wordReList(1, patchName), false, true).empty())
            {
                FatalIOErrorInFunction(fDict)
                    << "patches: " << patchName << " matches no boundary"
                    << " patch of the mesh, which has " << flatOutput(pbm.names())
                    << nl << "    in dictionary " << fDict.name() << nl
                    << exit(FatalIOError);
            }
        }
        const labelHashSet patches(pbm.patchSet(patchNames, false, true));
        for (const label patchi : patches)
        {
            ++count[patchi];
        }
    }

    // Every boundary patch that carries a force, once
    DynamicList<label> taken;
    forAll(pbm, patchi)
    {
        const fvPatch& pp = mesh_.boundary()[patchi];
        const bool carries =
            !pp.coupled() && !isA<emptyFvPatch>(pp) && !isA<wedgeFvPatch>(pp);

        if (carries && count[patchi] != 1)
        {
            FatalIOErrorInFunction(dict_)
                << "forces: the function objects " << forcesNames_
                << " take patch " << pp.name() << ' ' << count[patchi]
                << " times: the force balance needs every boundary patch"
                << " (not coupled, empty or wedge) once" << exit(FatalIOError);
        }
        if (carries)
        {
            taken.append(patchi);
        }
    }
    forcesPatchIDs_.transfer(taken);
}


Foam::vector
Foam::functionObjects::runTimeControls::granularSteadyState::readGravity() const
{
    typedef uniformDimensionedVectorField gType;

    if (const gType* gPtr = mesh_.findObject<gType>("g"))
    {
        return gPtr->value();
    }

    IOobject io
    (
        "g",
        mesh_.time().constant(),
        mesh_,
        IOobject::MUST_READ,
        IOobject::NO_WRITE,
        false
    );
    if (!io.typeHeaderOk<gType>(true))
    {
        FatalIOErrorInFunction(dict_)
            << "forceBalance " << forceBalance_ << " needs gravity, but the"
            << " solver has registered no g and there is no file "
            << io.objectPath() << exit(FatalIOError);
    }
    const vector g = gType(io).value();
    if (mag(g) < VSMALL)
    {
        FatalIOErrorInFunction(dict_)
            << "forceBalance " << forceBalance_ << " needs gravity, but g is "
            << g << " in " << io.objectPath() << exit(FatalIOError);
    }
    return g;
}


void Foam::functionObjects::runTimeControls::granularSteadyState::
executeForces() const
{
    if (forcesOnCheck_.empty())
    {
        return;
    }
    // The time's function object list holds each object, or a timeControl
    // around it when the object's dictionary has execute or write controls
    functionObjectList& functions =
        const_cast<Time&>(mesh_.time()).functionObjects();
    for (const word& forcesName : forcesOnCheck_)
    {
        const label id = functions.findObjectID(forcesName);
        if (id < 0)
        {
            FatalIOErrorInFunction(dict_)
                << "forces: function object " << forcesName << " is not in"
                << " the run's function objects" << exit(FatalIOError);
        }
        functionObject& fo = functions[id];
        if (isA<functionObjects::timeControl>(fo))
        {
            const_cast<functionObject&>
            (
                refCast<functionObjects::timeControl>(fo).filter()
            ).execute();
        }
        else
        {
            fo.execute();
        }
    }
}


Foam::scalar
Foam::functionObjects::runTimeControls::granularSteadyState::forceBalance()
const
{
    // The forces function objects' results of this time step (those with
    // executeControl none executed now)
    executeForces();
    vector F(Zero);
    for (const word& forcesName : forcesNames_)
    {
        for (const char* result : {"normalForce", "tangentialForce", "porousForce"})
        {
            vector value(Zero);
            if (!state_.getObjectResult(forcesName, result, value))
            {
                FatalIOErrorInFunction(dict_)
                    << "forces: function object " << forcesName
                    << " has no result " << result << " (not executed?)"
                    << exit(FatalIOError);
            }
            F += value;
        }
    }
    F /= forcesRho_;

    // The momentum carried out through the boundary, kinematic
    const volVectorField& U = mesh_.lookupObject<volVectorField>(UName_);
    const surfaceScalarField& phi =
        mesh_.lookupObject<surfaceScalarField>(phiName_);

    vector M(Zero);
    for (const label patchi : forcesPatchIDs_)
    {
        M += sum(phi.boundaryField()[patchi]*U.boundaryField()[patchi]);
    }
    reduce(M, sumOp<vector>());

    const vector W = gSum(mesh_.V().field())*g_;

    return ((F + M - W) & W)/max(magSqr(W), VSMALL);
}


bool Foam::functionObjects::runTimeControls::granularSteadyState::notSteady()
{
    // The last time step (as Time::run() tests it): the end time reached,
    // or the run stopped (which sets the end time to now)
    const Time& time = mesh_.time();

    if (time.value() < time.endTime().value() - 0.5*time.deltaTValue())
    {
        return false;
    }

    if (failAtEnd_)
    {
        // What to do next: run on (the results so far are not steady);
        // failAtEnd no only turns this error into a run that ends unsteady
        OStringStream why;
        if (lastCheck_.empty())
        {
            why << "no check: the checks begin at t = " << after_
                << " (after) and come every " << interval_ << " (interval)";
        }
        else
        {
            why << "last check: " << lastCheck_.c_str();
        }
        FatalIOErrorInFunction(dict_)
            << type() << " " << name() << ": the run ended at t = "
            << time.timeName() << " without the steady state ("
            << why.str().c_str() << ").  Its results are not those of a"
            << " steady discharge.  Raise endTime in system/controlDict and"
            << " run on from the last write (startFrom latestTime); with"
            << " failAtEnd no such a run ends without this error, still"
            << " not steady." << exit(FatalIOError);
    }

    Info<< type() << " " << name() << ": the run ended at t = "
        << time.timeName() << " without the steady state" << endl;

    return false;
}


// * * * * * * * * * * * * * * * * Constructors  * * * * * * * * * * * * * * //

Foam::functionObjects::runTimeControls::granularSteadyState::granularSteadyState
(
    const word& name,
    const objectRegistry& obr,
    const dictionary& dict,
    stateFunctionObject& state
)
:
    runTimeCondition(name, obr, dict, state),
    dict_(dict),
    mesh_(refCast<const fvMesh>(obr)),
    wallStressName_(dict.get<word>("wallStress")),
    sigmaNName_(),
    patchIDs_(),
    tolerance_(dict.get<scalar>("tolerance")),
    interval_(dict.get<scalar>("interval")),
    after_(dict.lookupOrDefault<scalar>("after", 0)),
    extrapolate_(dict.lookupOrDefault<bool>("extrapolate", false)),
    forcesNames_(),
    forcesRho_(1),
    forcesPatchIDs_(),
    forceBalance_(dict.lookupOrDefault<scalar>("forceBalance", 0)),
    negativeTolerance_
    (
        dict.lookupOrDefault<scalar>("negativeStressTolerance", 1e-3)
    ),
    failAtEnd_(dict.lookupOrDefault<bool>("failAtEnd", true)),
    UName_(dict.lookupOrDefault<word>("U", "U")),
    phiName_(dict.lookupOrDefault<word>("phi", "phi")),
    g_(Zero),
    refTime_(-1),
    refIndex_(-1),
    ref_(),
    lastChange_(-1),
    lastRatio_(-1),
    ratioFloor_(0),
    settle_(0),
    lastCheck_(),
    restored_(false)
{
    // Every keyword known: a misspelt optional one (extrapolate, failAtEnd)
    // would fall back to its default without a word
    granular::checkKeywords
    (
        dict,
        {
            "type", "active", "groupID", "log", "wallStress", "tolerance",
            "interval", "after", "extrapolate", "forces", "forceBalance",
            "negativeStressTolerance", "failAtEnd", "U", "phi"
        }
    );

    if (!(tolerance_ > 0))
    {
        FatalIOErrorInFunction(dict)
            << "tolerance " << tolerance_ << ": must be > 0 (a fraction of"
            << " the largest sigma_n)" << exit(FatalIOError);
    }
    if (!(interval_ > 0))
    {
        FatalIOErrorInFunction(dict)
            << "interval " << interval_ << ": must be > 0 [s]"
            << exit(FatalIOError);
    }
    if (forceBalance_ < 0)
    {
        FatalIOErrorInFunction(dict)
            << "forceBalance " << forceBalance_ << ": must be >= 0 (a"
            << " fraction of the weight; 0: not checked)" << exit(FatalIOError);
    }
    if (negativeTolerance_ < 0)
    {
        FatalIOErrorInFunction(dict)
            << "negativeStressTolerance " << negativeTolerance_
            << ": must be >= 0 (a fraction of the largest sigma_n)"
            << exit(FatalIOError);
    }

    // The sampled walls and the name of their normal stress field
    const dictionary& wsDict =
        functionDict(wallStressName_, "granularWallStress", "wallStress");
    executedAtChecks(wallStressName_, wsDict, "wallStress", false);
    sigmaNName_ =
        wsDict.lookupOrDefault<word>("normalStressName", "wallNormalStress");

    const polyBoundaryMesh& pbm = mesh_.boundaryMesh();
    labelHashSet walls;
    if (wsDict.found("patches"))
    {
        walls = pbm.patchSet(wsDict.get<wordReList>("patches"), false, true);
    }
    else
    {
        forAll(pbm, patchi)
        {
            if (isA<wallPolyPatch>(pbm[patchi]))
            {
                walls.insert(patchi);
            }
        }
    }
    patchIDs_ = walls.sortedToc();

    if (forceBalance_ > 0)
    {
        forcesNames_ = dict.get<wordList>("forces");
        if (forcesNames_.empty())
        {
            FatalIOErrorInFunction(dict)
                << "forces: empty; forceBalance " << forceBalance_
                << " needs the forces function objects" << exit(FatalIOError);
        }
        readForces();
        g_ = readGravity();
    }

    Info<< "    " << type() << " " << name << ": sigma_n of " << wallStressName_
        << " on";
    for (const label patchi : patchIDs_)
    {
        Info<< ' ' << pbm[patchi].name();
    }
    Info<< ", checked every " << interval_ << " s from t = " << after_;
    if (forceBalance_ > 0)
    {
        Info<< "; forces of " << forcesNames_;
    }
    Info<< endl;
}


void Foam::functionObjects::runTimeControls::granularSteadyState::storeState()
{
    dictionary& dict = conditionDict();
    wordList patches(patchIDs_.size());
    forAll(patchIDs_, i)
    {
        patches[i] = mesh_.boundary()[patchIDs_[i]].name();
    }
    // Every rank's reference, the same on every rank: the properties
    // dictionary is read as a global file (the master's) on a restart
    List<List<scalarField>> refs(Pstream::nProcs());
    refs[Pstream::myProcNo()] = ref_;
    Pstream::gatherList(refs);
    Pstream::scatterList(refs);
    dict.set("patches", patches);
    dict.set("refTime", refTime_);
    dict.set("refIndex", refIndex_);
    dict.set("ref", refs);
    dict.set("lastChange", lastChange_);
    dict.set("lastRatio", lastRatio_);
    dict.set("ratioFloor", ratioFloor_);
    dict.set("settle", settle_);
    dict.set("lastCheck", lastCheck_);
}


void Foam::functionObjects::runTimeControls::granularSteadyState::restoreState()
{
    restored_ = true;
    const dictionary& dict = conditionDict();
    // Asked of every rank before any returns: the reduce below needs them
    // all
    if
    (
        mesh_.data::found("steadyExtrapolation")
     || !returnReduce(dict.found("ref"), orOp<bool>())
    )
    {
        return;
    }

    // The same walls with the same faces on this rank, on every rank, and
    // written by as many ranks
    wordList patches;
    List<scalarField> ref;
    scalar refTime = -1;
    bool same = dict.found("ref");
    if (same)
    {
        patches = dict.get<wordList>("patches");
        const List<List<scalarField>> refs
        (
            dict.get<List<List<scalarField>>>("ref")
        );
        same = refs.size() == Pstream::nProcs();
        if (same)
        {
            ref = refs[Pstream::myProcNo()];
        }
        refTime = dict.get<scalar>("refTime");
        same =
            same
         && patches.size() == patchIDs_.size()
         && ref.size() == patchIDs_.size()
         && refTime >= 0
         && refTime <= mesh_.time().value();
    }
    for (label i = 0; same && i < patchIDs_.size(); ++i)
    {
        const fvPatch& patch = mesh_.boundary()[patchIDs_[i]];
        same = patches[i] == patch.name() && ref[i].size() == patch.size();
    }
    reduce(same, andOp<bool>());
    if (!same)
    {
        Info<< type() << " " << name() << ": the write's state is not of"
            << " these walls; the checks start again" << endl;
        return;
    }

    ref_ = ref;
    refTime_ = refTime;
    refIndex_ = dict.get<label>("refIndex");
    lastChange_ = dict.get<scalar>("lastChange");
    lastRatio_ = dict.get<scalar>("lastRatio");
    ratioFloor_ = dict.get<scalar>("ratioFloor");
    settle_ = dict.get<label>("settle");
    lastCheck_ = dict.get<string>("lastCheck");
    Info<< type() << " " << name() << ": the reference of t = " << refTime_
        << " from the write; the next check at t = " << refTime_ + interval_
        << endl;
}


// * * * * * * * * * * * * * * * Member Functions  * * * * * * * * * * * * * //

bool Foam::functionObjects::runTimeControls::granularSteadyState::apply()
{
    if (!active_)
    {
        return true;
    }

    const Time& time = mesh_.time();
    const scalar t = time.value();
    const scalar halfStep = 0.5*time.deltaTValue();

    if (t < after_ - halfStep)
    {
        return notSteady();
    }

    if (!restored_)
    {
        restoreState();
    }

    const volScalarField& sigmaN =
        mesh_.lookupObject<volScalarField>(sigmaNName_);

    bool steady = false;

    if (refTime_ >= 0)
    {
        if (t - refTime_ < interval_ - halfStep)
        {
            return notSteady();
        }

        // A jump of the steady iteration since the reference: start again
        const label jumpIndex =
            mesh_.data::lookupOrDefault<label>("steadyExtrapolation", -1);
        if (jumpIndex > refIndex_)
        {
            Info<< type() << " " << name() << " steady check: the iteration"
                << " was extrapolated at time index " << jumpIndex
                << " within the last interval; the check starts again"
                << endl;
            // The ratio before the jump is the slowest mode's only if it
            // was not itself taken while settling after an earlier jump
            if (settle_ == 0 && lastRatio_ > 0 && lastRatio_ < 1)
            {
                ratioFloor_ = lastRatio_;
            }
            lastChange_ = -1;
            lastRatio_ = -1;
            refTime_ = -1;
            settle_ = settleChecks_;
        }
    }

    if (refTime_ >= 0)
    {
        // Largest change of sigma_n over the interval, relative to the
        // largest |sigma_n| on the sampled walls; the smallest sigma_n
        scalar maxChange = 0;
        scalar maxSigma = 0;
        scalar minSigma = GREAT;
        vector minAt(Zero);
        forAll(patchIDs_, i)
        {
            const label patchi = patchIDs_[i];
            const scalarField& s = sigmaN.boundaryField()[patchi];
            forAll(s, facei)
            {
                maxChange = max(maxChange, mag(s[facei] - ref_[i][facei]));
                maxSigma = max(maxSigma, mag(s[facei]));
                if (s[facei] < minSigma)
                {
                    minSigma = s[facei];
                    minAt = mesh_.boundary()[patchi].Cf()[facei];
                }
            }
        }
        reduce(maxChange, maxOp<scalar>());
        reduce(maxSigma, maxOp<scalar>());
        {
            // The face centre of the smallest sigma_n, from the rank that
            // holds it
            const scalar localMin = minSigma;
            reduce(minSigma, minOp<scalar>());
            label owner = localMin == minSigma ? Pstream::myProcNo() : labelMax;
            reduce(owner, minOp<label>());
            if (Pstream::myProcNo() != owner)
            {
                minAt = vector::uniform(-GREAT);
            }
            reduce(minAt, maxOp<vector>());
        }
        const scalar change = maxChange/max(maxSigma, VSMALL);
        const scalar minRatio = minSigma/max(maxSigma, VSMALL);

        OStringStream check;
        check
            << "sigma_n changed by " << change << " of its maximum over the"
            << " last " << (t - refTime_) << " s (tolerance " << tolerance_
            << ")";

        steady = change < tolerance_;
        string reason;
        if (extrapolate_)
        {
            // Geometric decay c, c r, c r^2, ...: still to come c r/(1 - r).
            // The larger of the last two ratios: a decay that oscillates (a
            // pair of complex modes) makes the ratio alternate between
            // checks, and the smaller one would promise too little to come
            const scalar raw = lastChange_ > 0 ? change/lastChange_ : -1;
            scalar ratio = raw >= 0 ? max(raw, lastRatio_) : GREAT;
            lastRatio_ = raw;
            if (ratioFloor_ > 0)
            {
                ratio = max(ratio < GREAT ? ratio : 0, ratioFloor_);
            }
            const scalar remaining =
                ratio < 1 ? change*ratio/(1 - ratio) : GREAT;
            check << "; decay ratio ";
            if (ratio < GREAT) { check << ratio; } else { check << "-"; }
            check << ", still to come ";
            if (remaining < GREAT) { check << remaining; } else { check << "-"; }
            steady =
                (steady && remaining < tolerance_)
             || change < 0.01*tolerance_;
        }
        if (forceBalance_ > 0)
        {
            const scalar balance = forceBalance();
            check << "; force balance " << balance << " of the weight";
            if (steady && !(mag(balance) < forceBalance_))
            {
                reason =
                    "force balance above forceBalance "
                  + Foam::name(forceBalance_);
                steady = false;
            }
        }
        if (settle_ > 0)
        {
            --settle_;
            if (steady)
            {
                reason = "settling after the extrapolation";
                steady = false;
            }
        }
        check << "; smallest sigma_n " << minRatio << " of the largest";
        bool tension = false;
        if (steady && minRatio < -negativeTolerance_)
        {
            reason =
                "sigma_n below -negativeStressTolerance "
              + Foam::name(negativeTolerance_) + " of the largest";
            steady = false;
            tension = true;
        }
        if (!reason.empty())
        {
            check << " (" << reason.c_str() << ": not steady)";
        }

        lastCheck_ = check.str();
        lastChange_ = change;

        Info<< type() << " " << name() << " steady check: "
            << lastCheck_.c_str() << endl;

        // Converged, but pulling on a wall: iterating on will not change
        // that.  The state is written for inspection, then the run stops
        // (an error with failAtEnd)
        if (tension)
        {
            Time& runTime = const_cast<Time&>(time);
            if (failAtEnd_)
            {
                runTime.writeNow();
                FatalIOErrorInFunction(dict_)
                    << type() << " " << name() << ": converged at t = "
                    << time.timeName() << " to a state with the wall in"
                    << " tension, sigma_n = " << minSigma << " ("
                    << minRatio << " of the largest |sigma_n|) at " << minAt
                    << ", below -negativeStressTolerance "
                    << negativeTolerance_ << ": not a steady granular"
                    << " discharge (written for inspection; last check: "
                    << lastCheck_.c_str() << ")" << exit(FatalIOError);
            }
            Info<< type() << " " << name() << ": converged at t = "
                << time.timeName() << " with the wall in tension at "
                << minAt << "; written, ending the run (not steady)" << endl;
            runTime.writeAndEnd();
            return false;
        }

        if (steady)
        {
            Info<< type() << " " << name() << ": steady state reached at t = "
                << time.timeName() << "; writing and ending the run" << endl;
            return true;
        }
    }

    // The first reference of a run whose solver extrapolates: the state may
    // be one just after a jump (a restart), so it settles as after one
    if (refIndex_ < 0 && mesh_.data::found("steadyExtrapolation"))
    {
        settle_ = settleChecks_;
    }

    ref_.setSize(patchIDs_.size());
    forAll(patchIDs_, i)
    {
        ref_[i] = sigmaN.boundaryField()[patchIDs_[i]];
    }
    refTime_ = t;
    refIndex_ = time.timeIndex();
    storeState();

    return notSteady();
}


void Foam::functionObjects::runTimeControls::granularSteadyState::write()
{}


// ************************************************************************* //
