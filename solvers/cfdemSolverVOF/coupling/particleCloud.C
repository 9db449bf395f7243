#include "particleCloud.H"
#include "mathematicalConstants.H"
#include "uniformDimensionedFields.H"

#include <cmath>

namespace Foam
{

static fileName caseFile(const fvMesh& mesh, const fileName& f)
{
    return f.isAbsolute() ? f : mesh.time().globalPath()/f;
}


// The boxes of the pieces of this rank's cells: the cells' own boxes
// merged where they touch or overlap along x, then along z, then along y
// (a rank given both ends of a tank holds two pieces)
static void splitPieces
(
    const List<boundBox>& cellBox,
    const labelList& cells,
    const direction axis,
    List<labelList>& pieces
)
{
    labelList order(cells.size());
    {
        scalarField lo(cells.size());
        forAll(cells, i)
        {
            lo[i] = cellBox[cells[i]].min()[axis];
        }
        order = sortedOrder(lo);
    }
    DynamicList<label> piece;
    scalar top = -GREAT;
    const scalar tol = 1e-9*(cellBox.size() ? mag(cellBox[0].span()) : 1);
    for (const label i : order)
    {
        const boundBox& b = cellBox[cells[i]];
        if (piece.size() && b.min()[axis] > top + tol)
        {
            pieces.append(labelList(piece));
            piece.clear();
        }
        piece.append(cells[i]);
        top = max(top, b.max()[axis]);
    }
    if (piece.size())
    {
        pieces.append(labelList(piece));
    }
}


static particleMap rankMap(const fvMesh& mesh)
{
    List<boundBox> cellBox(mesh.nCells());
    forAll(cellBox, c)
    {
        cellBox[c] = boundBox(mesh.points(), mesh.cellPoints()[c], false);
    }
    List<labelList> pieces(1, identity(mesh.nCells()));
    const direction axes[] = {0, 2, 1};
    for (const direction axis : axes)
    {
        List<labelList> split;
        for (const labelList& piece : pieces)
        {
            splitPieces(cellBox, piece, axis, split);
        }
        pieces.transfer(split);
    }
    std::vector<double> boxes;
    for (const labelList& piece : pieces)
    {
        boundBox b;
        for (const label c : piece)
        {
            b.add(cellBox[c]);
        }
        for (const point& q : {b.min(), b.max()})
        {
            boxes.insert(boxes.end(), {q.x(), q.y(), q.z()});
        }
    }
    if (pieces.size() > 1)
    {
        Pout<< "Coupling: this rank's cells lie in " << pieces.size()
            << " pieces" << endl;
    }
    return particleMap(MPI_COMM_WORLD, boxes);
}


particleCloud::particleCloud
(
    const fvMesh& mesh,
    volScalarField& eps,
    volScalarField& Ksl,
    volVectorField& KslUs,
    phaseTimer& timer
)
:
    mesh_(mesh),
    dict_
    (
        IOobject
        (
            "couplingProperties", mesh.time().constant(), mesh,
            IOobject::MUST_READ, IOobject::NO_WRITE
        )
    ),
    couplingInterval_(dict_.get<label>("couplingInterval")),
    cfdStepsPerCoupling_(1),
    exchangesPerCfdStep_(1),
    epsMin_(dict_.getOrDefault<scalar>("voidFractionMin", 0.3)),
    twoWay_(dict_.getOrDefault<bool>("twoWayCoupling", true)),
    particleDensity_(dict_.getOrDefault<scalar>("particleDensity", 0)),
    smoothingLength_(dict_.getOrDefault<scalar>("smoothingLength", 0)),
    relaxationTime_(dict_.getOrDefault<scalar>("voidFractionRelaxationTime", 0)),
    dem_
    (
        caseFile(mesh, dict_.get<fileName>("demScript")),
        caseFile(mesh, dict_.getOrDefault<fileName>("demLog", "log.liggghts"))
    ),
    locator_(mesh),
    voidFraction_(voidFractionModel::New(dict_, mesh, locator_)),
    drag_(dragModel::New(dict_)),
    timer_(timer),
    stopWhen_(dict_.getOrDefault<word>("stopWhen", word::null)),
    stopRequested_(false),
    eps_(eps),
    Ksl_(Ksl),
    KslUs_(KslUs),
    map_(rankMap(mesh)),
    stencilsBuilt_(0),
    stencilsKept_(0),
    clippedTotal_(0),
    span_(boundBox(mesh.points(), true).span()),
    workDrag_(0),
    workPressure_(0)
{
    if (couplingInterval_ < 1)
    {
        FatalIOErrorInFunction(dict_)
            << "couplingInterval must be a positive number of DEM steps, got "
            << couplingInterval_ << exit(FatalIOError);
    }
    Info<< "Coupling: " << voidFraction_->name() << " void fraction, "
        << drag_->name() << " drag, " << couplingInterval_
        << " DEM steps per exchange, "
        << (twoWay_ ? "two-way" : "one-way") << " momentum coupling" << endl;
    if (smoothingLength_ > 0)
    {
        // Runs written before the explicit method had only the implicit one
        const word method
        (
            dict_.getOrDefault<word>("smoothingMethod", "implicit")
        );
        smoother_.reset
        (
            new fieldSmoother
            (
                mesh, smoothingLength_, method,
                method == "implicit"
              ? mesh.solverDict("smoothing") : dictionary::null
            )
        );
        Info<< "Coupling: void fraction and drag fields smoothed over "
            << smoothingLength_ << " m (" << method << ")" << endl;
    }
    if (relaxationTime_ < 0)
    {
        FatalIOErrorInFunction(dict_)
            << "voidFractionRelaxationTime must be >= 0 s, got "
            << relaxationTime_ << exit(FatalIOError);
    }
    if (relaxationTime_ > 0)
    {
        Info<< "Coupling: the fluid sees the void fraction relaxed over "
            << relaxationTime_ << " s" << endl;
    }
}


template<class Type>
void particleCloud::smooth(GeometricField<Type, fvPatchField, volMesh>& f)
{
    if (!smoother_.valid())
    {
        return;
    }
    // Timed as its own phase inside the void fraction's or the forces'
    const phaseTimer::phase outer = timer_.running();
    timer_.stop();
    timer_.start(phaseTimer::SMOOTHING);
    smoother_->smooth(f);
    timer_.stop();
    if (outer != phaseTimer::N)
    {
        timer_.start(outer);
    }
}


void particleCloud::checkTimeStep()
{
    const Time& runTime = mesh_.time();
    const scalar dtCfd = runTime.deltaTValue();
    const scalar dtDem = dem_.timeStep();
    const scalar couplingTime = couplingInterval_*dtDem;

    if (runTime.controlDict().getOrDefault<bool>("adjustTimeStep", false))
    {
        FatalErrorInFunction
            << "adjustTimeStep is on in system/controlDict, but the coupled"
            << " solver needs a fixed CFD step that divides the coupling time"
            << " (couplingInterval x DEM step). Switch it off."
            << exit(FatalError);
    }

    // Either several CFD steps per exchange or several exchanges per CFD
    // step: one of the two intervals a whole multiple of the other
    const scalar ratio = couplingTime/dtCfd;
    const bool longerFluidStep = ratio < 1;
    const scalar whole = longerFluidStep ? 1/ratio : ratio;
    const label n = label(std::round(whole));
    if (dtDem <= 0 || n < 1 || mag(whole - n) > 1e-6*n)
    {
        FatalErrorInFunction
            << "The coupling time, couplingInterval (" << couplingInterval_
            << ") x DEM timestep (" << dtDem << " s in the LIGGGHTS script)"
            << " = " << couplingTime << " s, and the CFD time step (deltaT "
            << dtCfd << " s in system/controlDict) must be whole multiples"
            << " of one another; their ratio is " << ratio << "."
            << " Change deltaT, couplingInterval or the DEM timestep."
            << exit(FatalError);
    }
    cfdStepsPerCoupling_ = longerFluidStep ? 1 : n;
    exchangesPerCfdStep_ = longerFluidStep ? n : 1;
    Info<< "Coupling: " << exchangesPerCfdStep_ << " exchange(s) of "
        << couplingTime << " s per " << cfdStepsPerCoupling_
        << " CFD step(s) of " << dtCfd << " s" << endl;

    // The DEM stops only at exchanges, and its events (outputs, restarts,
    // the rest check) must fall where the fluid is at the same time
    if (dict_.found("demEvents"))
    {
        dem_.readEvents
        (
            caseFile(mesh_, dict_.get<fileName>("demEvents")),
            couplingInterval_*exchangesPerCfdStep_
        );
    }
}


void particleCloud::advanceParticles(const label demSteps)
{
    timer_.start(phaseTimer::DEM);
    dem_.run(demSteps);
    timer_.stop();

    timer_.start(phaseTimer::EXCHANGE);
    const label n = dem_.nLocal();
    owned_.resize(n*heldColumns);
    reach_.resize(n);
    for (label i = 0; i < n; ++i)
    {
        double* row = &owned_[i*heldColumns];
        for (direction d = 0; d < 3; ++d)
        {
            row[d] = dem_.x(i)[d];
            row[3 + d] = dem_.v(i)[d];
        }
        row[6] = dem_.radius(i);
        row[7] = dem_.tag(i);
        reach_[i] = voidFraction_->reach(row[6]);
    }
    map_.distribute(n, owned_, heldColumns, reach_, held_);
    timer_.stop();

    timer_.start(phaseTimer::LOCATE);
    locate();
    timer_.stop();
}


void particleCloud::initialise()
{
    // eps(t = 0) is the particles' own: nothing to relax from. A resumed run
    // goes on with the filtered eps it wrote, else the fluid would see the
    // particles' own eps at once (the water volume jumped by 3e-9)
    const bool resumed =
        relaxationTime_ > 0
     && IOobject
        (
            eps_.name(), mesh_.time().timeName(), mesh_, IOobject::MUST_READ
        ).typeHeaderOk<volScalarField>(true);
    const scalarField written(eps_.primitiveField());
    const scalar tau = relaxationTime_;
    relaxationTime_ = 0;
    advanceParticles(0);
    buildVoidFraction(1);
    relaxationTime_ = tau;
    dem_.runEvents();
    if (resumed)
    {
        eps_.primitiveFieldRef() = written;
        eps_.correctBoundaryConditions();
        Info<< "Coupling: resumed with the void fraction the fluid saw" << endl;
    }
    eps_.oldTime() == eps_;

    Info<< "Coupling: " << dem_.nGlobal() << " particle(s) at the start"
        << endl;
}


void particleCloud::finish()
{
    const int late = dem_.runEvents();
    if (dem_.nEvents())
    {
        Info<< "DEM events: " << dem_.nEventsRun() << " of " << dem_.nEvents()
            << " ran (" << late << " at the end), DEM step " << dem_.step()
            << endl;
    }
}


void particleCloud::evolve
(
    const volVectorField& U,
    const volScalarField& p,
    const volScalarField& rho,
    const volScalarField& mu
)
{
    // The fluid is that of the last CFD step for all of this step's
    // exchanges: its pressure gradient once
    timer_.start(phaseTimer::FORCES);
    const volVectorField gradp(fvc::grad(p));
    Ksl_.primitiveFieldRef() = 0;
    KslUs_.primitiveFieldRef() = Zero;
    timer_.stop();

    const label k = exchangesPerCfdStep_;
    for (label j = 0; j < k; ++j)
    {
        advanceParticles(couplingInterval_);
        // The fluid needs the void fraction only where it steps: after the
        // last exchange, before its forces (which read eps there)
        if (j == k - 1)
        {
            timer_.start(phaseTimer::VOIDFRACTION);
            buildVoidFraction(k);
            timer_.stop();
        }
        accumulateWork();
        computeForces(U, gradp, rho, mu, 1.0/k);
        // The step's events after its forces: a restart written now holds
        // the fluid force of the steps to come (fix couple/cfd/force keeps
        // it in the restart), so that a run resumed from it is the same run
        // (before, it went on one exchange with the last exchange's force)
        dem_.runEvents();
    }
    if (!stopWhen_.empty() && dem_.eventsRan() && dem_.variable(stopWhen_) != 0)
    {
        stopRequested_ = true;
        Info<< "Coupling: the DEM asks to stop (" << stopWhen_ << ") at DEM step "
            << dem_.step() << endl;
    }

    // The fluid's drag over its step is the mean of the exchanges'
    timer_.start(phaseTimer::FORCES);
    Ksl_.correctBoundaryConditions();
    KslUs_.correctBoundaryConditions();
    smooth(Ksl_);
    smooth(KslUs_);
    timer_.stop();
}


void particleCloud::stencils::clear()
{
    cells.clear();
    raw.clear();
    start.assign(1, 0);
    centreCell.clear();
    x.clear();
    r.clear();
    margin.clear();
    tag.clear();
}


void particleCloud::stencils::swap(stencils& other)
{
    cells.swap(other.cells);
    raw.swap(other.raw);
    start.swap(other.start);
    centreCell.swap(other.centreCell);
    x.swap(other.x);
    r.swap(other.r);
    margin.swap(other.margin);
    tag.swap(other.tag);
}


void particleCloud::locate()
{
    stencil_.swap(lastStencil_);
    const stencils& last = lastStencil_;
    stencils& now = stencil_;
    now.clear();

    const label n = map_.nHeld();
    for (label j = 0; j < n; ++j)
    {
        const double* row = heldRow(j);
        const point x(row[0], row[1], row[2]);
        const scalar r = row[6];
        const int tag = int(row[7]);

        // This particle's row at the last exchange, if it was held here
        if (tag >= label(slotOfTag_.size()))
        {
            slotOfTag_.resize(2*tag + 1, -1);
        }
        label o = slotOfTag_[tag];
        if (o >= label(last.tag.size()) || (o >= 0 && last.tag[o] != tag))
        {
            o = -1;
        }
        slotOfTag_[tag] = j;

        const vector dx(o < 0 ? vector(GREAT, 0, 0) : x - last.x[o]);
        if
        (
            o >= 0 && r == last.r[o]
         && max(mag(dx.x()), max(mag(dx.y()), mag(dx.z()))) < last.margin[o]
        )
        {
            for (label k = last.start[o]; k < last.start[o + 1]; ++k)
            {
                now.cells.append(last.cells[k]);
                now.raw.append(last.raw[k]);
            }
            now.centreCell.push_back(last.centreCell[o]);
            now.x.push_back(last.x[o]);
            now.margin.push_back(last.margin[o]);
            ++stencilsKept_;
        }
        else
        {
            const label c = (r > 0 ? locator_.findCell(x) : -1);
            scalar margin = 0;
            if (r > 0)
            {
                voidFraction_->checkSize(2*r, c);
                margin = voidFraction_->stencil(x, r, c, now.cells, now.raw);
            }
            now.centreCell.push_back(c);
            now.x.push_back(x);
            now.margin.push_back(margin);
            ++stencilsBuilt_;
        }
        now.r.push_back(r);
        now.tag.push_back(tag);
        now.start.push_back(now.cells.size());
    }

    // Normalise each stencil over all ranks: a particle held here alone has
    // its whole stencil here; a shared one's sum comes back from its owner
    std::vector<double>& sums = heldSide_.weightSums;
    sums.assign(n, 0.0);
    for (label j = 0; j < n; ++j)
    {
        for (label k = now.start[j]; k < now.start[j + 1]; ++k)
        {
            sums[j] += now.raw[k];
        }
    }
    ownedSide_.weightSums.assign(dem_.nLocal(), 0.0);
    map_.reverse(map_.shared(), sums.data(), 1, ownedSide_.weightSums.data());
    map_.forward(map_.shared(), ownedSide_.weightSums.data(), 1, sums.data());

    weights_.resize(now.raw.size());
    for (label j = 0; j < n; ++j)
    {
        const scalar w = sums[j] > 0 ? 1/sums[j] : 0;
        for (label k = now.start[j]; k < now.start[j + 1]; ++k)
        {
            weights_[k] = w*now.raw[k];
        }
    }
}


void particleCloud::buildVoidFraction(const label exchanges)
{
    // The void fraction the fluid saw over the last interval
    const scalarField seen(eps_.primitiveField());
    scalarField& e = eps_.primitiveFieldRef();
    const scalarField& V = mesh_.V();
    e = 1;

    const label n = map_.nHeld();
    for (label j = 0; j < n; ++j)
    {
        const scalar Vp =
            4.0/3.0*constant::mathematical::pi*pow3(heldRow(j)[6]);
        for (label k = stencil_.start[j]; k < stencil_.start[j + 1]; ++k)
        {
            const label c = stencil_.cells[k];
            e[c] -= Vp*weights_[k]/V[c];
        }
    }
    eps_.correctBoundaryConditions();
    smooth(eps_);

    // The fluid sees eps through a first-order filter: a packed bed's pore
    // water answers a change of eps within one step with an inertial
    // pressure that the grains feel one exchange later, and fed back that
    // way the grains' motion at the exchange rate (their contacts' own
    // vibration included) grows instead of decaying (solver README). The
    // filter is linear, so the particles' volume stays exact.
    if (relaxationTime_ > 0)
    {
        const scalar w =
            1
          - std::exp
            (
               -exchanges*couplingInterval_*dem_.timeStep()/relaxationTime_
            );
        scalarField& es = eps_.primitiveFieldRef();
        es = seen + w*(es - seen);
        eps_.correctBoundaryConditions();
    }

    // Floor keeps the fluid equations solvable; say how much was lost
    scalarField& es = eps_.primitiveFieldRef();
    scalar clipped = 0;
    forAll(es, c)
    {
        if (es[c] < epsMin_)
        {
            clipped += (epsMin_ - es[c])*V[c];
            es[c] = epsMin_;
        }
    }
    reduce(clipped, sumOp<scalar>());
    if (clipped > 0)
    {
        clippedTotal_ += clipped;
        Info<< "Coupling: void fraction floor " << epsMin_ << " clipped "
            << clipped << " m3 of particle volume this step ("
            << clippedTotal_ << " m3 summed over steps)" << endl;
    }
    eps_.correctBoundaryConditions();
}


void particleCloud::computeForces
(
    const volVectorField& U,
    const volVectorField& gradp,
    const volScalarField& rho,
    const volScalarField& mu,
    const scalar share
)
{
    timer_.start(phaseTimer::FORCES);

    // Fluid seen by each particle: stencil-weighted U and eps; rho, mu and
    // grad p of the centre cell (falls back on the stencil off the mesh).
    // Each rank samples its own cells into the owner's row, directly for
    // its own particles, through the map for the others'.
    const label n = dem_.nLocal();
    const label nHeld = map_.nHeld();
    const std::vector<int>& ownRow = map_.ownRow();
    const label nq = 16;
    ownedSide_.samples.assign(n*nq, 0.0);
    heldSide_.samples.resize(nHeld*nq);
    for (label j = 0; j < nHeld; ++j)
    {
        scalar* q =
            ownRow[j] >= 0 ? &ownedSide_.samples[ownRow[j]*nq] : &heldSide_.samples[j*nq];
        if (ownRow[j] < 0)
        {
            std::fill_n(q, nq, 0.0);
        }
        for (label k = stencil_.start[j]; k < stencil_.start[j + 1]; ++k)
        {
            const label c = stencil_.cells[k];
            const scalar w = weights_[k];
            for (direction d = 0; d < 3; ++d)
            {
                q[d] += w*U[c][d];
                q[3 + d] += w*gradp[c][d];
            }
            q[6] += w*eps_[c];
            q[7] += w*rho[c];
            q[8] += w*mu[c];
            q[9] += w;
        }
        const label c = stencil_.centreCell[j];
        if (c >= 0)
        {
            for (direction d = 0; d < 3; ++d)
            {
                q[10 + d] += gradp[c][d];
            }
            q[13] += rho[c];
            q[14] += mu[c];
            q[15] += 1;
        }
    }
    timer_.stop();

    timer_.start(phaseTimer::EXCHANGE);
    map_.reverse(map_.all(), heldSide_.samples.data(), nq, ownedSide_.samples.data(), false);
    timer_.stop();

    timer_.start(phaseTimer::FORCES);
    const scalar couplingTime = couplingInterval_*dem_.timeStep();
    const vector g =
        mesh_.time().lookupObject<uniformDimensionedVectorField>("g").value();
    ownedSide_.beta.assign(n, 0.0);
    label outside = 0;
    for (label i = 0; i < n; ++i)
    {
        double* f = dem_.force(i);
        double* memo = dem_.hasMemo() ? dem_.memo(i) : nullptr;
        const scalar* q = &ownedSide_.samples[i*nq];
        f[0] = f[1] = f[2] = 0;
        for (label m = 4; memo && m < demEngine::memoSize; ++m)
        {
            memo[m] = 0;
        }
        if (q[9] < 0.5)
        {
            if (dem_.radius(i) > 0) ++outside;
            continue;   // outside the mesh
        }
        // A centre on a processor face may be found by two ranks: average
        const scalar nc = q[15];
        const bool local = nc > 0.5;
        const vector Uf(q[0], q[1], q[2]);
        const vector gp = local
          ? vector(q[10], q[11], q[12])/nc
          : vector(q[3], q[4], q[5]);
        const scalar rhoP = local ? q[13]/nc : q[7];
        const scalar muP = local ? q[14]/nc : q[8];
        const vector Up(dem_.v(i)[0], dem_.v(i)[1], dem_.v(i)[2]);
        const scalar d = 2*dem_.radius(i);
        const scalar Vp = constant::mathematical::pi/6*pow3(d);

        scalar beta = drag_->beta(d, rhoP, muP, q[6], mag(Uf - Up));
        if (particleDensity_ > 0)
        {
            // Semi-implicit over the coupling interval: the drag held constant
            // for couplingInterval DEM steps may at most bring the particle to
            // the fluid's velocity, never past it (explicit drag oscillates,
            // period two, once beta dt / m > 2 in dense beds). Both sides see
            // the same coefficient, so momentum stays conserved.
            beta /= 1 + beta*couplingTime/(particleDensity_*Vp);
        }
        ownedSide_.beta[i] = beta;
        const vector drag(beta*(Uf - Up));
        const vector F(drag - Vp*gp);
        const vector pressure(-Vp*(gp - rhoP*g));
        for (direction c = 0; c < 3; ++c)
        {
            f[c] = F[c];
            if (memo)
            {
                memo[4 + c] = drag[c];
                memo[7 + c] = pressure[c];
            }
        }
    }
    reduce(outside, sumOp<label>());
    if (outside)
    {
        Info<< "Coupling: " << outside << " particle(s) outside the CFD mesh"
            << " feel no fluid force" << endl;
    }
    timer_.stop();

    if (!twoWay_)
    {
        return;
    }
    timer_.start(phaseTimer::EXCHANGE);
    heldSide_.beta.resize(nHeld);
    map_.forward(map_.all(), ownedSide_.beta.data(), 1, heldSide_.beta.data(), false);
    timer_.stop();

    timer_.start(phaseTimer::FORCES);
    scalarField& K = Ksl_.primitiveFieldRef();
    vectorField& KU = KslUs_.primitiveFieldRef();
    const scalarField& V = mesh_.V();
    for (label j = 0; j < nHeld; ++j)
    {
        const double* row = heldRow(j);
        const vector Up(row[3], row[4], row[5]);
        const scalar beta = ownRow[j] >= 0 ? ownedSide_.beta[ownRow[j]] : heldSide_.beta[j];
        for (label k = stencil_.start[j]; k < stencil_.start[j + 1]; ++k)
        {
            const label c = stencil_.cells[k];
            const scalar b = share*beta*weights_[k]/V[c];
            K[c] += b;
            KU[c] += b*Up;
        }
    }
    timer_.stop();
}


void particleCloud::accumulateWork()
{
    if (!dem_.hasMemo())
    {
        return;
    }
    // Displacements across the periodic direction wrap
    const vector& span = span_;
    for (label i = 0; i < dem_.nLocal(); ++i)
    {
        double* memo = dem_.memo(i);
        const vector x(dem_.x(i)[0], dem_.x(i)[1], dem_.x(i)[2]);
        if (memo[0] > 0.5)
        {
            vector dx(x - vector(memo[1], memo[2], memo[3]));
            for (direction d = 0; d < 3; ++d)
            {
                if (mag(dx[d]) > 0.5*span[d])
                {
                    dx[d] -= sign(dx[d])*span[d];
                }
            }
            workDrag_ += vector(memo[4], memo[5], memo[6]) & dx;
            workPressure_ += vector(memo[7], memo[8], memo[9]) & dx;
        }
        memo[0] = 1;
        for (direction d = 0; d < 3; ++d)
        {
            memo[1 + d] = x[d];
        }
    }
}


void particleCloud::reportWork() const
{
    scalar drag = workDrag_;
    scalar pressure = workPressure_;
    label kept = stencilsKept_;
    label built = stencilsBuilt_;
    reduce(drag, sumOp<scalar>());
    reduce(pressure, sumOp<scalar>());
    reduce(kept, sumOp<label>());
    reduce(built, sumOp<label>());
    if (dem_.hasMemo())
    {
        Info<< "Coupling: work on the particles since the start: drag "
            << drag << " J, pressure less buoyancy " << pressure << " J"
            << endl;
    }
    else
    {
        Info<< "Coupling: no work balance (the DEM script gives the atoms no"
            << " property/atom cfdemSolverVOFmemo)" << endl;
    }
    Info<< "Coupling: stencils kept " << kept << ", rebuilt " << built << endl;
    if (smoother_.valid())
    {
        Info<< "Coupling: " << smoother_->report().c_str() << endl;
    }
}

} // End namespace Foam
