/*---------------------------------------------------------------------------*\
  granularFoam: dense granular flow on OpenFOAM
  SPDX-License-Identifier: GPL-3.0-or-later
\*---------------------------------------------------------------------------*/

#include "navierSlipFvPatchVectorField.H"
#include "granularParameters.H"
#include "addToRunTimeSelectionTable.H"
#include "volFields.H"
#include "fvcGrad.H"
#include "symmTransformField.H"

// * * * * * * * * * * * * * * * * * * * * * * * * * * * * * * * * * * * * * //

namespace Foam
{
    makePatchTypeField
    (
        fvPatchVectorField,
        navierSlipFvPatchVectorField
    );
}


const Foam::Enum<Foam::navierSlipFvPatchVectorField::slipForm>
Foam::navierSlipFvPatchVectorField::slipFormNames
({
    { slipForm::normalGradient, "normalGradient" },
    { slipForm::fullStrain, "fullStrain" },
});


// * * * * * * * * * * * * * Private Member Functions  * * * * * * * * * * * //

Foam::tmp<Foam::scalarField>
Foam::navierSlipFvPatchVectorField::slipLength() const
{
    tmp<scalarField> tlambda
    (
        slipLength_->value(this->db().time().timeOutputValue())
    );

    if (tlambda().size() && min(tlambda()) < 0)
    {
        FatalErrorInFunction
            << "slipLength must be >= 0 [m]; found " << min(tlambda())
            << " at time " << this->db().time().timeName()
            << " on patch " << this->patch().name()
            << " of field " << this->internalField().name()
            << exit(FatalError);
    }

    return tlambda;
}


Foam::tmp<Foam::vectorField>
Foam::navierSlipFvPatchVectorField::fullStrainCorrection
(
    const scalarField& lambda
) const
{
    const word& UName = this->internalField().name();

    if (!this->db().foundObject<volVectorField>(UName))
    {
        FatalErrorInFunction
            << "form fullStrain needs the volVectorField " << UName
            << " in the registry (patch " << this->patch().name() << ")"
            << exit(FatalError);
    }

    const volVectorField& U = this->db().lookupObject<volVectorField>(UName);

    // Cell-centred gradient in the wall cells; only its tangential
    // derivatives are used, which come from face values along the wall
    const tensorField gradUc
    (
        fvc::grad(U)().boundaryField()[this->patch().index()]
       .patchInternalField()
    );

    const vectorField nHat(this->patch().nf());

    // -lambda (I - nn).(n.grad(U)^T), with n.grad(U)^T = grad(U) & n
    return -lambda*transform(I - sqr(nHat), gradUc & nHat);
}


// * * * * * * * * * * * * * * * * Constructors  * * * * * * * * * * * * * * //

Foam::navierSlipFvPatchVectorField::navierSlipFvPatchVectorField
(
    const fvPatch& p,
    const DimensionedField<vector, volMesh>& iF
)
:
    partialSlipFvPatchVectorField(p, iF),
    slipLength_(),
    form_(slipForm::normalGradient)
{}


Foam::navierSlipFvPatchVectorField::navierSlipFvPatchVectorField
(
    const fvPatch& p,
    const DimensionedField<vector, volMesh>& iF,
    const dictionary& dict
)
:
    partialSlipFvPatchVectorField(p, iF),
    slipLength_(PatchFunction1<scalar>::New(p.patch(), "slipLength", dict)),
    form_
    (
        slipFormNames.lookupOrDefault
        (
            "form",
            dict,
            slipForm::normalGradient
        )
    )
{
    this->patchType() = dict.lookupOrDefault<word>("patchType", word::null);

    // Every keyword known, when slipLength is a value, a table or
    // uniform/nonuniform (the entries of other PatchFunction1 types are not
    // known here): a misspelt form would fall back to its default
    const entry* lambdaEntry = dict.findEntry("slipLength", keyType::LITERAL);
    if (lambdaEntry && lambdaEntry->isStream())
    {
        ITstream& is = lambdaEntry->stream();
        const token first(is);
        is.rewind();
        if
        (
            first.isNumber()
         || (
                first.isWord()
             && wordList({"constant", "uniform", "nonuniform", "table"})
               .found(first.wordToken())
            )
        )
        {
            granular::checkKeywords
            (
                dict,
                {
                    "type", "patchType", "slipLength", "slipLengthCoeffs",
                    "form", "value"
                }
            );
        }
    }

    const scalarField lambda
    (
        slipLength_->value(this->db().time().timeOutputValue())
    );

    if (lambda.size() && min(lambda) < 0)
    {
        FatalIOErrorInFunction(dict)
            << "slipLength must be >= 0 [m]; found " << min(lambda)
            << " on patch " << p.name()
            << " of field " << iF.name()
            << exit(FatalIOError);
    }

    refValue() = Zero;
    valueFraction() = 1.0/(1.0 + lambda*p.deltaCoeffs());

    if (dict.found("value"))
    {
        vectorField::operator=(vectorField("value", dict, p.size()));
    }
    else
    {
        // The normal-gradient value; the fullStrain correction needs the
        // whole field, which does not exist yet
        vectorField::operator=
        (
            (1.0 - valueFraction())
           *transform(I - sqr(p.nf()), this->patchInternalField())
        );
    }
}


Foam::navierSlipFvPatchVectorField::navierSlipFvPatchVectorField
(
    const navierSlipFvPatchVectorField& ptf,
    const fvPatch& p,
    const DimensionedField<vector, volMesh>& iF,
    const fvPatchFieldMapper& mapper
)
:
    partialSlipFvPatchVectorField(ptf, p, iF, mapper),
    slipLength_(ptf.slipLength_.clone(p.patch())),
    form_(ptf.form_)
{}


Foam::navierSlipFvPatchVectorField::navierSlipFvPatchVectorField
(
    const navierSlipFvPatchVectorField& ptf
)
:
    partialSlipFvPatchVectorField(ptf),
    slipLength_(ptf.slipLength_.clone(this->patch().patch())),
    form_(ptf.form_)
{}


Foam::navierSlipFvPatchVectorField::navierSlipFvPatchVectorField
(
    const navierSlipFvPatchVectorField& ptf,
    const DimensionedField<vector, volMesh>& iF
)
:
    partialSlipFvPatchVectorField(ptf, iF),
    slipLength_(ptf.slipLength_.clone(this->patch().patch())),
    form_(ptf.form_)
{}


// * * * * * * * * * * * * * * * Member Functions  * * * * * * * * * * * * * //

void Foam::navierSlipFvPatchVectorField::autoMap
(
    const fvPatchFieldMapper& m
)
{
    partialSlipFvPatchVectorField::autoMap(m);
    slipLength_().autoMap(m);
}


void Foam::navierSlipFvPatchVectorField::rmap
(
    const fvPatchVectorField& ptf,
    const labelList& addr
)
{
    partialSlipFvPatchVectorField::rmap(ptf, addr);

    const navierSlipFvPatchVectorField& nsptf =
        refCast<const navierSlipFvPatchVectorField>(ptf);

    slipLength_().rmap(nsptf.slipLength_(), addr);
}


void Foam::navierSlipFvPatchVectorField::updateCoeffs()
{
    if (updated())
    {
        return;
    }

    const scalarField lambda(slipLength());

    // u_t,wall = lambda*Delta/(1 + lambda*Delta) u_t,cell
    valueFraction() = 1.0/(1.0 + lambda*patch().deltaCoeffs());

    if (form_ == slipForm::fullStrain)
    {
        // u_wall = (1 - f) u_t,cell + f*refValue with
        // refValue = -lambda (I - nn).(grad(U) & n): the explicit part
        refValue() = fullStrainCorrection(lambda);
    }
    else
    {
        refValue() = Zero;
    }

    partialSlipFvPatchVectorField::updateCoeffs();
}


void Foam::navierSlipFvPatchVectorField::write(Ostream& os) const
{
    fvPatchVectorField::write(os);
    slipLength_->writeData(os);
    os.writeEntry("form", slipFormNames[form_]);
    writeEntry("value", os);
}


// ************************************************************************* //
