/*---------------------------------------------------------------------------*\
    cfdemSolverVOF - how a particle's volume is shared among the cells.

    Every model returns, for one particle, the local cells it touches and a
    raw weight per cell, and how far from the centre it looks (the ranks
    within that reach hold a copy of the particle). The cloud normalises the
    weights over all ranks, so
    the same stencil spreads the particle volume (void fraction), samples the
    fluid at the particle and returns the drag to the fluid: what the fluid
    loses, the particle gains.

    The models are chosen at run time (couplingProperties: voidFractionModel
    <name>; its coefficients in <name>Coeffs), one folder each beside this
    one: centre, divided, bigParticle.
\*---------------------------------------------------------------------------*/

#ifndef voidFractionModel_H
#define voidFractionModel_H

#include "fvMesh.H"
#include "volFields.H"
#include "dictionary.H"
#include "DynamicList.H"
#include "autoPtr.H"
#include "runTimeSelectionTables.H"

#include "cellLocator.H"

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

    TypeName("voidFractionModel");

    declareRunTimeSelectionTable
    (
        autoPtr,
        voidFractionModel,
        dictionary,
        (const fvMesh& mesh, const cellLocator& locator, const dictionary& coeffs),
        (mesh, locator, coeffs)
    );

    voidFractionModel
    (
        const fvMesh& mesh,
        const cellLocator& locator,
        const word& name,
        scalar maxRatio
    );

    virtual ~voidFractionModel() = default;

    //- Select by name from couplingProperties (voidFractionModel <name>;),
    //  constructed with the sub-dictionary <name>Coeffs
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

} // End namespace Foam

#endif
