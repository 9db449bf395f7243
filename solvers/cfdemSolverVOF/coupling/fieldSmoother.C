#include "fieldSmoother.H"
#include "zeroGradientFvPatchFields.H"

#include <sstream>

namespace Foam
{

fieldSmoother::fieldSmoother
(
    const fvMesh& mesh,
    const scalar length,
    const dictionary& controls
)
:
    mesh_(mesh),
    work_
    (
        IOobject
        (
            "smoothed", mesh.time().timeName(), mesh,
            IOobject::NO_READ, IOobject::NO_WRITE, false
        ),
        mesh,
        dimensionedScalar("zero", dimless, 0.0),
        zeroGradientFvPatchScalarField::typeName
    ),
    solves_(0),
    iterations_(0),
    mostIterations_(0),
    worstResidual_(0)
{
    const dimensionedScalar D("D", dimArea, sqr(length));
    const fvScalarMatrix m
    (
        fvm::Sp(dimensionedScalar("one", dimless, 1.0), work_)
      - fvm::laplacian(D, work_)
    );
    matrix_.reset(new lduMatrix(m));
    scalarField& diag = matrix_->diag();
    forAll(m.internalCoeffs(), patchi)
    {
        const labelUList& cells = mesh.lduAddr().patchAddr(patchi);
        const scalarField& c = m.internalCoeffs()[patchi];
        forAll(cells, i)
        {
            diag[cells[i]] += c[i];
        }
    }
    // (moved in: FieldField's copy assignment fills only the fields it has)
    bouCoeffs_ = FieldField<Field, scalar>(m.boundaryCoeffs());
    intCoeffs_ = FieldField<Field, scalar>(m.internalCoeffs());
    interfaces_ = work_.boundaryField().scalarInterfaces();
    solver_ = lduMatrix::solver::New
    (
        "smoothing", matrix_(), bouCoeffs_, intCoeffs_, interfaces_, controls
    );
}


void fieldSmoother::solve
(
    scalarField& f,
    const scalarField& source,
    const direction cmpt
)
{
    const solverPerformance p = solver_->solve(f, source, cmpt);
    // The solve stops at its tolerance, and the field's volume integral is
    // kept only to that (the matrix's columns sum to the cell volumes).
    // f + (source - A f)/V keeps it to round-off: it is raw + L^2
    // laplacian(f), a divergence of face fluxes, whose error is that of f
    // once more through L^2 laplacian
    scalarField Af(f.size());
    matrix_->Amul(Af, tmp<scalarField>(f), bouCoeffs_, interfaces_, cmpt);
    f += (source - Af)/mesh_.V().field();
    ++solves_;
    iterations_ += p.nIterations();
    mostIterations_ = max(mostIterations_, p.nIterations());
    worstResidual_ = max(worstResidual_, p.finalResidual());
}


void fieldSmoother::smooth(volScalarField& f)
{
    const scalarField source(mesh_.V()*f.primitiveField());
    solve(f.primitiveFieldRef(), source, 0);
    f.correctBoundaryConditions();
}


void fieldSmoother::smooth(volVectorField& f)
{
    const Vector<label> solved(mesh_.solutionD());
    for (direction cmpt = 0; cmpt < vector::nComponents; ++cmpt)
    {
        if (solved[cmpt] == -1)
        {
            continue;
        }
        const scalarField source(mesh_.V()*f.primitiveField().component(cmpt));
        scalarField x(f.primitiveField().component(cmpt));
        solve(x, source, cmpt);
        f.primitiveFieldRef().replace(cmpt, x);
    }
    f.correctBoundaryConditions();
}


string fieldSmoother::report() const
{
    std::ostringstream os;
    os << "smoothing: " << solves_ << " solves, "
       << (solves_ ? scalar(iterations_)/solves_ : 0) << " iterations each"
       << " (most " << mostIterations_ << "), worst final residual "
       << worstResidual_;
    return os.str();
}

} // End namespace Foam
