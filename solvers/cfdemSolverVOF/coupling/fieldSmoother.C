#include "fieldSmoother.H"
#include "zeroGradientFvPatchFields.H"

#include <sstream>

namespace Foam
{

// 0.8: the cell keeps at least 0.2 of itself and a checkerboard is at most
// -0.6 times itself after a step; five steps where L is about one cell (2-D)
const scalar fieldSmoother::MAX_STEP_SHARE = 0.8;


fieldSmoother::fieldSmoother
(
    const fvMesh& mesh,
    const scalar length,
    const word& method,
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
    worstResidual_(0),
    steps_(0)
{
    if (method != "implicit" && method != "explicit")
    {
        FatalErrorInFunction
            << "smoothingMethod must be implicit or explicit, got " << method
            << exit(FatalError);
    }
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
    if (method == "implicit")
    {
        solver_ = lduMatrix::solver::New
        (
            "smoothing", matrix_(), bouCoeffs_, intCoeffs_, interfaces_, controls
        );
        return;
    }

    // The matrix is V - L^2 laplacian: a cell's share to its neighbours in a
    // step of tau is tau (diag/V - 1), and the steps are as many as keep the
    // largest share anywhere (on every rank) below MAX_STEP_SHARE
    const scalarField& V = mesh.V().field();
    const scalar share = gMax(diag/V - 1);
    steps_ = max(1, label(std::ceil(share/MAX_STEP_SHARE)));
    tauByV_ = 1.0/(steps_*V);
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


void fieldSmoother::diffuse(scalarField& f, const direction cmpt)
{
    // f <- f + tau L^2 laplacian(f) = f + tau (V f - A f)/V
    // (one loop, no temporary fields: they were a third of the step)
    const scalarField& V = mesh_.V().field();
    scalarField Af(f.size());
    for (label step = 0; step < steps_; ++step)
    {
        matrix_->Amul(Af, tmp<scalarField>(f), bouCoeffs_, interfaces_, cmpt);
        forAll(f, i)
        {
            f[i] += tauByV_[i]*(V[i]*f[i] - Af[i]);
        }
    }
    ++solves_;
}


void fieldSmoother::smooth(volScalarField& f)
{
    if (steps_)
    {
        diffuse(f.primitiveFieldRef(), 0);
    }
    else
    {
        const scalarField source(mesh_.V()*f.primitiveField());
        solve(f.primitiveFieldRef(), source, 0);
    }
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
        scalarField x(f.primitiveField().component(cmpt));
        if (steps_)
        {
            diffuse(x, cmpt);
        }
        else
        {
            const scalarField source(mesh_.V()*x);
            solve(x, source, cmpt);
        }
        f.primitiveFieldRef().replace(cmpt, x);
    }
    f.correctBoundaryConditions();
}


string fieldSmoother::report() const
{
    std::ostringstream os;
    if (steps_)
    {
        os << "smoothing: " << solves_ << " fields, explicit, " << steps_
           << " steps each";
        return os.str();
    }
    os << "smoothing: " << solves_ << " solves, "
       << (solves_ ? scalar(iterations_)/solves_ : 0) << " iterations each"
       << " (most " << mostIterations_ << "), worst final residual "
       << worstResidual_;
    return os.str();
}

} // End namespace Foam
