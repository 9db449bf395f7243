/*---------------------------------------------------------------------------*\
    cfdemSolverVOF - void fraction model 'divided': the particle split into
    the pointsPerDiameter^3 sub-volumes (5 by default) of a lattice clipped to
    the sphere, each in the cell it falls in (d / cell up to 1 by default).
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
    //- Sub-volume centres of a unit sphere (cubic lattice clipped to it)
    List<vector> offsets_;

public:

    TypeName("divided");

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
