#include "cellLocator.H"

#include <cmath>

namespace Foam
{

cellLocator::cellLocator(const fvMesh& mesh)
:
    mesh_(mesh),
    lattice_(false),
    origin_(Zero),
    invH_(Zero),
    nx_(0),
    ny_(0),
    nz_(0)
{
    string why;
    lattice_ = detect(why);
    if (lattice_)
    {
        Info<< "Cell locator: uniform Cartesian lattice " << nx_ << " x "
            << ny_ << " x " << nz_ << " of ("
            << 1/invH_.x() << " " << 1/invH_.y() << " " << 1/invH_.z()
            << ") m, table lookup" << endl;
    }
    else
    {
        Info<< "Cell locator: mesh.findCell (" << why.c_str() << ")" << endl;
    }
}


bool cellLocator::detect(string& why)
{
    // Relative tolerance on sizes and volumes; lattice offsets in cells
    const scalar tol = 1e-6;
    const scalar offsetTol = 1e-4;

    const pointField& pts = mesh_.points();
    const labelListList& cellPts = mesh_.cellPoints();
    const scalarField& V = mesh_.cellVolumes();

    // Every local cell an axis-aligned box of one size: a cell whose volume
    // equals that of its bounding box fills the box
    bool boxes = true;
    vector h(Zero);
    pointField lower(mesh_.nCells());
    forAll(cellPts, celli)
    {
        const boundBox bb(pts, cellPts[celli], false);
        const vector s = bb.span();
        if (celli == 0)
        {
            h = s;
        }
        const scalar Vbox = s.x()*s.y()*s.z();
        if (mag(s - h) > tol*mag(h) || mag(V[celli] - Vbox) > tol*Vbox)
        {
            boxes = false;
            break;
        }
        lower[celli] = bb.min();
    }
    reduce(boxes, andOp<bool>());
    if (!boxes)
    {
        why = "cells are not all axis-aligned boxes of one size";
        return false;
    }

    // The same size on every rank (a rank may hold no cells)
    const bool any = mesh_.nCells() > 0;
    vector hMin = any ? h : vector::uniform(GREAT);
    vector hMax = any ? h : vector::uniform(-GREAT);
    reduce(hMin, minOp<vector>());
    reduce(hMax, maxOp<vector>());
    if (mag(hMax - hMin) > tol*mag(hMin))
    {
        why = "cell sizes differ between ranks";
        return false;
    }
    h = hMin;

    // Lattice over the global bounding box
    const boundBox global(pts, true);
    origin_ = global.min();
    invH_ = vector(1/h.x(), 1/h.y(), 1/h.z());
    const vector n = cmptMultiply(global.span(), invH_);
    nx_ = label(std::lround(n.x()));
    ny_ = label(std::lround(n.y()));
    nz_ = label(std::lround(n.z()));
    if (mag(n - vector(nx_, ny_, nz_)) > offsetTol)
    {
        why = "the bounding box is not a whole number of cells";
        return false;
    }

    // Dense table; a very sparse lattice (a thin oblique channel) would waste
    // memory, there findCell is the better choice
    const scalar nTable = scalar(nx_)*ny_*nz_;
    const scalar nGlobal = returnReduce(mesh_.nCells(), sumOp<label>());
    if (nTable > 8*nGlobal + 1000)
    {
        why = "cells fill less than 1/8 of their bounding box";
        return false;
    }

    table_.setSize(label(nTable), -1);
    bool aligned = true;
    forAll(lower, celli)
    {
        const vector r = cmptMultiply(lower[celli] - origin_, invH_);
        const label i = label(std::lround(r.x()));
        const label j = label(std::lround(r.y()));
        const label k = label(std::lround(r.z()));
        if
        (
            mag(r - vector(i, j, k)) > offsetTol
         || i < 0 || i >= nx_ || j < 0 || j >= ny_ || k < 0 || k >= nz_
         || table_[i + nx_*(j + ny_*k)] != -1
        )
        {
            aligned = false;
            break;
        }
        table_[i + nx_*(j + ny_*k)] = celli;
    }
    reduce(aligned, andOp<bool>());
    if (!aligned)
    {
        table_.clear();
        why = "cells are not on one lattice";
        return false;
    }
    return true;
}

} // End namespace Foam
