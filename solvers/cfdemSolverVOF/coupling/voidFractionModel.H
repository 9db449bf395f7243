/*---------------------------------------------------------------------------*\
    cfdemSolverVOF - how a particle's volume is shared among the cells.

    Every model returns, for one particle, the local cells it touches and a
    raw weight per cell, and how far from the centre it looks (the ranks
    within that reach hold a copy of the particle). The cloud normalises the
    weights over all ranks, so
    the same stencil spreads the particle volume (void fraction), samples the
    fluid at the particle and returns the drag to the fluid: what the fluid
    loses, the particle gains.

    centre       whole particle in the cell holding its centre
    divided      particle split by sub-volumes over the cells it overlaps
    bigParticle  smoothed over a sphere of radius smoothingRadius (a particle
                 as large as or larger than a cell, or a lone particle that
                 must not see its own cell as nearly solid)
\*---------------------------------------------------------------------------*/

#ifndef voidFractionModel_H
#define voidFractionModel_H

#include "fvMesh.H"
#include "volFields.H"
#include "dictionary.H"
#include "DynamicList.H"
#include "autoPtr.H"

#include "cellLocator.H"

#include <unordered_map>
#include <vector>

namespace Foam
{

class voidFractionModel
{
protected:

    const fvMesh& mesh_;
    const cellLocator& locator_;
    const word name_;

    //- Largest particle diameter / cell size this model tolerates
    scalar maxRatio_;

public:

    voidFractionModel
    (
        const fvMesh& mesh,
        const cellLocator& locator,
        const word& name,
        scalar maxRatio
    );

    virtual ~voidFractionModel() = default;

    //- Select by name from couplingProperties (voidFractionModel <name>;)
    static autoPtr<voidFractionModel> New
    (
        const dictionary& dict,
        const fvMesh& mesh,
        const cellLocator& locator
    );

    const word& name() const { return name_; }

    //- Local cells and raw weights for a particle; centreCell is -1 when
    //  the centre is not on this rank. Returns how far the particle may
    //  move along any axis and keep this stencil (0: it may not)
    virtual scalar stencil
    (
        const point& centre,
        scalar radius,
        label centreCell,
        DynamicList<label>& cells,
        DynamicList<scalar>& weights
    ) const = 0;

    //- Stop with a plain-language message when a particle is too big for
    //  the cell holding its centre
    virtual void checkSize(scalar diameter, label centreCell) const;

    //- How far from the centre the stencil looks for cells
    virtual scalar reach(scalar radius) const = 0;
};


class centreVoidFraction : public voidFractionModel
{
public:

    centreVoidFraction
    (
        const fvMesh& mesh,
        const cellLocator& locator,
        const dictionary& coeffs
    );

    scalar stencil(const point&, scalar, label, DynamicList<label>&,
        DynamicList<scalar>&) const override;

    scalar reach(scalar) const override { return 0; }
};


class dividedVoidFraction : public voidFractionModel
{
    //- Sub-volume centres of a unit sphere (cubic lattice clipped to it)
    List<vector> offsets_;

public:

    dividedVoidFraction
    (
        const fvMesh& mesh,
        const cellLocator& locator,
        const dictionary& coeffs
    );

    scalar stencil(const point&, scalar, label, DynamicList<label>&,
        DynamicList<scalar>&) const override;

    scalar reach(scalar radius) const override { return radius; }
};


class bigParticleVoidFraction : public voidFractionModel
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

    bigParticleVoidFraction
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

} // End namespace Foam

#endif
