/*---------------------------------------------------------------------------*\
  granularFoam: dense granular flow on OpenFOAM
-------------------------------------------------------------------------------
Description
    Reading checked model parameters: a dimensioned, strictly positive
    dictionary entry.  A missing entry, a non-number, wrong dimensions or a
    value that is not > 0 (zero, negative, NaN) stops with a FatalIOError
    that names the keyword and the dictionary's file.

    Usage (in code):
    \verbatim
        const dimensionedScalar rho
        (
            granular::readPositive("rho", dimDensity, transportProperties)
        );
    \endverbatim
    The entry may be written with or without dimensions:
    \verbatim
        rho     1000;                       // [kg/m3]
        rho     [1 -3 0 0 0 0 0] 1000;
    \endverbatim

\*---------------------------------------------------------------------------*/

#ifndef granularParameters_H
#define granularParameters_H

#include "dimensionedScalar.H"
#include "dictionary.H"

// * * * * * * * * * * * * * * * * * * * * * * * * * * * * * * * * * * * * * //

namespace Foam
{
namespace granular
{

//- Read a dimensioned scalar that must be > 0 (FatalIOError otherwise)
inline dimensionedScalar readPositive
(
    const word& name,
    const dimensionSet& dims,
    const dictionary& dict
)
{
    if (!dict.found(name))
    {
        FatalIOErrorInFunction(dict)
            << "Missing keyword " << name << " " << dims
            << " in dictionary " << dict.name() << nl
            << exit(FatalIOError);
    }

    dimensionedScalar value(name, dims, dict);

    if (!(value.value() > 0))
    {
        FatalIOErrorInFunction(dict)
            << "Keyword " << name << " must be > 0, but is " << value.value()
            << nl << "    in dictionary " << dict.name() << nl
            << exit(FatalIOError);
    }

    return value;
}


//- Read an optional dimensioned scalar that must be > 0 if present
inline dimensionedScalar readPositiveOrDefault
(
    const word& name,
    const dimensionSet& dims,
    const scalar deflt,
    const dictionary& dict
)
{
    if (dict.found(name))
    {
        return readPositive(name, dims, dict);
    }
    return dimensionedScalar(name, dims, deflt);
}

} // End namespace granular
} // End namespace Foam

// * * * * * * * * * * * * * * * * * * * * * * * * * * * * * * * * * * * * * //

#endif

// ************************************************************************* //
