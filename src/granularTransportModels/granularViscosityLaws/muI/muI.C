/*---------------------------------------------------------------------------*\
  granularFoam: dense granular flow on OpenFOAM
  SPDX-License-Identifier: GPL-3.0-or-later
\*---------------------------------------------------------------------------*/

#include "muI.H"
#include "granularModel.H"
#include "granularParameters.H"
#include "addToRunTimeSelectionTable.H"

// * * * * * * * * * * * * * * Static Data Members * * * * * * * * * * * * * //

namespace Foam
{
namespace granularViscosityLaws
{
    defineTypeNameAndDebug(muI, 0);

    addToRunTimeSelectionTable
    (
        granularViscosityLaw,
        muI,
        dictionary
    );
}
}


// * * * * * * * * * * * * * Private Member Functions  * * * * * * * * * * * //

Foam::scalar Foam::granularViscosityLaws::muI::readCoeff
(
    const word& name,
    const dictionary& coeffs
)
{
    return granular::readPositive(name, dimless, coeffs).value();
}


// * * * * * * * * * * * * * * * * Constructors  * * * * * * * * * * * * * * //

Foam::granularViscosityLaws::muI::muI
(
    const dictionary& coeffs,
    const granularModel& model
)
:
    granularViscosityLaw(model),
    muS_(0),
    mu2_(0),
    I0_(0),
    rhoS_("rhoS", dimDensity, Zero),
    nuMax_("nuMax", dimViscosity, Zero),
    pMin_("pMin", sqr(dimVelocity), Zero),
    regularised_(false),
    alpha_(0),
    IN_(0),
    A_(0),
    nuRelax_(1),
    nCapped_(0),
    nFloored_(0)
{
    read(coeffs);
}


// * * * * * * * * * * * * * * Member Functions  * * * * * * * * * * * * * * //

Foam::wordList Foam::granularViscosityLaws::muI::keywords() const
{
    return wordList
    ({
        "mu_s", "mu_2", "I0", "rhoS", "nuMax", "pMin", "alpha", "IN",
        "nuRelax"
    });
}


void Foam::granularViscosityLaws::muI::read(const dictionary& coeffs)
{
    granular::checkKeywords(coeffs, keywords());

    muS_ = readCoeff("mu_s", coeffs);
    mu2_ = readCoeff("mu_2", coeffs);
    if (!(mu2_ > muS_))
    {
        FatalIOErrorInFunction(coeffs)
            << "Keyword mu_2 (" << mu2_ << ") must exceed mu_s (" << muS_
            << ")" << nl << "    in dictionary " << coeffs.name() << nl
            << exit(FatalIOError);
    }
    I0_ = readCoeff("I0", coeffs);
    rhoS_ = granular::readPositive("rhoS", dimDensity, coeffs);
    if (rhoS_.value() < model_.rho().value())
    {
        FatalIOErrorInFunction(coeffs)
            << "Keyword rhoS (the grain density, " << rhoS_.value()
            << ") must not be below the bulk density rho ("
            << model_.rho().value() << ")" << nl
            << "    in dictionary " << coeffs.name() << nl
            << exit(FatalIOError);
    }
    nuMax_ = granular::readPositive("nuMax", dimViscosity, coeffs);
    pMin_ = granular::readPositive("pMin", sqr(dimVelocity), coeffs);

    nuRelax_ = granular::readPositiveOrDefault
    (
        "nuRelax", dimless, scalar(1), coeffs
    ).value();
    granular::checkFraction("nuRelax", nuRelax_, coeffs);

    // Barker & Gray's branch: selected by alpha; I_N defaults to I_1^N, the
    // lower end of the well-posed range of Jop's curve
    if (coeffs.found("IN") && !coeffs.found("alpha"))
    {
        FatalIOErrorInFunction(coeffs)
            << "Keyword IN needs alpha (the Barker-Gray regularisation is"
            << " selected by alpha)" << nl
            << "    in dictionary " << coeffs.name() << nl
            << exit(FatalIOError);
    }
    regularised_ = coeffs.found("alpha");
    if (regularised_)
    {
        alpha_ = readCoeff("alpha", coeffs);
        if (!(alpha_ < 2))
        {
            FatalIOErrorInFunction(coeffs)
                << "Keyword alpha (" << alpha_ << ") must be below 2: the"
                << " Barker-Gray branch is well posed as I -> 0 only then"
                << nl << "    in dictionary " << coeffs.name() << nl
                << exit(FatalIOError);
        }
        IN_ =
            coeffs.found("IN")
          ? readCoeff("IN", coeffs)
          : wellPosedLowerI();
        A_ = IN_*Foam::exp(alpha_/sqr(muJop(IN_)));
    }

    Info<< "mu(I): mu_s " << muS_ << " mu_2 " << mu2_ << " I0 " << I0_
        << " rhoS " << rhoS_.value() << " nuMax " << nuMax_.value()
        << " pMin " << pMin_.value();
    if (regularised_)
    {
        Info<< ", Barker-Gray below I = " << IN_ << " (alpha " << alpha_
            << ", A " << A_ << ")";
    }
    if (nuRelax_ < 1)
    {
        Info<< ", nu relaxed by " << nuRelax_ << " (geometric)";
    }
    Info<< endl;
}


Foam::scalar Foam::granularViscosityLaws::muI::wellPosedness
(
    const scalar I
) const
{
    // Barker et al. (J. Fluid Mech. 779, 2015), as used by Barker & Gray
    // (2017): with nu = I mu'(I)/mu(I), the incompressible mu(I) equations
    // are well posed where 4 nu^2 - 4 nu + mu^2 (1 - nu/2)^2 < 0
    const scalar m = muJop(I);
    const scalar dmu = (mu2_ - muS_)*I0_/sqr(I0_ + I);
    const scalar nu = I*dmu/m;
    return 4*sqr(nu) - 4*nu + sqr(m)*sqr(1 - 0.5*nu);
}


Foam::scalar Foam::granularViscosityLaws::muI::wellPosedLowerI() const
{
    // The lower root I_1^N of wellPosedness(I), by bisection between I ~ 0
    // (ill posed: the condition tends to mu_s^2 > 0) and the inertial number
    // of the mean friction angle, tan((atan mu_s + atan mu_2)/2)
    const scalar tanMid =
        Foam::tan(0.5*(Foam::atan(muS_) + Foam::atan(mu2_)));
    scalar lo = 1e-12;
    scalar hi = I0_*(tanMid - muS_)/(mu2_ - tanMid);
    if (!(wellPosedness(hi) < 0))
    {
        FatalErrorInFunction
            << "mu(I) with mu_s " << muS_ << ", mu_2 " << mu2_ << ", I0 "
            << I0_ << " is ill posed at every inertial number; give IN"
            << " (the Barker-Gray joining point) explicitly"
            << exit(FatalError);
    }
    for (label iter = 0; iter < 200 && hi - lo > 1e-12*hi; ++iter)
    {
        const scalar mid = 0.5*(lo + hi);
        if (wellPosedness(mid) < 0)
        {
            hi = mid;
        }
        else
        {
            lo = mid;
        }
    }
    return 0.5*(lo + hi);
}


Foam::scalar Foam::granularViscosityLaws::muI::mu(const scalar I) const
{
    if (regularised_ && I < IN_)
    {
        // I -> 0: log(A/I) -> infinity, mu -> 0
        return I > 0 ? Foam::sqrt(alpha_/Foam::log(A_/I)) : scalar(0);
    }
    return muJop(I);
}


void Foam::granularViscosityLaws::muI::correct(volScalarField& nu)
{
    // Reads the model's shear rate (of the current U) and the solver's p
    const volScalarField& gd = model_.gammaDot();
    const volScalarField& p = model_.p();

    const scalar dp = model_.dp().value();
    const scalar phiS = model_.rho().value()/rhoS_.value();
    const scalar nuMax = nuMax_.value();
    const scalar pMin = pMin_.value();

    label nCapped = 0;
    label nFloored = 0;

    // nu = mu(I) p/|gd| with p >= pMin, and nu <= nuMax: mu p >= nuMax |gd|
    // also covers |gd| = 0
    const auto update = [&]
    (
        const scalarField& gdf,
        const scalarField& pf,
        scalarField& nuf,
        const bool count
    )
    {
        forAll(nuf, i)
        {
            scalar pi = pf[i];
            if (pi < pMin)
            {
                pi = pMin;
                if (count) ++nFloored;
            }
            const scalar I = dp*gdf[i]/Foam::sqrt(pi*phiS);
            const scalar stress = mu(I)*pi;
            scalar nuNew = nuMax;
            if (stress >= nuMax*gdf[i])
            {
                if (count) ++nCapped;
            }
            else
            {
                nuNew = stress/gdf[i];
            }
            // Geometric relaxation towards the new value (nu spans orders
            // of magnitude); none for the first value
            nuf[i] =
                (nuRelax_ < 1 && nuf[i] > 0)
              ? Foam::pow(nuf[i], 1 - nuRelax_)*Foam::pow(nuNew, nuRelax_)
              : nuNew;
        }
    };

    update(gd.primitiveField(), p.primitiveField(), nu.primitiveFieldRef(), true);

    // Boundary faces: the adjacent cell's nu (coupled and constraint
    // patches by their own types).  The wall's own shear rate would let the
    // wall face carry the whole velocity jump, as a mu(I) stress hardly
    // depends on the shear rate: in a plane shear layer started from rest
    // the interior moved at 1e-4 of the wall velocity after 0.5 s
    volScalarField::Boundary& nuBf = nu.boundaryFieldRef();
    forAll(nuBf, patchi)
    {
        fvPatchScalarField& nup = nuBf[patchi];
        if (!nup.coupled() && nup.type() == "calculated")
        {
            nup = nup.patchInternalField();
        }
    }
    nu.correctBoundaryConditions();

    nCapped_ = returnReduce(nCapped, sumOp<label>());
    nFloored_ = returnReduce(nFloored, sumOp<label>());
}


void Foam::granularViscosityLaws::muI::report() const
{
    Info<< "mu(I): cells at nuMax " << nCapped_ << ", cells at pMin "
        << nFloored_ << " (of "
        << returnReduce(model_.U().size(), sumOp<label>()) << ")" << endl;
}


// ************************************************************************* //
