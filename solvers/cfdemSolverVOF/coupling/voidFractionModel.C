#include "voidFractionModel.H"
#include "error.H"

#include <cmath>

namespace Foam
{

voidFractionModel::voidFractionModel
(
    const fvMesh& mesh,
    const cellLocator& locator,
    const word& name,
    scalar maxRatio
)
:
    mesh_(mesh),
    locator_(locator),
    name_(name),
    maxRatio_(maxRatio)
{}


autoPtr<voidFractionModel> voidFractionModel::New
(
    const dictionary& dict,
    const fvMesh& mesh,
    const cellLocator& locator
)
{
    const word model(dict.get<word>("voidFractionModel"));
    const dictionary& coeffs = dict.optionalSubDict(model + "Coeffs");

    if (model == "centre")
    {
        return autoPtr<voidFractionModel>
        (
            new centreVoidFraction(mesh, locator, coeffs)
        );
    }
    if (model == "divided")
    {
        return autoPtr<voidFractionModel>
        (
            new dividedVoidFraction(mesh, locator, coeffs)
        );
    }
    if (model == "bigParticle")
    {
        return autoPtr<voidFractionModel>
        (
            new bigParticleVoidFraction(mesh, locator, coeffs)
        );
    }
    FatalIOErrorInFunction(dict)
        << "Unknown voidFractionModel '" << model << "' in "
        << dict.name() << ". Choose one of: centre, divided, bigParticle."
        << exit(FatalIOError);
    return nullptr;
}


void voidFractionModel::checkSize(scalar diameter, label centreCell) const
{
    if (centreCell < 0)
    {
        return;
    }
    const scalar dx = std::cbrt(mesh_.V()[centreCell]);
    if (diameter > maxRatio_*dx)
    {
        FatalErrorInFunction
            << "A particle of diameter " << diameter << " m sits in a cell of"
            << " size " << dx << " m (ratio " << diameter/dx << "). The '"
            << name_ << "' void fraction model is only valid up to a ratio of "
            << maxRatio_ << ": use a coarser mesh, or the 'divided' or"
            << " 'bigParticle' model, or raise maxDiameterToCellRatio in "
            << name_ << "Coeffs if you accept the error." << exit(FatalError);
    }
}


// * * * * * * * * * * * * * * * * centre  * * * * * * * * * * * * * * * * //

centreVoidFraction::centreVoidFraction
(
    const fvMesh& mesh,
    const cellLocator& locator,
    const dictionary& coeffs
)
:
    voidFractionModel
    (
        mesh, locator, "centre",
        coeffs.getOrDefault<scalar>("maxDiameterToCellRatio", 0.35)
    )
{}


scalar centreVoidFraction::stencil
(
    const point& centre,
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
    return locator_.faceMargin(centre);
}


// * * * * * * * * * * * * * * * * divided * * * * * * * * * * * * * * * * //

dividedVoidFraction::dividedVoidFraction
(
    const fvMesh& mesh,
    const cellLocator& locator,
    const dictionary& coeffs
)
:
    voidFractionModel
    (
        mesh, locator, "divided",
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


scalar dividedVoidFraction::stencil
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


// * * * * * * * * * * * * * * * bigParticle * * * * * * * * * * * * * * * //

bigParticleVoidFraction::bigParticleVoidFraction
(
    const fvMesh& mesh,
    const cellLocator& locator,
    const dictionary& coeffs
)
:
    voidFractionModel(mesh, locator, "bigParticle", GREAT),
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


scalar bigParticleVoidFraction::stencil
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


void bigParticleVoidFraction::checkSize(scalar diameter, label centreCell) const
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

} // End namespace Foam
