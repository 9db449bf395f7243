#include "divided.H"
#include "addToRunTimeSelectionTable.H"
#include "error.H"

#include <cmath>

namespace Foam
{
namespace voidFractionModels
{

defineTypeNameAndDebug(divided, 0);
addToRunTimeSelectionTable(voidFractionModel, divided, dictionary);


divided::divided
(
    const fvMesh& mesh,
    const cellLocator& locator,
    const dictionary& coeffs
)
:
    voidFractionModel
    (
        mesh, locator, typeName,
        coeffs.getOrDefault<scalar>("maxDiameterToCellRatio", 1.0)
    )
{
    // n^3 lattice of equal sub-volumes; keep those whose centre is inside
    const label n = coeffs.getOrDefault<label>("pointsPerDiameter", 5);
    DynamicList<vector> pts;
    for (label i = 0; i < n; ++i)
    {
        for (label j = 0; j < n; ++j)
        {
            for (label k = 0; k < n; ++k)
            {
                const vector o
                (
                    -1 + (2*i + 1.0)/n, -1 + (2*j + 1.0)/n, -1 + (2*k + 1.0)/n
                );
                if (magSqr(o) <= 1)
                {
                    pts.append(o);
                }
            }
        }
    }
    offsets_.transfer(pts);
}


scalar divided::stencil
(
    const point& centre,
    scalar radius,
    label centreCell,
    DynamicList<label>& cells,
    DynamicList<scalar>& weights
) const
{
    // Cells of earlier particles precede ours in the lists: search ours only
    const label first = cells.size();
    scalar margin = locator_.faceMargin(centre);
    for (const vector& o : offsets_)
    {
        const point p(centre + radius*o);
        margin = min(margin, locator_.faceMargin(p));
        const label c = locator_.findCell(p);
        if (c < 0)
        {
            continue;
        }
        label at = -1;
        for (label k = first; k < cells.size() && at < 0; ++k)
        {
            if (cells[k] == c)
            {
                at = k;
            }
        }
        if (at < 0)
        {
            cells.append(c);
            weights.append(1.0);
        }
        else
        {
            weights[at] += 1.0;
        }
    }
    return margin;
}

} // End namespace voidFractionModels
} // End namespace Foam
