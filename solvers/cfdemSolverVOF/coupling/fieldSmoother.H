/*---------------------------------------------------------------------------*\
    cfdemSolverVOF - the smoothing of the void fraction and the drag fields
    over a length L, by one of two methods of the same second moment.

    Implicit: the diffusion (1 - L^2 laplacian) f_s = f with zero-gradient
    walls. It keeps the field's volume integral and damps cell-to-cell
    noise (a checkerboard by 1/(1 + pi^2 L^2/dx^2)). The matrix is the same
    for every field and every step (the mesh does not move), so it is built
    once, with its solver. Before, each of the four solves of a CFD step
    built its own matrix, with the laplacian's non-orthogonal correction (a
    gradient of the field), and its own solver from the dictionary: a third
    of the smoothing's time on the small collapse into water. The
    correction is left out here: the fluid meshes are boxes and staircases
    of hexahedra, whose faces are normal to the line between the cell
    centres, and there it is zero. Each field is solved component by
    component (the empty direction's component kept), starting from the
    raw field.

    Explicit: the same second moment (2 L^2 per axis, so the same averaging
    length) without a solve: n steps of the heat equation
    f <- f + tau L^2 laplacian(f) with n tau = 1, n the fewest that keep
    every cell's share to its neighbours within MAX_STEP_SHARE (the kernel
    stays positive and a checkerboard never grows: it is multiplied by
    1 - 2 x the share each step). Each step is one product with the same
    matrix and no global sum, where a PCG iteration has two; the volume
    integral is kept to round-off, as fluxes between cells. Its kernel is
    near a Gaussian, the implicit one an exponential.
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

    //- Explicit method: the steps and tau / V (0 steps: the implicit solve)
    label steps_;
    scalarField tauByV_;

    //- f (one component) solved in place; source V x the raw field
    void solve(scalarField& f, const scalarField& source, direction cmpt);

    //- f (one component) smoothed in place by the explicit steps
    void diffuse(scalarField& f, direction cmpt);

public:

    //- The largest share of a cell's own value one explicit step moves to
    //  its neighbours (1 - its weight in the kernel of one step)
    static const scalar MAX_STEP_SHARE;

    //- method "implicit" (controls: the solver dictionary, fvSolution's
    //  "smoothing") or "explicit" (controls unused)
    fieldSmoother
    (
        const fvMesh& mesh,
        scalar length,
        const word& method,
        const dictionary& controls
    );

    //- f smoothed in place, the solve starting from f itself
    void smooth(volScalarField& f);
    void smooth(volVectorField& f);

    //- One line for the log: solves, iterations, the worst final residual
    string report() const;
};

} // End namespace Foam

#endif
