#include "centre.H"
#include "addToRunTimeSelectionTable.H"
#include "error.H"

#include <cmath>

namespace Foam
{
namespace voidFractionModels
{

defineTypeNameAndDebug(centre, 0);
addToRunTimeSelectionTable(voidFractionModel, centre, dictionary);


centre::centre
(
    const fvMesh& mesh,
    const cellLocator& locator,
    const dictionary& coeffs
)
:
    voidFractionModel
    (
        mesh, locator, typeName,
        coeffs.getOrDefault<scalar>("maxDiameterToCellRatio", 0.35)
    )
{}


scalar centre::stencil
(
    const point& position,
    scalar,
    label centreCell,
    DynamicList<label>& cells,
    DynamicList<scalar>& weights
) const
{
    if (centreCell >= 0)
    {
        cells.append(centreCell);
        weights.append(1.0);
    }
    return locator_.faceMargin(position);
}

} // End namespace voidFractionModels
} // End namespace Foam
