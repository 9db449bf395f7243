/*---------------------------------------------------------------------------*\
    cfdemSolverVOF - the implicit diffusion that smooths the void fraction
    and the drag fields over a length L: (1 - L^2 laplacian) f_s = f with
    zero-gradient walls. It keeps the field's volume integral and damps
    cell-to-cell noise (a checkerboard by 1/(1 + pi^2 L^2/dx^2)).

    The matrix is the same for every field and every step (the mesh does
    not move), so it is built once, with its solver. Before, each of the
    four solves of a CFD step built its own matrix, with the laplacian's
    non-orthogonal correction (a gradient of the field), and its own
    solver from the dictionary: a third of the smoothing's time on the
    small collapse into water. The correction is left out here: the fluid
    meshes are boxes and staircases of hexahedra, whose faces are normal
    to the line between the cell centres, and there it is zero.

    Each field is solved component by component (the empty direction's
    component kept), starting from the raw field.
\*---------------------------------------------------------------------------*/

#ifndef fieldSmoother_H
#define fieldSmoother_H

#include "fvCFD.H"

namespace Foam
{

class fieldSmoother
{
    const fvMesh& mesh_;
    //- The unknown: its patches hold the processor faces' interfaces
    volScalarField work_;
    //- The matrix, the walls' part of the diagonal added, and what its
    //  solver reads of the patches
    autoPtr<lduMatrix> matrix_;
    FieldField<Field, scalar> bouCoeffs_;
    FieldField<Field, scalar> intCoeffs_;
    lduInterfaceFieldPtrsList interfaces_;
    autoPtr<lduMatrix::solver> solver_;

    label solves_;
    label iterations_;
    label mostIterations_;
    scalar worstResidual_;

    //- f (one component) solved in place; source V x the raw field
    void solve(scalarField& f, const scalarField& source, direction cmpt);

public:

    //- controls: the solver dictionary (fvSolution's "smoothing")
    fieldSmoother(const fvMesh& mesh, scalar length, const dictionary& controls);

    //- f smoothed in place, the solve starting from f itself
    void smooth(volScalarField& f);
    void smooth(volVectorField& f);

    //- One line for the log: solves, iterations, the worst final residual
    string report() const;
};

} // End namespace Foam

#endif
