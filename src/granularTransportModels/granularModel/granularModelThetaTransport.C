/*---------------------------------------------------------------------------*\
  granularFoam: dense granular flow on OpenFOAM
  SPDX-License-Identifier: GPL-3.0-or-later
-------------------------------------------------------------------------------
Description
    The transport part of the theta equation,
        (3/2)(ddt(theta) + div(phi, theta)) - laplacian(D, theta),
    from the fvSchemes-selected operators, or, when fvSchemes selects the
    silo's schemes (Euler or steadyState, Gauss upwind, Gauss linear
    uncorrected) on a static mesh, assembled in one pass over the faces with
    the coefficients those operators give.  The boundary coefficients come
    from the patch fields, as in the operators, so every boundary condition
    and processor patch is treated as they treat it.  With the class's debug
    switch (DebugSwitches { granularModel 1; }) both are built and their
    largest difference is reported.

\*---------------------------------------------------------------------------*/

#include "granularModel.H"
#include "fvCFD.H"

// * * * * * * * * * * * * * * * Local Functions * * * * * * * * * * * * * * //

namespace
{

// Whether the scheme entry is exactly these words (tokens are not consumed)
bool schemeIs
(
    const Foam::ITstream& is,
    std::initializer_list<const char*> words
)
{
    if (is.size() != Foam::label(words.size()))
    {
        return false;
    }
    Foam::label i = 0;
    for (const char* w : words)
    {
        if (!is[i].isWord() || is[i].wordToken() != w)
        {
            return false;
        }
        ++i;
    }
    return true;
}


// The largest |a - b| and the largest |b| so far, into diff and scale
void maxDifference
(
    const Foam::scalarField& a,
    const Foam::scalarField& b,
    Foam::scalar& diff,
    Foam::scalar& scale
)
{
    forAll(a, i)
    {
        diff = Foam::max(diff, Foam::mag(a[i] - b[i]));
        scale = Foam::max(scale, Foam::mag(b[i]));
    }
}

} // End anonymous namespace


// * * * * * * * * * * * * * Private Member Functions  * * * * * * * * * * * //

Foam::granularModel::thetaSchemes Foam::granularModel::thetaSchemesSelected
(
    const dimensionedScalar& diffusivity
) const
{
    const fvMesh& mesh = U_.mesh();
    const word& name = thetaPtr_().name();

    if (mesh.moving())
    {
        return thetaSchemes::general;
    }
    const bool divLap =
        schemeIs
        (
            mesh.divScheme("div(" + phi_.name() + ',' + name + ')'),
            {"Gauss", "upwind"}
        )
     && schemeIs
        (
            mesh.laplacianScheme
            (
                "laplacian(" + diffusivity.name() + ',' + name + ')'
            ),
            {"Gauss", "linear", "uncorrected"}
        );
    if (!divLap)
    {
        return thetaSchemes::general;
    }
    const ITstream& ddt = mesh.ddtScheme("ddt(" + name + ')');
    if (schemeIs(ddt, {"Euler"}))
    {
        return thetaSchemes::euler;
    }
    if (schemeIs(ddt, {"steadyState"}))
    {
        return thetaSchemes::steady;
    }
    return thetaSchemes::general;
}


Foam::tmp<Foam::fvScalarMatrix> Foam::granularModel::thetaTransportGeneral
(
    const dimensionedScalar& diffusivity
) const
{
    const volScalarField& theta = thetaPtr_();
    return
        1.5*(fvm::ddt(theta) + fvm::div(phi_, theta))
      - fvm::laplacian(diffusivity, theta);
}


Foam::tmp<Foam::fvScalarMatrix> Foam::granularModel::thetaTransportAssembled
(
    const dimensionedScalar& diffusivity,
    const bool transient
) const
{
    const fvMesh& mesh = U_.mesh();
    const volScalarField& theta = thetaPtr_();

    tmp<fvScalarMatrix> tEqn
    (
        new fvScalarMatrix(theta, theta.dimensions()*dimVol/dimTime)
    );
    fvScalarMatrix& eqn = tEqn.ref();

    const labelUList& own = mesh.lduAddr().lowerAddr();
    const labelUList& nei = mesh.lduAddr().upperAddr();
    const scalarField& phiI = phi_.primitiveField();
    const scalarField& magSf = mesh.magSf().primitiveField();
    const surfaceScalarField& deltaCoeffs = mesh.nonOrthDeltaCoeffs();
    const scalarField& deltaI = deltaCoeffs.primitiveField();
    const scalar D = diffusivity.value();

    // Interior faces: upwind convection (weight 1 where phi >= 0) and the
    // uncorrected Laplacian, each diagonal summed as lduMatrix::negSumDiag
    // sums it, then combined as (3/2)(ddt + div) - laplacian
    scalarField& lower = eqn.lower();
    scalarField& upper = eqn.upper();
    scalarField divDiag(mesh.nCells(), Zero);
    scalarField lapDiag(mesh.nCells(), Zero);
    forAll(lower, facei)
    {
        const scalar w = phiI[facei] >= 0 ? 1 : 0;
        const scalar divLower = -w*phiI[facei];
        const scalar divUpper = divLower + phiI[facei];
        const scalar lap = deltaI[facei]*(D*magSf[facei]);
        divDiag[own[facei]] -= divLower;
        divDiag[nei[facei]] -= divUpper;
        lapDiag[own[facei]] -= lap;
        lapDiag[nei[facei]] -= lap;
        lower[facei] = 1.5*divLower - lap;
        upper[facei] = 1.5*divUpper - lap;
    }

    // Cells: Euler's rDeltaT V theta_old, or nothing in a steady iteration
    scalarField& diag = eqn.diag();
    scalarField& source = eqn.source();
    const scalarField& V = mesh.V().field();
    if (transient)
    {
        const scalar rDeltaT = 1.0/mesh.time().deltaTValue();
        const scalarField& theta0 = theta.oldTime().primitiveField();
        forAll(diag, celli)
        {
            diag[celli] = 1.5*(rDeltaT*V[celli] + divDiag[celli])
              - lapDiag[celli];
            source[celli] = 1.5*(rDeltaT*theta0[celli]*V[celli]);
        }
    }
    else
    {
        forAll(diag, celli)
        {
            diag[celli] = 1.5*divDiag[celli] - lapDiag[celli];
        }
    }

    // Boundary faces: the patch fields' own coefficients, as the operators
    // take them (the gradient ones with the patch's deltaCoeffs if coupled)
    forAll(theta.boundaryField(), patchi)
    {
        const fvPatchScalarField& ptheta = theta.boundaryField()[patchi];
        const scalarField& pphi = phi_.boundaryField()[patchi];
        const scalarField& pMagSf = mesh.magSf().boundaryField()[patchi];

        scalarField pw(pphi.size());
        forAll(pphi, facei)
        {
            pw[facei] = pphi[facei] >= 0 ? 1 : 0;
        }
        const tmp<scalarField> tGradInt
        (
            ptheta.coupled()
          ? ptheta.gradientInternalCoeffs(deltaCoeffs.boundaryField()[patchi])
          : ptheta.gradientInternalCoeffs()
        );
        const tmp<scalarField> tGradBou
        (
            ptheta.coupled()
          ? ptheta.gradientBoundaryCoeffs(deltaCoeffs.boundaryField()[patchi])
          : ptheta.gradientBoundaryCoeffs()
        );
        const tmp<scalarField> tValInt(ptheta.valueInternalCoeffs(pw));
        const tmp<scalarField> tValBou(ptheta.valueBoundaryCoeffs(pw));
        const scalarField& gradInt = tGradInt();
        const scalarField& gradBou = tGradBou();
        const scalarField& valInt = tValInt();
        const scalarField& valBou = tValBou();

        scalarField& intC = eqn.internalCoeffs()[patchi];
        scalarField& bouC = eqn.boundaryCoeffs()[patchi];
        forAll(intC, facei)
        {
            const scalar pGamma = D*pMagSf[facei];
            intC[facei] = 1.5*(pphi[facei]*valInt[facei])
              - pGamma*gradInt[facei];
            bouC[facei] = 1.5*(-pphi[facei]*valBou[facei])
              + pGamma*gradBou[facei];
        }
    }

    return tEqn;
}


Foam::tmp<Foam::fvScalarMatrix> Foam::granularModel::thetaTransport
(
    const dimensionedScalar& diffusivity
) const
{
    const thetaSchemes schemes = thetaSchemesSelected(diffusivity);
    if (schemes != thetaSchemesReported_)
    {
        Info<< "theta equation: "
            << (
                   schemes == thetaSchemes::general
                 ? "the fvSchemes operators"
                 : "assembled in one pass (the fvSchemes entries are "
                   "Euler or steadyState, Gauss upwind and Gauss linear "
                   "uncorrected)"
               )
            << endl;
        thetaSchemesReported_ = schemes;
    }
    if (schemes == thetaSchemes::general)
    {
        return thetaTransportGeneral(diffusivity);
    }

    tmp<fvScalarMatrix> tEqn
    (
        thetaTransportAssembled(diffusivity, schemes == thetaSchemes::euler)
    );

    if (debug)
    {
        const tmp<fvScalarMatrix> tRef(thetaTransportGeneral(diffusivity));
        const fvScalarMatrix& ref = tRef();
        const fvScalarMatrix& eqn = tEqn();
        scalar diff = 0, scale = 0;
        maxDifference(eqn.lower(), ref.lower(), diff, scale);
        maxDifference(eqn.upper(), ref.upper(), diff, scale);
        maxDifference(eqn.diag(), ref.diag(), diff, scale);
        scalar sourceDiff = 0, sourceScale = 0;
        maxDifference(eqn.source(), ref.source(), sourceDiff, sourceScale);
        forAll(eqn.internalCoeffs(), patchi)
        {
            maxDifference
            (
                eqn.internalCoeffs()[patchi],
                ref.internalCoeffs()[patchi],
                diff,
                scale
            );
            maxDifference
            (
                eqn.boundaryCoeffs()[patchi],
                ref.boundaryCoeffs()[patchi],
                sourceDiff,
                sourceScale
            );
        }
        reduce(diff, maxOp<scalar>());
        reduce(scale, maxOp<scalar>());
        reduce(sourceDiff, maxOp<scalar>());
        reduce(sourceScale, maxOp<scalar>());
        Info<< "theta equation: assembled against the fvSchemes operators:"
            << " coefficients " << diff/max(scale, VSMALL)
            << " sources " << sourceDiff/max(sourceScale, VSMALL)
            << " (largest difference over largest value)" << endl;
    }

    return tEqn;
}


// ************************************************************************* //
