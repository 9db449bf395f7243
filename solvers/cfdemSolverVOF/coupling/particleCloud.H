/*---------------------------------------------------------------------------*\
    cfdemSolverVOF - the particle side of one CFD time step.

    evolve() runs the exchanges of one CFD step: each advances the DEM by
    couplingInterval steps, sends each particle from the rank that owns it
    in the DEM to the ranks whose cells its stencil reaches (particleMap),
    locates it there, samples the fluid with its stencil, sums the samples
    on the owner, which computes drag (implicit on the fluid side through
    Ksl, its coefficient sent back to the copies) plus the pressure-gradient
    force -V_p grad(p) (which holds the buoyancy with the local mixture
    density, since p includes rho g h), and sets the force in LIGGGHTS.
    The void fraction is rebuilt once, for the fluid, at the step's last
    exchange; the fluid's Ksl is the mean of the step's exchanges. The CFD
    step may be a whole number of exchanges, or an exchange a whole number
    of CFD steps.

    The slip velocity and eps come from the stencil average (a large stencil
    keeps a lone particle from seeing its own wake); density, viscosity and
    grad(p) from the cell holding the centre, so the particle meets the free
    surface where its centre does.

    constant/couplingProperties:
        demScript          in.liggghts;   // LIGGGHTS input, case-relative
        demLog             log.liggghts;
        couplingInterval   10;            // DEM steps per exchange
        voidFractionModel  centre | divided | bigParticle;
        bigParticleCoeffs  { smoothingRadius 7.5e-4; }
        dragModel          DiFelice | SchillerNaumann;
        voidFractionMin    0.3;           // floor; clipped volume reported
        twoWayCoupling     true;          // false: fluid ignores particles
        smoothingLength    0.0025;        // optional [m]: implicit diffusion
        voidFractionRelaxationTime 3e-3;  // optional [s]: the fluid's eps filter
        demEvents          "dem_events";  // optional: "STEP command" lines
        stopWhen           rest_seen;     // optional: LIGGGHTS variable, != 0 ends
\*---------------------------------------------------------------------------*/

#ifndef particleCloud_H
#define particleCloud_H

#include "fvCFD.H"
#include "IOdictionary.H"

#include "demEngine.H"
#include "cellLocator.H"
#include "voidFractionModel.H"
#include "dragModel.H"
#include "phaseTimer.H"
#include "particleMap.H"
#include "fieldSmoother.H"

#include <vector>

namespace Foam
{

class particleCloud
{
    const fvMesh& mesh_;
    IOdictionary dict_;
    label couplingInterval_;
    label cfdStepsPerCoupling_;
    label exchangesPerCfdStep_;
    scalar epsMin_;
    bool twoWay_;
    //- Particle density for the semi-implicit drag (0: explicit drag)
    scalar particleDensity_;
    //- Length of the implicit diffusion that smooths the void fraction and
    //  the drag fields after each exchange (0: off)
    scalar smoothingLength_;
    //- Its solver (null: off)
    autoPtr<fieldSmoother> smoother_;
    //- Time constant of the first-order filter between the particles' void
    //  fraction and the one the fluid sees (0: off)
    scalar relaxationTime_;
    demEngine dem_;
    cellLocator locator_;
    autoPtr<voidFractionModel> voidFraction_;
    autoPtr<dragModel> drag_;
    phaseTimer& timer_;
    //- LIGGGHTS variable that ends the run when nonzero (empty: none)
    word stopWhen_;
    bool stopRequested_;

    volScalarField& eps_;
    volScalarField& Ksl_;
    volVectorField& KslUs_;

    //- The particles this rank owns, rows of heldColumns (below), and how
    //  far their stencils reach
    particleMap map_;
    std::vector<double> owned_;
    std::vector<double> reach_;

    //- The copies of particles this rank holds for its cells (its own and
    //  a halo of its neighbours'), rows of heldColumns: position, velocity,
    //  radius, tag, and how many ranks hold one
    std::vector<double> held_;
    static const int heldColumns = 9;
    const double* heldRow(label j) const { return &held_[j*heldColumns]; }

    //- The stencils of the held particles (compressed rows: particle j
    //  owns cells[start[j] .. start[j+1]), raw weights as the void fraction
    //  model gave them) and what decides whether one may be kept
    struct stencils
    {
        DynamicList<label> cells;
        DynamicList<scalar> raw;
        std::vector<label> start;
        //- Cell holding the centre on this rank, -1 elsewhere
        std::vector<label> centreCell;
        //- Where it was built, for which radius, how far it may move
        std::vector<vector> x;
        std::vector<scalar> r;
        std::vector<scalar> margin;
        std::vector<int> tag;

        //- Empty, storage kept
        void clear();
        void swap(stencils& other);
    };

    // This exchange's and the last one's (their storage is reused). A
    // particle keeps its stencil while it has moved less than its margin
    // along every axis since the stencil was built: then none of the
    // points the model looked at has crossed a cell face (lattice meshes
    // only). Its last row is found through its tag (slotOfTag_, one label
    // per DEM tag, checked against the row's tag): held rows change order
    // between exchanges.
    stencils stencil_;
    stencils lastStencil_;
    std::vector<label> slotOfTag_;
    label stencilsBuilt_;
    label stencilsKept_;

    //- Weights of stencil_.cells normalised over all ranks
    std::vector<scalar> weights_;

    //- What a particle's holders send its owner and the owner sends back,
    //  one side each: the sum of the stencil weights, the fluid sampled over
    //  the stencil, and the drag coefficient the owner computes from them
    struct exchangeBuffer
    {
        std::vector<double> weightSums;
        std::vector<double> samples;
        std::vector<double> beta;
    };
    exchangeBuffer heldSide_;    // a row per held copy
    exchangeBuffer ownedSide_;   // a row per owned particle

    scalar clippedTotal_;

    // Work of the fluid forces on this rank's particles, summed from the
    // start: each force is held over a coupling interval, so force .
    // displacement is exact (the atoms carry their last position and forces
    // in the DEM's memo). The pressure part is counted without the
    // hydrostatic buoyancy.
    vector span_;
    scalar workDrag_;
    scalar workPressure_;

    void locate();
    //- Add the last interval's work, the particles having moved
    void accumulateWork();
    //- The void fraction the fluid sees, the filter spanning this many
    //  exchanges
    void buildVoidFraction(label exchanges);
    //- f smoothed over smoothingLength (fieldSmoother), timed as its own
    //  phase
    template<class Type>
    void smooth(GeometricField<Type, fvPatchField, volMesh>& f);
    //- DEM steps, then hand the particles to the ranks that hold them and
    //  locate them (timed by phase)
    void advanceParticles(label demSteps);
    //- Forces of one exchange onto the particles; share x their drag
    //  coefficients added to the fluid's Ksl and KslUs
    void computeForces(const volVectorField& U, const volVectorField& gradp,
        const volScalarField& rho, const volScalarField& mu, scalar share);

public:

    particleCloud
    (
        const fvMesh& mesh,
        volScalarField& eps,
        volScalarField& Ksl,
        volVectorField& KslUs,
        phaseTimer& timer
    );

    //- Stop unless the coupling time (couplingInterval x DEM step) and the
    //  (fixed) CFD step are whole multiples of one another; then read the
    //  DEM events, which must fall on CFD steps
    void checkTimeStep();

    //- Whether this CFD step starts a coupling interval
    bool couplingDue() const
    {
        return (mesh_.time().timeIndex() - 1) % cfdStepsPerCoupling_ == 0;
    }

    //- Void fraction of the particles the DEM script created, before the
    //  first step: eps(t = 0) must hold them, or d(eps)/dt of step 1 makes
    //  all their volume appear at once (no outlet in a closed domain)
    void initialise();

    //- After the time loop: run the DEM events still due, report the count
    void finish();

    //- Whether the DEM asked to end the run (stopWhen): checked after each
    //  coupling at which DEM events ran
    bool stopRequested() const { return stopRequested_; }

    //- Log the work of the fluid forces on the particles so far, and how
    //  many stencils were kept rather than rebuilt
    void reportWork() const;

    //- constant/couplingProperties (also read by the fluid gate)
    const dictionary& dict() const { return dict_; }

    //- The exchanges of one CFD step; fluid fields are those of the last
    //  CFD step
    void evolve(const volVectorField& U, const volScalarField& p,
        const volScalarField& rho, const volScalarField& mu);
};

} // End namespace Foam

#endif
