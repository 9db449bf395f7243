#include "bigParticle.H"
#include "addToRunTimeSelectionTable.H"
#include "error.H"

#include <cmath>

namespace Foam
{
namespace voidFractionModels
{

defineTypeNameAndDebug(bigParticle, 0);
addToRunTimeSelectionTable(voidFractionModel, bigParticle, dictionary);


bigParticle::bigParticle
(
    const fvMesh& mesh,
    const cellLocator& locator,
    const dictionary& coeffs
)
:
    voidFractionModel(mesh, locator, typeName, GREAT),
    smoothingRadius_(coeffs.get<scalar>("smoothingRadius"))
{
    const boundBox& bb = mesh.bounds();
    origin_ = bb.min();
    const vector span = bb.span();
    nx_ = max(label(1), label(std::ceil(span.x()/smoothingRadius_)));
    ny_ = max(label(1), label(std::ceil(span.y()/smoothingRadius_)));
    nz_ = max(label(1), label(std::ceil(span.z()/smoothingRadius_)));

    const vectorField& C = mesh.cellCentres();
    forAll(C, celli)
    {
        const vector rel = (C[celli] - origin_)/smoothingRadius_;
        const label i = min(nx_ - 1, label(rel.x()));
        const label j = min(ny_ - 1, label(rel.y()));
        const label k = min(nz_ - 1, label(rel.z()));
        bins_[binIndex(i, j, k)].push_back(celli);
    }
}


scalar bigParticle::stencil
(
    const point& centre,
    scalar radius,
    label centreCell,
    DynamicList<label>& cells,
    DynamicList<scalar>& weights
) const
{
    const scalar R = smoothingRadius_;
    const vector rel = (centre - origin_)/R;
    const label i0 = label(std::floor(rel.x())) - 1;
    const label j0 = label(std::floor(rel.y())) - 1;
    const label k0 = label(std::floor(rel.z())) - 1;
    const vectorField& C = mesh_.cellCentres();
    const scalarField& V = mesh_.V();

    for (label k = max(k0, 0); k <= min(k0 + 2, nz_ - 1); ++k)
    for (label j = max(j0, 0); j <= min(j0 + 2, ny_ - 1); ++j)
    for (label i = max(i0, 0); i <= min(i0 + 2, nx_ - 1); ++i)
    {
        const auto it = bins_.find(binIndex(i, j, k));
        if (it == bins_.end())
        {
            continue;
        }
        for (const label c : it->second)
        {
            const scalar q = magSqr(C[c] - centre)/sqr(R);
            if (q < 1)
            {
                // Smooth compact kernel, weighted by cell volume
                cells.append(c);
                weights.append(pow3(1 - q)*V[c]);
            }
        }
    }
    return 0;   // the weights follow the centre continuously: never reused
}


void bigParticle::checkSize(scalar diameter, label centreCell) const
{
    if (centreCell < 0)
    {
        return;
    }
    const scalar dx = std::cbrt(mesh_.V()[centreCell]);
    if (smoothingRadius_ < max(dx, diameter))
    {
        FatalErrorInFunction
            << "bigParticle smoothingRadius " << smoothingRadius_ << " m must"
            << " be at least the cell size (" << dx << " m) and the particle"
            << " diameter (" << diameter << " m), or a particle would fall"
            << " between cell centres." << exit(FatalError);
    }
}

} // End namespace voidFractionModels
} // End namespace Foam
