/*---------------------------------------------------------------------------*\
  granularFoam: dense granular flow on OpenFOAM
\*---------------------------------------------------------------------------*/

#include "granularTemperature.H"
#include "granularParameters.H"
#include "granularFieldChecks.H"
#include "addToRunTimeSelectionTable.H"
#include "transformFvPatchFields.H"
#include "surfaceFields.H"

// * * * * * * * * * * * * * * Static Data Members * * * * * * * * * * * * * //

namespace Foam
{
namespace viscosityModels
{
    defineTypeNameAndDebug(granularTemperature, 0);

    addToRunTimeSelectionTable
    (
        viscosityModel,
        granularTemperature,
        dictionary
    );
}
}


// * * * * * * * * * * * * * Private Member Functions  * * * * * * * * * * * //

void Foam::viscosityModels::granularTemperature::readCoeffs
(
    const dictionary& viscosityProperties
)
{
    const dictionary& coeffs =
        viscosityProperties.optionalSubDict(typeName + "Coeffs");

    dp_ = granular::readPositive("dp", dimLength, viscosityProperties);
    eta0_ = granular::readPositive("eta0", inv(dimTime), coeffs);
    thetaStar_ = granular::readPositive("thetaStar", sqr(dimVelocity), coeffs);
    nuMax_ = granular::readPositive("nuMax", dimViscosity, coeffs);
    thetaName_ = coeffs.lookupOrDefault<word>("thetaName", "theta");
}


namespace
{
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


const Foam::volScalarField&
Foam::viscosityModels::granularTemperature::theta() const
{
    const fvMesh& mesh = U_.mesh();
    const volScalarField* thetaPtr =
        mesh.findObject<volScalarField>(thetaName_);

    if (!thetaPtr)
    {
        FatalErrorInFunction
            << "The granularTemperature viscosity model needs the granular"
            << " temperature field " << thetaName_ << ", which is not in the"
            << " registry of " << mesh.name() << nl
            << "    (is the file " << thetaName_ << " missing from the time"
            << " directory, or is the solver not granularPimpleFoam?)"
            << exit(FatalError);
    }

    const volScalarField& theta = *thetaPtr;

    // theta > 0 everywhere: cells and boundary faces.  Report the first bad
    // value with its place (a NaN fails the test too).
    const granular::badValue bad =
        granular::firstBadValue(theta, [](scalar v) { return v > 0; });
    if (bad.found)
    {
        FatalErrorInFunction
            << "Field " << thetaName_ << " must be > 0 everywhere, but is "
            << bad.value << ' ';
        granular::writeWhere(FatalError, theta, bad);
        FatalError<< " (time " << mesh.time().timeName() << ")";
        initialFileNote(theta);
        FatalError<< exit(FatalError);
    }

    return theta;
}


void Foam::viscosityModels::granularTemperature::calcNu()
{
    // nu = min(dp^2 eta0 exp(thetaStar/theta), nuMax), written as
    // dp^2 eta0 exp(min(thetaStar/theta, log(nuMax/(dp^2 eta0)))):
    // the same number, without overflow in exp for a cold theta.  In place,
    // cells and boundary faces in one pass each (the field expression made
    // four temporary fields per update: docs/performance.md)
    const volScalarField& th = theta();
    const scalar nu0 = sqr(dp_.value())*eta0_.value();
    const scalar maxExponent = Foam::log(nuMax_.value()/nu0);
    const scalar tStar = thetaStar_.value();

    const auto update = [=](const scalarField& t, scalarField& nu)
    {
        forAll(nu, i)
        {
            nu[i] = nu0*Foam::exp(min(tStar/t[i], maxExponent));
        }
    };

    update(th.primitiveField(), nu_.primitiveFieldRef());
    volScalarField::Boundary& nuBf = nu_.boundaryFieldRef();
    forAll(nuBf, patchi)
    {
        fvPatchScalarField& nup = nuBf[patchi];
        if (!nup.coupled() && isA<transformFvPatchScalarField>(nup))
        {
            // wedge, symmetry: a scalar's value is the cell's, as theta's
            // is; copied, the same numbers without an exp per face (a
            // wedge patch has as many faces as the mesh has cells)
            nup.evaluate();
        }
        else
        {
            update(th.boundaryField()[patchi], nup);
        }
    }
}


// * * * * * * * * * * * * * * * * Constructors  * * * * * * * * * * * * * * //

Foam::viscosityModels::granularTemperature::granularTemperature
(
    const word& name,
    const dictionary& viscosityProperties,
    const volVectorField& U,
    const surfaceScalarField& phi
)
:
    viscosityModel(name, viscosityProperties, U, phi),
    dp_("dp", dimLength, Zero),
    eta0_("eta0", inv(dimTime), Zero),
    thetaStar_("thetaStar", sqr(dimVelocity), Zero),
    nuMax_("nuMax", dimViscosity, Zero),
    thetaName_("theta"),
    nu_
    (
        IOobject
        (
            name,
            U_.time().timeName(),
            U_.db(),
            IOobject::NO_READ,
            IOobject::NO_WRITE
        ),
        U_.mesh(),
        dimensionedScalar(dimViscosity, Zero)
    )
{
    readCoeffs(viscosityProperties);

    const dictionary& coeffs =
        viscosityProperties.optionalSubDict(typeName + "Coeffs");
    if (coeffs.lookupOrDefault<bool>("writeNu", false))
    {
        nu_.writeOpt() = IOobject::AUTO_WRITE;
    }

    calcNu();
}


// * * * * * * * * * * * * * * Member Functions  * * * * * * * * * * * * * * //

bool Foam::viscosityModels::granularTemperature::read
(
    const dictionary& viscosityProperties
)
{
    viscosityModel::read(viscosityProperties);
    readCoeffs(viscosityProperties);
    return true;
}


// ************************************************************************* //
