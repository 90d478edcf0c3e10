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
#include "error.H"
#include "stringOps.H"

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

    // Read with the errors thrown, so that a non-number or wrong dimensions
    // are reported with the keyword (OpenFOAM's message names the token)
    dimensionedScalar value(name, dims, Zero);
    string reason;
    {
        const bool throwingError = FatalError.throwExceptions();
        const bool throwingIOerr = FatalIOError.throwExceptions();
        try
        {
            value = dimensionedScalar(name, dims, dict);
        }
        catch (const Foam::error& err)
        {
            reason = stringOps::trimRight(err.message());
        }
        FatalError.throwExceptions(throwingError);
        FatalIOError.throwExceptions(throwingIOerr);
    }

    if (!reason.empty())
    {
        FatalIOErrorInFunction(dict)
            << "Keyword " << name << " must be a number > 0 " << dims
            << ", but its entry cannot be read:" << nl << "    "
            << reason.c_str() << nl
            << "    in dictionary " << dict.name() << nl
            << exit(FatalIOError);
    }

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
