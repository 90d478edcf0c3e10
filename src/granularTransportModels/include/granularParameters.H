/*---------------------------------------------------------------------------*\
  granularFoam: dense granular flow on OpenFOAM
  SPDX-License-Identifier: GPL-3.0-or-later
-------------------------------------------------------------------------------
Description
    Reading checked model parameters: a dimensioned, strictly positive
    dictionary entry.  A missing entry, a non-number, wrong dimensions or a
    value that is not > 0 (zero, negative, NaN) stops with a FatalIOError
    that names the keyword and the dictionary's file; checkFraction does the
    same for a factor outside (0, 1].  checkKeywords stops
    at a keyword that is not among the valid ones, naming it and the closest
    valid keyword.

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
#include "wordList.H"
#include "ListOps.H"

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

//- Stop with a FatalIOError, naming the keyword and the dictionary's file,
//  unless 0 < value <= 1 (a relaxation factor)
inline void checkFraction
(
    const word& name,
    const scalar value,
    const dictionary& dict
)
{
    if (!(value > 0 && value <= 1))
    {
        FatalIOErrorInFunction(dict)
            << "Keyword " << name << " must be in (0, 1], not " << value
            << nl << "    in dictionary " << dict.name() << nl
            << exit(FatalIOError);
    }
}


//- The number of single-character edits that turn a into b (Levenshtein)
inline label editDistance(const std::string& a, const std::string& b)
{
    List<label> prev(b.size() + 1), cur(b.size() + 1);
    forAll(prev, j)
    {
        prev[j] = j;
    }
    for (std::string::size_type i = 0; i < a.size(); ++i)
    {
        cur[0] = i + 1;
        for (std::string::size_type j = 0; j < b.size(); ++j)
        {
            cur[j + 1] = min
            (
                min(prev[j + 1] + 1, cur[j] + 1),
                prev[j] + (a[i] == b[j] ? 0 : 1)
            );
        }
        prev.transfer(cur);
        cur.setSize(b.size() + 1);
    }
    return prev[b.size()];
}


//- Stop with a FatalIOError at the first keyword of dict that is not one of
//  valid, naming it, the closest valid keyword and the file.  A misspelt
//  optional keyword would otherwise be ignored and its default used.
inline void checkKeywords(const dictionary& dict, const wordList& valid)
{
    for (const entry& e : dict)
    {
        const word& key = e.keyword();
        if (key == "FoamFile" || valid.found(key))
        {
            continue;
        }

        word closest;
        label best = labelMax;
        for (const word& v : valid)
        {
            const label d = editDistance(key, v);
            if (d < best)
            {
                best = d;
                closest = v;
            }
        }

        FatalIOErrorInFunction(dict)
            << "Unknown keyword " << key;
        if (closest.size())
        {
            FatalIOError<< " (did you mean " << closest << "?)";
        }
        FatalIOError
            << nl << "    Valid keywords here: " << flatOutput(valid) << nl
            << "    in dictionary " << dict.name() << nl
            << exit(FatalIOError);
    }
}

} // End namespace granular
} // End namespace Foam

// * * * * * * * * * * * * * * * * * * * * * * * * * * * * * * * * * * * * * //

#endif

// ************************************************************************* //
