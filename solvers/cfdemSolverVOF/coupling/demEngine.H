/*---------------------------------------------------------------------------*\
    cfdemSolverVOF - LIGGGHTS opened as a library inside the CFD's MPI job.

    Owns the LIGGGHTS instance and the flat per-particle buffers exchanged
    with it through the CFD-coupling interface (fix couple/cfd ... mpi and
    fix couple/cfd/force in the DEM script). Buffers are indexed by atom tag
    and hold every particle on every rank (the library Allreduces them).

    Counts the DEM steps (from the script's step: 0, or a restart's) and runs
    the commands of an events file at their steps ("STEP command" per line),
    e.g. to stop the gate's motion: unfix gate_move.
\*---------------------------------------------------------------------------*/

#ifndef demEngine_H
#define demEngine_H

#include <mpi.h>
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
    int nParticles_;

    //- DEM step: the script's after it is read (0, or a restart's), plus the steps run
    long step_;

    struct event
    {
        long step;
        std::string command;
        int line;
        bool done;
    };
    std::vector<event> events_;
    std::string eventsFile_;

    // Contiguous [n][k] storage with row pointers, as the library expects
    struct table
    {
        std::vector<double> data;
        std::vector<double*> rows;
        void resize(int n, int k);
    };

    table x_, v_, r_, f_;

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

    //- Advance the DEM by nSteps steps, then run the events now due
    void run(int nSteps);

    //- Run, in file order, the events with STEP <= step() not yet run;
    //  returns how many ran
    int runEvents();

    long step() const { return step_; }

    //- How many events ran at the end of the last run()
    int eventsRan() const { return eventsRan_; }

    //- Value of a LIGGGHTS equal-style variable (collective)
    double variable(const std::string& name) const;
    int nEvents() const { return int(events_.size()); }
    int nEventsRun() const;

    //- Pull positions, velocities, radii of all particles (after run)
    void pull();

    int size() const { return nParticles_; }
    const double* x(int i) const { return x_.rows[i]; }
    const double* v(int i) const { return v_.rows[i]; }
    double radius(int i) const { return r_.rows[i][0]; }

    //- Force buffer; only one rank may fill it (the library sums ranks)
    double* force(int i) { return f_.rows[i]; }

    //- Send the force buffer; fix couple/cfd/force adds it each DEM step
    void push();
};

} // End namespace Foam

#endif
