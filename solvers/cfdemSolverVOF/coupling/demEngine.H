/*---------------------------------------------------------------------------*\
    cfdemSolverVOF - LIGGGHTS opened as a library inside the CFD's MPI job.

    Owns the LIGGGHTS instance and reads and writes the particles this rank
    owns in place: positions, velocities, radii and tags from LIGGGHTS' own
    atom arrays, the fluid force into the per-atom property that fix
    couple/cfd/force adds each DEM step (fix couple/cfd ... mpi and fix
    couple/cfd/force in the DEM script). No rank holds another's particles:
    the library's own exchange would Allreduce every particle to every rank.
    The arrays move when LIGGGHTS reallocates or re-sorts them, so the
    pointers are taken again after every run().

    Where the DEM script defines it, each atom also carries a memo that
    migrates with it: where it was at the last exchange and the fluid forces
    it got there (the cloud's work balance). It must come before a
    reset_timestep after read_restart, so the script defines it, not this
    class:
        fix memo all property/atom cfdemSolverVOFmemo vector no no no 0 0 0 0 0 0 0 0 0 0

    Counts the DEM steps (from the script's step: 0, or a restart's) and,
    after each run, runs the commands of its schedule (demEvents) now due.
\*---------------------------------------------------------------------------*/

#ifndef demEngine_H
#define demEngine_H

#include <mpi.h>

#include "demEvents.H"
#include <string>
#include <vector>

namespace Foam
{

class demEngine
{
    void* lmp_;
    bool ownsMPI_;
    bool setupDone_;
    //- Events run after the last run()
    int eventsRan_;

    // The owned atoms, as of the last run()
    int nLocal_;
    double** x_;
    double** v_;
    double* radius_;
    int* tag_;
    double** force_;
    double** memo_;

    //- DEM step: the script's after it is read (0, or a restart's), plus the steps run
    long step_;

    demEvents events_;

    //- Per-atom array of a fix property/atom; if there is none, stop or
    //  return nullptr
    double** propertyArray(const char* name, bool required) const;

    //- Take the owned atoms' arrays again (after a run may have moved them)
    void refresh();

    //- Whether a command leaves LIGGGHTS' set-up valid (output only)
    static bool leavesSetup(const std::string& command);

public:

    //- Open LIGGGHTS on MPI_COMM_WORLD (initialising MPI in a serial run),
    //  screen off, log to logFile, then read the DEM script
    demEngine(const std::string& script, const std::string& logFile);

    ~demEngine();

    //- DEM time step from the script [s]
    double timeStep() const;

    //- Read "STEP command" lines (# comments, blank lines skipped); every
    //  STEP must be a multiple of quantum (the DEM steps per CFD step, where
    //  the DEM stops with the fluid at the same time)
    void readEvents(const std::string& file, long quantum);

    //- Advance the DEM by nSteps steps (the events now due wait for
    //  runEvents)
    void run(int nSteps);

    //- Run, in file order, the events with STEP <= step() not yet run;
    //  returns how many ran. The coupling runs them once the forces of the
    //  next steps are set, so that a restart written by one holds them
    int runEvents();

    long step() const { return step_; }

    //- How many events the last runEvents() ran (0 after a run())
    int eventsRan() const { return eventsRan_; }

    //- Value of a LIGGGHTS equal-style variable (collective)
    double variable(const std::string& name) const;
    int nEvents() const { return events_.size(); }
    int nEventsRun() const { return events_.nDone(); }

    //- Particles in the whole DEM (collective)
    long nGlobal() const;

    //- The particles this rank owns, i < nLocal()
    int nLocal() const { return nLocal_; }
    const double* x(int i) const { return x_[i]; }
    const double* v(int i) const { return v_[i]; }
    double radius(int i) const { return radius_[i]; }
    int tag(int i) const { return tag_[i]; }

    //- Fluid force on owned atom i, added by fix couple/cfd/force each DEM
    //  step until it is set again
    double* force(int i) { return force_[i]; }

    //- Whether the script gave the atoms a memo
    bool hasMemo() const { return memo_ != nullptr; }

    //- Atom i's memo: [0] 1 once set, [1-3] position, [4-6] drag,
    //  [7-9] pressure force less buoyancy (0 for atoms new since)
    double* memo(int i) { return memo_[i]; }
    static const int memoSize = 10;
};

} // End namespace Foam

#endif
