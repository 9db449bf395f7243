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

    //- Where a coordinate lies along one axis of the lattice: its cell
    //  index (-1 outside) and its margin along that axis alone (its distance
    //  to the nearer face inside, to the lattice outside; 0 for NaN)
    struct place
    {
        label i;
        scalar margin;
    };

    place placeOn(direction d, scalar x) const
    {
        const scalarList& f = axes_[d].faces;
        const label i = axes_[d].index(x);
        if (i >= 0)
        {
            return {i, min(x - f[i], f[i + 1] - x)};
        }
        const scalar gap = max(f.first() - x, x - f.last());
        return {-1, gap > 0 ? gap : 0};
    }

    //- How far a point placed at a, b, c on the three axes may move along
    //  any axis and keep its cell, or stay outside the lattice. A point
    //  outside along some axis stays outside while it moves less than its
    //  distance to the lattice along the axis where that is largest: the
    //  sub-volume points of a grain at a wall or across the slab's width lie
    //  outside, and a margin of 0 there would rebuild its stencil every step
    static scalar faceMargin(const place& a, const place& b, const place& c)
    {
        scalar inside = GREAT, outside = -1;
        for (const place* q : {&a, &b, &c})
        {
            if (q->i >= 0)
            {
                inside = min(inside, q->margin);
            }
            else
            {
                outside = max(outside, q->margin);
            }
        }
        return outside >= 0 ? outside : inside;
    }

    //- The local cell at lattice indices a, b, c; -1 if none on this rank
    label cellAt(const place& a, const place& b, const place& c) const
    {
        if (a.i < 0 || b.i < 0 || c.i < 0)
        {
            return -1;
        }
        return table_[a.i + axes_[0].cells()*(b.i + axes_[1].cells()*c.i)];
    }

    //- How far p may move along any axis and keep its cell, or stay
    //  outside the lattice (0 off the lattice: no such promise)
    scalar faceMargin(const point& p) const
    {
        if (!lattice_)
        {
            return 0;
        }
        return faceMargin
        (
            placeOn(0, p.x()), placeOn(1, p.y()), placeOn(2, p.z())
        );
    }

    //- Local cell holding p, -1 if none on this rank
    label findCell(const point& p) const
    {
        if (!lattice_)
        {
            return mesh_.findCell(p);
        }
        return cellAt(placeOn(0, p.x()), placeOn(1, p.y()), placeOn(2, p.z()));
    }
};

} // End namespace Foam

#endif
