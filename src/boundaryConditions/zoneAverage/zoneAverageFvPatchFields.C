/*---------------------------------------------------------------------------*\
  granularFoam: dense granular flow on OpenFOAM
\*---------------------------------------------------------------------------*/

#include "zoneAverageFvPatchFields.H"
#include "volMesh.H"
#include "addToRunTimeSelectionTable.H"

// * * * * * * * * * * * * * * * * * * * * * * * * * * * * * * * * * * * * * //

namespace Foam
{

// * * * * * * * * * * * * * * * * * * * * * * * * * * * * * * * * * * * * * //

makePatchFields(zoneAverage);

// * * * * * * * * * * * * * * * * * * * * * * * * * * * * * * * * * * * * * //

} // End namespace Foam

// ************************************************************************* //
