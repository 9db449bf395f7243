/*---------------------------------------------------------------------------*\
    cfdemSolverVOF - void fraction model 'centre': the whole particle in the
    cell holding its centre (d / cell up to maxDiameterToCellRatio, 0.35 by
    default).
\*---------------------------------------------------------------------------*/

#ifndef centreVoidFraction_H
#define centreVoidFraction_H

#include "voidFractionModel.H"

namespace Foam
{
namespace voidFractionModels
{

class centre : public voidFractionModel
{
public:

    TypeName("centre");

    centre
    (
        const fvMesh& mesh,
        const cellLocator& locator,
        const dictionary& coeffs
    );

    scalar stencil(const point&, scalar, label, DynamicList<label>&,
        DynamicList<scalar>&) const override;

    scalar reach(scalar) const override { return 0; }
};

} // End namespace voidFractionModels
} // End namespace Foam

#endif
