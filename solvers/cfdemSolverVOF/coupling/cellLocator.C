#include "cellLocator.H"

namespace Foam
{

cellLocator::cellLocator(const fvMesh& mesh)
:
    mesh_(mesh),
    lattice_(false)
{
    string why;
    lattice_ = detect(why);
    if (!lattice_)
    {
        Info<< "Cell locator: mesh.findCell (" << why.c_str() << ")" << endl;
        return;
    }
    const bool uniform =
        axes_[0].nUniform == axes_[0].cells()
     && axes_[1].nUniform == axes_[1].cells()
     && axes_[2].nUniform == axes_[2].cells();
    Info<< "Cell locator: " << (uniform ? "uniform" : "graded")
        << " Cartesian lattice " << axes_[0].cells() << " x "
        << axes_[1].cells() << " x " << axes_[2].cells() << " of ("
        << 1/axes_[0].invH << " " << 1/axes_[1].invH << " "
        << 1/axes_[2].invH << ") m";
    if (!uniform)
    {
        Info<< " over the first (" << axes_[0].nUniform << " "
            << axes_[1].nUniform << " " << axes_[2].nUniform << ") cells";
    }
    Info<< ", table lookup" << endl;
}


bool cellLocator::detect(string& why)
{
    // Relative tolerance on volumes and, in the smallest cell, on coordinates
    const scalar tol = 1e-6;

    const pointField& pts = mesh_.points();
    const labelListList& cellPts = mesh_.cellPoints();
    const scalarField& V = mesh_.cellVolumes();

    // Every local cell an axis-aligned box: a cell whose volume equals that
    // of its bounding box fills the box
    bool boxes = true;
    List<boundBox> bounds(mesh_.nCells());
    vector hMin = vector::uniform(GREAT);
    forAll(cellPts, celli)
    {
        bounds[celli] = boundBox(pts, cellPts[celli], false);
        const vector s = bounds[celli].span();
        const scalar Vbox = s.x()*s.y()*s.z();
        if (mag(V[celli] - Vbox) > tol*Vbox)
        {
            boxes = false;
            break;
        }
        hMin = min(hMin, s);
    }
    reduce(boxes, andOp<bool>());
    if (!boxes)
    {
        why = "cells are not all axis-aligned boxes";
        return false;
    }
    reduce(hMin, minOp<vector>());

    // Each axis's faces: the cells' lower and upper coordinates, merged
    // where closer than a small part of the smallest cell, on each rank and
    // then over the ranks (only the distinct ones travel)
    for (direction d = 0; d < 3; ++d)
    {
        const scalar merge = 1e-3*hMin[d];
        auto distinct = [merge](DynamicList<scalar>& coords)
        {
            std::sort(coords.begin(), coords.end());
            DynamicList<scalar> kept;
            for (const scalar c : coords)
            {
                if (kept.empty() || c - kept.last() > merge)
                {
                    kept.append(c);
                }
            }
            return kept;
        };
        DynamicList<scalar> local(2*bounds.size());
        for (const boundBox& bb : bounds)
        {
            local.append(bb.min()[d]);
            local.append(bb.max()[d]);
        }
        List<scalarList> all(Pstream::nProcs());
        all[Pstream::myProcNo()] = distinct(local);
        Pstream::gatherList(all);
        Pstream::scatterList(all);
        DynamicList<scalar> coords;
        for (const scalarList& l : all)
        {
            coords.append(l);
        }
        DynamicList<scalar> faces(distinct(coords));
        if (faces.size() < 2)
        {
            why = "a rank-wide axis has no cell";
            return false;
        }
        axis& a = axes_[d];
        a.faces.transfer(faces);
        // The leading run of equal cells, and its size
        const scalar h = a.faces[1] - a.faces[0];
        a.invH = 1/h;
        a.nUniform = 1;
        while
        (
            a.nUniform < a.cells()
         && mag(a.faces[a.nUniform + 1] - a.faces[0] - (a.nUniform + 1)*h)
          < tol*h
        )
        {
            ++a.nUniform;
        }
    }

    // Dense table; a very sparse lattice (a thin oblique channel) would waste
    // memory, there findCell is the better choice
    const label nx = axes_[0].cells(), ny = axes_[1].cells();
    const scalar nTable = scalar(nx)*ny*axes_[2].cells();
    const scalar nGlobal = returnReduce(mesh_.nCells(), sumOp<label>());
    if (nTable > 8*nGlobal + 1000)
    {
        why = "cells fill less than 1/8 of their bounding box";
        return false;
    }

    // Each cell spans exactly one lattice interval per axis
    table_.setSize(label(nTable), -1);
    bool aligned = true;
    forAll(bounds, celli)
    {
        label ijk[3];
        for (direction d = 0; d < 3 && aligned; ++d)
        {
            const scalarList& f = axes_[d].faces;
            const scalar lo = bounds[celli].min()[d];
            const scalar hi = bounds[celli].max()[d];
            const label i = label
            (
                std::lower_bound(f.cbegin(), f.cend(), lo - 1e-3*hMin[d])
              - f.cbegin()
            );
            const scalar tolD = 1e-3*hMin[d];
            aligned =
                i + 1 < f.size()
             && mag(f[i] - lo) < tolD
             && mag(f[i + 1] - hi) < tolD;
            ijk[d] = i;
        }
        if (!aligned)
        {
            break;
        }
        label& entry = table_[ijk[0] + nx*(ijk[1] + ny*ijk[2])];
        if (entry != -1)
        {
            aligned = false;
            break;
        }
        entry = celli;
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
