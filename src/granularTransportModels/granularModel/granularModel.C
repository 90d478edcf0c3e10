/*---------------------------------------------------------------------------*\
  granularFoam: dense granular flow on OpenFOAM
  SPDX-License-Identifier: GPL-3.0-or-later
\*---------------------------------------------------------------------------*/

#include "granularModel.H"
#include "granularParameters.H"
#include "granularFieldChecks.H"
#include "fvCFD.H"
#include "fvOptions.H"

// * * * * * * * * * * * * * * Static Data Members * * * * * * * * * * * * * //

namespace Foam
{
    defineTypeNameAndDebug(granularModel, 0);
}


namespace
{
    // The keywords of the theta equation (only with a law that needs theta)
    const Foam::wordList thetaKeywords
    ({
        "mu", "kPrime", "thetaMin", "thetaMax", "solveTheta",
        "linearisedHeating"
    });

    // Before the first time step a bad theta comes from the initial file:
    // name it in the error message
    void initialFileNote(const Foam::volScalarField& theta)
    {
        const Foam::Time& runTime = theta.time();
        if (runTime.timeIndex() == runTime.startTimeIndex())
        {
            Foam::FatalError
                << Foam::nl << "    in the initial field, file "
                << theta.objectPath();
        }
    }
}


// * * * * * * * * * * * * * Private Member Functions  * * * * * * * * * * * //

void Foam::granularModel::readParameters()
{
    const dictionary& dict = *this;
    const word lawName(law_->type());

    // Every keyword known: a misspelt optional one would fall back to its
    // default without a word
    wordList valid
    ({
        "viscosityLaw", lawName + "Coeffs", "rho", "dp", "writeNu",
        "writeStrainRate"
    });
    if (law_->needsTheta())
    {
        valid.append(thetaKeywords);
    }
    else
    {
        for (const word& key : thetaKeywords)
        {
            if (dict.found(key, keyType::LITERAL))
            {
                FatalIOErrorInFunction(dict)
                    << "Keyword " << key << " belongs to the granular"
                    << " temperature equation, which viscosityLaw " << lawName
                    << " does not have: remove it" << nl
                    << "    in dictionary " << dict.name() << nl
                    << exit(FatalIOError);
            }
        }
    }
    granular::checkKeywords(dict, valid);

    rho_ = granular::readPositive("rho", dimDensity, dict);
    dp_ = granular::readPositive("dp", dimLength, dict);

    if (!law_->needsTheta())
    {
        Info<< "Granular model: rho " << rho_.value() << " dp " << dp_.value()
            << ", viscosity law " << lawName << " (no theta)" << nl << endl;
        return;
    }

    mu_ = granular::readPositive("mu", dimless, dict);
    kPrime_ = granular::readPositive("kPrime", inv(dimTime), dict);
    thetaMin_ = granular::readPositiveOrDefault
    (
        "thetaMin", sqr(dimVelocity), 1e-4, dict
    );
    thetaMax_ = granular::readPositiveOrDefault
    (
        "thetaMax", sqr(dimVelocity), 100, dict
    );
    if (thetaMax_.value() <= thetaMin_.value())
    {
        FatalIOErrorInFunction(dict)
            << "Keyword thetaMax (" << thetaMax_.value()
            << ") must exceed thetaMin (" << thetaMin_.value() << ")" << nl
            << "    in dictionary " << dict.name() << exit(FatalIOError);
    }

    solveTheta_ = dict.lookupOrDefault<bool>("solveTheta", true);
    if (!solveTheta_)
    {
        Info<< "solveTheta false: theta is frozen at its initial field" << nl;
    }

    linearisedHeating_ = dict.lookupOrDefault<bool>("linearisedHeating", false);
    if (linearisedHeating_)
    {
        Info<< "Shear heating Newton-linearised in theta" << nl;
    }

    Info<< "Granular temperature equation: rho " << rho_.value()
        << " dp " << dp_.value() << " mu " << mu_.value()
        << " kPrime " << kPrime_.value() << " thetaMin " << thetaMin_.value()
        << nl << endl;
}


void Foam::granularModel::correctGammaDot(const volTensorField& gradU)
{
    const scalar sqrt2 = Foam::sqrt(2.0);
    scalarField& gd = gammaDot_.primitiveFieldRef();
    const tensorField& gU = gradU.primitiveField();
    forAll(gd, celli)
    {
        gd[celli] = sqrt2*mag(symm(gU[celli]));
    }
    // The boundary values face by face: a field expression made three
    // temporary fields per patch (the wedge patches hold twice as many
    // values as the cells)
    volScalarField::Boundary& gdBf = gammaDot_.boundaryFieldRef();
    forAll(gdBf, patchi)
    {
        scalarField& pgd = gdBf[patchi];
        const tensorField& pgU = gradU.boundaryField()[patchi];
        forAll(pgd, facei)
        {
            pgd[facei] = sqrt2*mag(symm(pgU[facei]));
        }
    }
}


void Foam::granularModel::checkTheta() const
{
    const volScalarField& theta = thetaPtr_();

    // theta > 0 everywhere: cells and boundary faces.  Report the first bad
    // value with its place (a NaN fails the test too).
    const granular::badValue bad =
        granular::firstBadValue(theta, [](scalar v) { return v > 0; });
    if (bad.found)
    {
        FatalErrorInFunction
            << "Field " << theta.name() << " must be > 0 everywhere, but is "
            << bad.value << ' ';
        granular::writeWhere(FatalError, theta, bad);
        FatalError<< " (time " << theta.time().timeName() << ")";
        initialFileNote(theta);
        FatalError<< exit(FatalError);
    }
}


Foam::scalar Foam::granularModel::sourceRelaxationFactor
(
    const bool finalIter
) const
{
    const fvMesh& mesh = U_.mesh();
    const word name(thetaPtr_().name() + (finalIter ? "SourceFinal" : "Source"));
    if (!mesh.relaxEquation(name))
    {
        return 1;
    }
    const scalar factor = mesh.equationRelaxationFactor(name);
    granular::checkFraction
    (
        name,
        factor,
        mesh.solutionDict().subDict("relaxationFactors")
           .optionalSubDict("equations")
    );
    return factor;
}


void Foam::granularModel::solveThetaEqn()
{
    const fvMesh& mesh = U_.mesh();
    const Time& runTime = mesh.time();
    volScalarField& theta = thetaPtr_();
    const volScalarField& p = this->p();
    fv::options& fvOptions(fv::options::New(mesh));

    // The shear rate from grad(U): with fvSolution's cache the gradient
    // that the next momentum equation takes too, computed once per outer
    // corrector.  Field expressions make temporary fields with boundary
    // values (the wedge patches hold twice as many values as the cells), so
    // the sources below are computed in loops (docs/performance.md)
    const tmp<volTensorField> tgradU(fvc::grad(U_));
    correctGammaDot(tgradU());

    // Diffusivity of theta, dp^2 k' [m2/s]
    const dimensionedScalar thetaDiffusivity
    (
        "thetaDiffusivity",
        sqr(dp_)*kPrime_
    );

    // (3/2)(ddt(theta) + div(phi theta) - theta div(phi))
    //   - laplacian(dp^2 k', theta) == Sp theta + Su + fvOptions:
    // the transport terms as fvSchemes selects them (thetaTransport); the
    // sources, with +(3/2) div(phi) in the implicit one, added to the
    // matrix's diagonal and source in place below, without a matrix or a
    // field of their own
    fvScalarMatrix thetaEqn(thetaTransport(thetaDiffusivity));

    // div(phi) as fvc::div(phi) computes it (fvc::surfaceIntegrate: the same
    // sums in the same order), into the cells only
    scalarField divPhi(mesh.nCells(), Zero);
    {
        const labelUList& own = mesh.owner();
        const labelUList& nei = mesh.neighbour();
        const scalarField& phiI = phi_.primitiveField();
        forAll(own, facei)
        {
            divPhi[own[facei]] += phiI[facei];
            divPhi[nei[facei]] -= phiI[facei];
        }
        forAll(mesh.boundary(), patchi)
        {
            const labelUList& faceCells = mesh.boundary()[patchi].faceCells();
            const fvsPatchScalarField& pphi = phi_.boundaryField()[patchi];
            forAll(faceCells, facei)
            {
                divPhi[faceCells[facei]] += pphi[facei];
            }
        }
        divPhi /= mesh.V().field();
    }

    // The sources and their linearisation in one pass over the cells.
    // linearisedHeating: H(theta) ~ H(theta_k) + H'(theta_k)(theta - theta_k),
    // with H' = -H theta_a/theta^2 <= 0 (the law's activation temperature
    // theta_a).  At convergence theta = theta_k and the two parts cancel.
    // With the cooling as in the header, the source is Su + Sp theta with
    //   Sp = -(mu max(p, 0) |gd|/theta_k + H theta_a/theta_k^2),
    //   Su = H + H theta_a/theta_k.
    {
        tmp<scalarField> tThetaA;
        if (linearisedHeating_)
        {
            tThetaA = law_->thetaActivation();
        }
        const scalar beta =
            1/sourceRelaxationFactor
            (
                mesh.data::lookupOrDefault<bool>("finalIteration", false)
            )
          - 1;
        const scalarField& nuI = nu_.primitiveField();
        const scalarField& gd = gammaDot_.primitiveField();
        const scalarField& pI = p.primitiveField();
        const scalarField& th = theta.primitiveField();
        const scalarField& V = mesh.V().field();
        const scalar muV = mu_.value();
        scalarField& diag = thetaEqn.diag();
        scalarField& source = thetaEqn.source();
        forAll(diag, celli)
        {
            const scalar tStar = linearisedHeating_ ? tThetaA()[celli] : 0;
            const scalar heating = nuI[celli]*sqr(gd[celli]);
            const scalar dHeating = heating*tStar/sqr(th[celli]);
            // c: the implicit coefficient of heating and cooling; the
            // source relaxation adds beta c (theta_k - theta)
            const scalar c =
                muV*max(pI[celli], scalar(0))*gd[celli]/th[celli] + dHeating;
            const scalar Sp = -(1 + beta)*c;
            const scalar Su = heating + dHeating*th[celli] + beta*c*th[celli];
            diag[celli] -= V[celli]*(Sp + 1.5*divPhi[celli]);
            source[celli] += V[celli]*Su;
        }
    }
    const bool thetaOptions = fvOptions.appliesToField(theta.name());
    if (thetaOptions)
    {
        thetaEqn -= fvOptions(theta);
    }

    thetaEqn.relax();
    fvOptions.constrain(thetaEqn);
    thetaEqn.solve();
    fvOptions.correct(theta);

    // Floor at thetaMin, reported, with the range after it
    label nFloor = 0;
    scalar thetaLow = GREAT;
    scalar thetaPeak = -GREAT;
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
        if (theta[celli] < thetaMin_.value())
        {
            theta[celli] = thetaMin_.value();
            ++nFloor;
        }
        thetaLow = min(thetaLow, theta[celli]);
        thetaPeak = max(thetaPeak, theta[celli]);
    }
    reduce(nFloor, sumOp<label>());
    reduce(thetaLow, minOp<scalar>());
    reduce(thetaPeak, maxOp<scalar>());

    // Runaway: stop at once, before anything is written at this time
    if (thetaPeak > thetaMax_.value())
    {
        // Each rank holding a cell above thetaMax says where; then all stop
        const scalar thetaMax = thetaMax_.value();
        const granular::badValue hot = granular::firstBadValue
        (
            theta,
            [=](scalar v) { return v <= thetaMax; }
        );
        if (hot.found && hot.cell >= 0)
        {
            Pout<< "theta = " << hot.value << " > thetaMax ";
            granular::writeWhere(Pout, theta, hot);
            Pout<< " (p = " << p[hot.cell] << ", |gd| = "
                << gammaDot_[hot.cell] << ", nu = " << nu_[hot.cell] << ")"
                << endl;
        }
        FatalErrorInFunction
            << "theta = " << thetaPeak << " exceeds thetaMax = "
            << thetaMax << " at time " << runTime.timeName() << nl
            << "    (runaway shear heating; see docs/numerics.md)."
            << " The last complete write is kept." << exit(FatalError);
    }

    // The solve evaluated the boundary conditions with these cell values,
    // unless the floor or an fvOption changed them since
    if (nFloor || thetaOptions)
    {
        theta.correctBoundaryConditions();
    }

    Info<< "theta: min " << thetaLow << " max " << thetaPeak
        << " cells at thetaMin " << nFloor << endl;
}


void Foam::granularModel::correctNu()
{
    if (law_->needsTheta())
    {
        checkTheta();
    }
    else
    {
        // The law reads the shear rate: from the current U
        correctGammaDot(fvc::grad(U_)());
    }
    law_->correct(nu_);
    law_->report();
}


// * * * * * * * * * * * * * * * * Constructors  * * * * * * * * * * * * * * //

Foam::granularModel::granularModel
(
    const volVectorField& U,
    const surfaceScalarField& phi
)
:
    IOdictionary
    (
        IOobject
        (
            "transportProperties",
            U.time().constant(),
            U.db(),
            IOobject::MUST_READ_IF_MODIFIED,
            IOobject::NO_WRITE
        )
    ),
    transportModel(),
    U_(U),
    phi_(phi),
    rho_(granular::readPositive("rho", dimDensity, *this)),
    dp_(granular::readPositive("dp", dimLength, *this)),
    mu_("mu", dimless, Zero),
    kPrime_("kPrime", inv(dimTime), Zero),
    thetaMin_("thetaMin", sqr(dimVelocity), Zero),
    thetaMax_("thetaMax", sqr(dimVelocity), Zero),
    solveTheta_(false),
    linearisedHeating_(false),
    law_(granularViscosityLaw::New(*this, *this)),
    thetaPtr_(),
    gammaDot_
    (
        IOobject
        (
            "gammaDot",
            U.time().timeName(),
            U.mesh(),
            IOobject::NO_READ,
            lookupOrDefault<bool>("writeStrainRate", false)
          ? IOobject::AUTO_WRITE
          : IOobject::NO_WRITE
        ),
        U.mesh(),
        dimensionedScalar(inv(dimTime), Zero)
    ),
    nu_
    (
        IOobject
        (
            "nu",
            U.time().timeName(),
            U.db(),
            IOobject::NO_READ,
            lookupOrDefault<bool>("writeNu", false)
          ? IOobject::AUTO_WRITE
          : IOobject::NO_WRITE
        ),
        U.mesh(),
        dimensionedScalar(dimViscosity, Zero)
    ),
    thetaSchemesReported_(thetaSchemes::unknown)
{
    readParameters();

    if (law_->needsTheta())
    {
        Info<< "Reading field theta\n" << endl;
        thetaPtr_.reset
        (
            new volScalarField
            (
                IOobject
                (
                    "theta",
                    U.time().timeName(),
                    U.mesh(),
                    IOobject::MUST_READ,
                    IOobject::AUTO_WRITE
                ),
                U.mesh()
            )
        );
    }

    correctNu();

    if (law_->needsTheta())
    {
        // A bad source relaxation factor stops the run before the first step
        sourceRelaxationFactor(false);
        sourceRelaxationFactor(true);

        // The initial shear rate (written with writeStrainRate); the theta
        // equation updates it
        correctGammaDot(fvc::grad(U_)());
    }
}


// * * * * * * * * * * * * * * Member Functions  * * * * * * * * * * * * * * //

const Foam::volScalarField& Foam::granularModel::theta() const
{
    if (!thetaPtr_.valid())
    {
        FatalErrorInFunction
            << "The viscosity law " << law_->type() << " has no granular"
            << " temperature" << exit(FatalError);
    }
    return thetaPtr_();
}


const Foam::volScalarField& Foam::granularModel::p() const
{
    const volScalarField* pPtr = U_.db().findObject<volScalarField>("p");
    if (!pPtr)
    {
        FatalErrorInFunction
            << "The granular model needs the physical kinematic pressure p,"
            << " which is not in the registry (is the solver not"
            << " granularPimpleFoam?)" << exit(FatalError);
    }
    return *pPtr;
}


void Foam::granularModel::correct()
{
    if (law_->needsTheta())
    {
        if (solveTheta_)
        {
            solveThetaEqn();
            correctNu();
        }
    }
    else
    {
        correctNu();
    }
}


bool Foam::granularModel::read()
{
    if (regIOobject::read())
    {
        readParameters();
        law_->read(subDict(law_->type() + "Coeffs"));
        return true;
    }
    return false;
}


// ************************************************************************* //
