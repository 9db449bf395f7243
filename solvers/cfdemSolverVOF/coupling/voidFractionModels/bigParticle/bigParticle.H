/*---------------------------------------------------------------------------*\
    cfdemSolverVOF - void fraction model 'bigParticle': the particle smoothed
    over a sphere of radius smoothingRadius, for a particle as large as or
    larger than a cell, or a lone particle that must not see its own cell as
    nearly solid.
\*---------------------------------------------------------------------------*/

#ifndef bigParticleVoidFraction_H
#define bigParticleVoidFraction_H

#include "voidFractionModel.H"

#include <unordered_map>
#include <vector>

namespace Foam
{
namespace voidFractionModels
{

class bigParticle : public voidFractionModel
{
    scalar smoothingRadius_;

    // Cell centres binned on a uniform grid of spacing smoothingRadius
    point origin_;
    label nx_, ny_, nz_;
    std::unordered_map<label, std::vector<label>> bins_;

    label binIndex(label i, label j, label k) const
    {
        return i + nx_*(j + ny_*k);
    }

public:

    TypeName("bigParticle");

    bigParticle
    (
        const fvMesh& mesh,
        const cellLocator& locator,
        const dictionary& coeffs
    );

    scalar stencil(const point&, scalar, label, DynamicList<label>&,
        DynamicList<scalar>&) const override;

    void checkSize(scalar diameter, label centreCell) const override;

    scalar reach(scalar) const override { return smoothingRadius_; }
};

} // End namespace voidFractionModels
} // End namespace Foam

#endif
