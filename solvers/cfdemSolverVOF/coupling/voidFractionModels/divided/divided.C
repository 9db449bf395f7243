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
    if (n < 1 || n > maxPointsPerDiameter)
    {
        FatalIOErrorInFunction(coeffs)
            << "pointsPerDiameter must be 1 to " << maxPointsPerDiameter
            << ", got " << n << exit(FatalIOError);
    }
    coords_.setSize(n);
    forAll(coords_, i)
    {
        coords_[i] = -1 + (2*i + 1.0)/n;
    }
    DynamicList<FixedList<label, 3>> indices;
    for (label i = 0; i < n; ++i)
    {
        for (label j = 0; j < n; ++j)
        {
            for (label k = 0; k < n; ++k)
            {
                if (magSqr(vector(coords_[i], coords_[j], coords_[k])) <= 1)
                {
                    indices.append(FixedList<label, 3>({i, j, k}));
                }
            }
        }
    }
    offsetIndices_.transfer(indices);
    for (direction d = 0; d < 3; ++d)
    {
        used_[d].setSize(n, false);
        for (const FixedList<label, 3>& ijk : offsetIndices_)
        {
            used_[d][ijk[d]] = true;
        }
    }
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
    const scalar centreMargin = locator_.faceMargin(centre);
    scalar margin = centreMargin;
    if (locator_.lattice())
    {
        // Each axis's places, and each its rank among the distinct cell
        // indices along the axis (the indices rise with the coordinate): the
        // points of one bin of ranks share a cell
        const label n = coords_.size();
        cellLocator::place places[3][maxPointsPerDiameter];
        label rank[3][maxPointsPerDiameter];
        label bins[3];
        bool inside = true;
        for (direction d = 0; d < 3; ++d)
        {
            for (label i = 0; i < n; ++i)
            {
                const cellLocator::place& q = places[d][i] =
                    locator_.placeOn(d, centre[d] + radius*coords_[i]);
                rank[d][i] =
                    i == 0 ? 0 : rank[d][i - 1] + (q.i != places[d][i - 1].i);
                if (used_[d][i])
                {
                    inside = inside && q.i >= 0;
                    margin = min(margin, q.margin);
                }
            }
            bins[d] = rank[d][n - 1] + 1;
        }
        // A bin's position in the lists, -1 without a cell here, -2 unseen
        label slot[maxPointsPerDiameter*maxPointsPerDiameter*maxPointsPerDiameter];
        std::fill_n(slot, bins[0]*bins[1]*bins[2], -2);
        scalar pointMargin = GREAT;
        for (const FixedList<label, 3>& ijk : offsetIndices_)
        {
            const cellLocator::place& a = places[0][ijk[0]];
            const cellLocator::place& b = places[1][ijk[1]];
            const cellLocator::place& c = places[2][ijk[2]];
            if (!inside)
            {
                pointMargin = min(pointMargin, cellLocator::faceMargin(a, b, c));
            }
            label& s =
                slot
                [
                    (rank[0][ijk[0]]*bins[1] + rank[1][ijk[1]])*bins[2]
                  + rank[2][ijk[2]]
                ];
            if (s == -2)
            {
                const label cell = locator_.cellAt(a, b, c);
                s = cell < 0 ? -1 : cells.size();
                if (cell >= 0)
                {
                    cells.append(cell);
                    weights.append(1.0);
                }
            }
            else if (s >= 0)
            {
                weights[s] += 1.0;
            }
        }
        // Inside the lattice a point's margin is the least of its places';
        // a point outside along an axis has the margin of its distance out
        return inside ? margin : min(centreMargin, pointMargin);
    }
    for (const FixedList<label, 3>& ijk : offsetIndices_)
    {
        const vector o(coords_[ijk[0]], coords_[ijk[1]], coords_[ijk[2]]);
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
