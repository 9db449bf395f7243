/*---------------------------------------------------------------------------*\
    cfdemSolverVOF - which local cell holds a point, fast on lattice meshes.

    mesh.findCell walks an octree and the cell's tets: with 25k particles and
    ~80 sub-volume points each, per coupling step, that dominates the run.
    The coupled scenes use block meshes of axis-aligned boxes on one
    rectilinear lattice: each axis has its own list of face coordinates, equal
    spacing or graded (a tank's far end; cells may be missing: removed by
    subsetMesh, or on another rank). A point maps to its cell by an index per
    axis and a table lookup: floor((x - x0)/h) over the axis's leading run of
    equal cells (where the grains are), a binary search beyond it.

    The lattice is detected once at start-up; any other mesh falls back on
    mesh.findCell. Either way a point outside the mesh, in a removed cell or
    in a cell of another rank gives -1. A point on a face between two cells
    goes to the cell on its upper side (one rank only, unlike findCell).
\*---------------------------------------------------------------------------*/

#ifndef cellLocator_H
#define cellLocator_H

#include "fvMesh.H"

#include <algorithm>
#include <cmath>

namespace Foam
{

class cellLocator
{
    //- One axis of the lattice: its face coordinates, the first nUniform
    //  cells of size h from faces[0]
    struct axis
    {
        scalarList faces;
        label nUniform = 0;
        scalar invH = 0;

        label cells() const { return faces.size() - 1; }

        //- Cell index of x along the axis, -1 outside (or NaN)
        label index(scalar x) const
        {
            const label n = cells();
            const scalar s = (x - faces[0])*invH;
            if (!(s >= 0) || !(x <= faces[n]))
            {
                return -1;
            }
            if (s < nUniform)
            {
                return min(label(s), n - 1);
            }
            // Beyond the equal cells: the last face at or below x
            const label i = label
            (
                std::upper_bound(faces.cbegin() + nUniform, faces.cend(), x)
              - faces.cbegin()
            ) - 1;
            return min(i, n - 1);  // the upper boundary face: last cell
        }
    };

    const fvMesh& mesh_;
    bool lattice_;
    axis axes_[3];

    //- Lattice index i + nx (j + ny k) -> local cell, -1 if none here
    labelList table_;

    //- Build the axes and the table if the mesh is a lattice; else say why not
    bool detect(string& why);

public:

    explicit cellLocator(const fvMesh& mesh);

    //- Whether the lattice lookup is used (else mesh.findCell)
    bool lattice() const { return lattice_; }

    //- How far p may move along any axis and keep its cell, or stay
    //  outside the lattice (0 off the lattice: no such promise). A point
    //  outside along some axis stays outside while it moves less than its
    //  distance to the lattice along the axis where that is largest: the
    //  sub-volume points of a grain at a wall or across the slab's width lie
    //  outside, and a margin of 0 there would rebuild its stencil every step
    scalar faceMargin(const point& p) const
    {
        if (!lattice_)
        {
            return 0;
        }
        scalar inside = GREAT, outside = -1;
        for (direction d = 0; d < 3; ++d)
        {
            const scalarList& f = axes_[d].faces;
            const label i = axes_[d].index(p[d]);
            if (i >= 0)
            {
                inside = min(inside, min(p[d] - f[i], f[i + 1] - p[d]));
            }
            else
            {
                const scalar gap = max(f.first() - p[d], p[d] - f.last());
                outside = max(outside, gap > 0 ? gap : 0);  // 0 for NaN
            }
        }
        return outside >= 0 ? outside : inside;
    }

    //- Local cell holding p, -1 if none on this rank
    label findCell(const point& p) const
    {
        if (!lattice_)
        {
            return mesh_.findCell(p);
        }
        const label i = axes_[0].index(p.x());
        const label j = axes_[1].index(p.y());
        const label k = axes_[2].index(p.z());
        if (i < 0 || j < 0 || k < 0)
        {
            return -1;
        }
        return table_[i + axes_[0].cells()*(j + axes_[1].cells()*k)];
    }
};

} // End namespace Foam

#endif
