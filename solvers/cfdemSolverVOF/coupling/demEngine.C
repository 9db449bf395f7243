#include "demEngine.H"
#include "error.H"

#include "library.h"

// LIGGGHTS' own classes: the owned atoms' arrays, read and written in place
#include "lammps.h"
#include "atom.h"
#include "modify.h"
#include "fix.h"

#include <cstdint>
#include <sstream>

namespace Foam
{

demEngine::demEngine(const std::string& script, const std::string& logFile)
:
    lmp_(nullptr),
    ownsMPI_(false),
    setupDone_(false),
    eventsRan_(0),
    nLocal_(0),
    x_(nullptr),
    v_(nullptr),
    radius_(nullptr),
    tag_(nullptr),
    force_(nullptr),
    memo_(nullptr),
    step_(0)
{
    // A serial OpenFOAM run does not start MPI, but LIGGGHTS needs it
    int started = 0;
    MPI_Initialized(&started);
    if (!started)
    {
        MPI_Init(nullptr, nullptr);
        ownsMPI_ = true;
    }

    // Screen to /dev/null, not "none": LIGGGHTS 3.8 writes to the screen
    // unguarded in places (Region::reset_random, called when fix insert/pack
    // sets up) and a NULL screen crashes there. The log keeps the same text.
    std::string a0("liggghts"), a1("-log"), a2(logFile), a3("-screen"), a4("/dev/null");
    char* argv[] = {&a0[0], &a1[0], &a2[0], &a3[0], &a4[0]};
    lammps_open(5, argv, MPI_COMM_WORLD, &lmp_);
    if (!lmp_)
    {
        FatalErrorInFunction
            << "LIGGGHTS could not be opened as a library" << exit(FatalError);
    }
    lammps_file(lmp_, script.c_str());


    // A script resumed from a restart keeps the restart's step (no
    // reset_timestep): count from there, so the events keep their steps
    void* ntimestep = lammps_extract_global(lmp_, const_cast<char*>("ntimestep"));
    if (ntimestep)
    {
        step_ = long(*static_cast<int64_t*>(ntimestep));
    }

}


demEngine::~demEngine()
{
    if (lmp_)
    {
        lammps_close(lmp_);
    }
    if (ownsMPI_)
    {
        MPI_Finalize();
    }
}


double demEngine::timeStep() const
{
    void* dt = lammps_extract_global(lmp_, const_cast<char*>("dt"));
    return dt ? *static_cast<double*>(dt) : -1.0;
}


void demEngine::readEvents(const std::string& file, long quantum)
{
    events_ = demEvents(file, quantum);
    Info<< "DEM events: " << events_.size() << " read from " << file.c_str()
        << endl;
}


void demEngine::run(int nSteps)
{
    // Full set-up only when needed (first run, or an event that may have
    // changed the fixes or the atoms' order); otherwise keep neighbour lists
    // and fixes
    std::string cmd = "run " + std::to_string(nSteps);
    if (setupDone_)
    {
        cmd += " pre no post no";
    }
    lammps_command(lmp_, &cmd[0]);
    setupDone_ = true;
    step_ += nSteps;
    eventsRan_ = 0;
    refresh();
}


int demEngine::runEvents()
{
    int n = 0;
    for (const demEvents::event* ev : events_.takeDue(step_))
    {
        Info<< "DEM event at step " << step_ << " ("
            << events_.file().c_str() << ":" << ev->line << ", step "
            << ev->step << "): " << ev->command.c_str() << endl;
        std::string command(ev->command);
        lammps_command(lmp_, &command[0]);
        ++n;
        if (!leavesSetup(command))
        {
            setupDone_ = false;
        }
    }
    eventsRan_ = n;
    if (n)
    {
        refresh();  // a restart's migration may have moved the atoms
    }
    return n;
}


bool demEngine::leavesSetup(const std::string& command)
{
    // A dump of the particles, a print or a variable leaves LIGGGHTS as it
    // was, and so does an "if" whose commands all do: no set-up after them,
    // for a set-up is not free. It kicks a bed at rest (dry or wet; seen with
    // the presets' rolling friction model cdt): the kinetic energy of a
    // settled column jumps ~10x and decays over ~150 DEM steps. Anything else
    // may change the fixes or the atoms' order and gets one: a restart
    // written without one (it re-sorts the atoms) left stale neighbour lists
    // that threw a bed at rest up at 7 cm/s, and a local dump of the contacts
    // recomputes the pair forces.
    std::istringstream in(command);
    std::string word, group, style;
    in >> word >> group >> style;
    if (word == "if")
    {
        // if "condition" then "command" "command" ...
        const std::size_t then = command.find(" then ");
        if (then == std::string::npos)
        {
            return false;
        }
        for (std::size_t b = command.find('"', then); b != std::string::npos;
             b = command.find('"', b))
        {
            const std::size_t e = command.find('"', b + 1);
            if (e == std::string::npos || !leavesSetup(command.substr(b + 1, e - b - 1)))
            {
                return false;
            }
            b = e + 1;
        }
        return true;
    }
    return word == "print" || word == "variable"
        || (word == "write_dump" && style == "custom");
}


double demEngine::variable(const std::string& name) const
{
    // An equal-style variable (collective: its formula may reduce over ranks)
    std::string n(name);
    double* value = static_cast<double*>
    (
        lammps_extract_variable(lmp_, &n[0], nullptr)
    );
    if (!value)
    {
        FatalErrorInFunction
            << "LIGGGHTS has no equal-style variable '" << name.c_str()
            << "' (stopWhen in constant/couplingProperties)" << exit(FatalError);
    }
    const double v = *value;
    lammps_free(value);
    return v;
}


double** demEngine::propertyArray(const char* name, bool required) const
{
    LAMMPS_NS::LAMMPS* lmp = static_cast<LAMMPS_NS::LAMMPS*>(lmp_);
    LAMMPS_NS::Fix* fix = lmp->modify->find_fix_property
    (
        name, "property/atom", "vector", 0, 0, "cfdemSolverVOF", false
    );
    if (!fix && !required)
    {
        return nullptr;
    }
    if (!fix)
    {
        FatalErrorInFunction
            << "The DEM has no per-atom property '" << name << "': the DEM"
            << " script needs fix couple/cfd ... mpi and fix couple/cfd/force"
            << exit(FatalError);
    }
    return fix->array_atom;
}


void demEngine::refresh()
{
    LAMMPS_NS::LAMMPS* lmp = static_cast<LAMMPS_NS::LAMMPS*>(lmp_);
    LAMMPS_NS::Atom* atom = lmp->atom;
    nLocal_ = atom->nlocal;
    x_ = atom->x;
    v_ = atom->v;
    radius_ = atom->radius;
    tag_ = atom->tag;
    force_ = propertyArray("dragforce", true);
    memo_ = propertyArray("cfdemSolverVOFmemo", false);
    if (nLocal_ && !radius_)
    {
        FatalErrorInFunction
            << "The DEM atoms have no radius: use atom_style granular"
            << exit(FatalError);
    }
}


long demEngine::nGlobal() const
{
    return long(static_cast<LAMMPS_NS::LAMMPS*>(lmp_)->atom->natoms);
}

} // End namespace Foam
