/*---------------------------------------------------------------------------*\
    cfdemSolverVOF - void fraction model 'divided': the particle split into
    the pointsPerDiameter^3 sub-volumes (5 by default) of a lattice clipped to
    the sphere, each in the cell it falls in (d / cell up to 1 by default).

    On a lattice mesh the sub-volume points share their coordinates: n
    values per axis. Each value is placed on its axis once (an index and a
    margin); the points with the same three indices share a cell, found
    once; and inside the lattice the stencil's margin is the least margin
    of the places the points use. Placing each of about 80 points anew cost
    2 x 3 placements a point and a search of the stencil's cells. The cells,
    their weights and their order are the same either way.
\*---------------------------------------------------------------------------*/

#ifndef dividedVoidFraction_H
#define dividedVoidFraction_H

#include "voidFractionModel.H"

namespace Foam
{
namespace voidFractionModels
{

class divided : public voidFractionModel
{
    //- Sub-volume centres of a unit sphere (cubic lattice clipped to it):
    //  the n coordinates of the lattice along an axis, and each centre's
    //  three indices into them
    scalarList coords_;
    List<FixedList<label, 3>> offsetIndices_;
    //- Per axis, whether some offset uses each coordinate
    FixedList<boolList, 3> used_;

public:

    TypeName("divided");

    //- The most pointsPerDiameter (the lattice path's places per axis)
    static const label maxPointsPerDiameter = 16;

    divided
    (
        const fvMesh& mesh,
        const cellLocator& locator,
        const dictionary& coeffs
    );

    scalar stencil(const point&, scalar, label, DynamicList<label>&,
        DynamicList<scalar>&) const override;

    scalar reach(scalar radius) const override { return radius; }
};

} // End namespace voidFractionModels
} // End namespace Foam

#endif
