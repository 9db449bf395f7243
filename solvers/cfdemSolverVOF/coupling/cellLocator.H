/*---------------------------------------------------------------------------*\
    cfdemSolverVOF - which local cell holds a point, fast on lattice meshes.

    mesh.findCell walks an octree and the cell's tets: with 25k particles and
    ~80 sub-volume points each, per coupling step, that dominates the run.
    The coupled scenes use block meshes of equal axis-aligned boxes (cells
    may be missing: removed by subsetMesh, or on another rank), where a point
    maps to its cell by floor((p - origin)/h) and a table lookup.

    The lattice is detected once at start-up; any other mesh falls back on
    mesh.findCell. Either way a point outside the mesh, in a removed cell or
    in a cell of another rank gives -1. A point on a face between two cells
    goes to the cell on its upper side (one rank only, unlike findCell).
\*---------------------------------------------------------------------------*/

#ifndef cellLocator_H
#define cellLocator_H

#include "fvMesh.H"

namespace Foam
{

class cellLocator
{
    const fvMesh& mesh_;
    bool lattice_;
    point origin_;
    vector invH_;
    label nx_, ny_, nz_;

    //- Lattice index i + nx (j + ny k) -> local cell, -1 if none here
    labelList table_;

    //- Build the table if the mesh is a lattice; else say why not
    bool detect(string& why);

    static label axisIndex(scalar x, scalar x0, scalar invH, label n)
    {
        const scalar s = (x - x0)*invH;
        if (!(s >= 0) || s > n)
        {
            return -1;  // outside (or NaN)
        }
        return min(label(s), n - 1);  // the upper boundary face: last cell
    }

public:

    explicit cellLocator(const fvMesh& mesh);

    //- Whether the lattice lookup is used (else mesh.findCell)
    bool lattice() const { return lattice_; }

    //- How far p may move along any axis without crossing a lattice face,
    //  so that it keeps its cell (0 off the lattice: no such promise)
    scalar faceMargin(const point& p) const
    {
        if (!lattice_)
        {
            return 0;
        }
        scalar m = GREAT;
        for (direction d = 0; d < 3; ++d)
        {
            const scalar s = (p[d] - origin_[d])*invH_[d];
            const scalar f = s - std::floor(s);
            m = min(m, min(f, 1 - f)/invH_[d]);
        }
        return m;
    }

    //- Local cell holding p, -1 if none on this rank
    label findCell(const point& p) const
    {
        if (!lattice_)
        {
            return mesh_.findCell(p);
        }
        const label i = axisIndex(p.x(), origin_.x(), invH_.x(), nx_);
        const label j = axisIndex(p.y(), origin_.y(), invH_.y(), ny_);
        const label k = axisIndex(p.z(), origin_.z(), invH_.z(), nz_);
        if (i < 0 || j < 0 || k < 0)
        {
            return -1;
        }
        return table_[i + nx_*(j + ny_*k)];
    }
};

} // End namespace Foam

#endif
