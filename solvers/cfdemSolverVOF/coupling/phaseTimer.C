#include "phaseTimer.H"
#include "Pstream.H"
#include <mpi.h>
#include "OSspecific.H"

#include <sstream>
#include <iomanip>

#include <sys/resource.h>

namespace Foam
{

static const char* phaseNames[] =
    {"DEM", "locate", "voidFraction", "forces", "exchange", "smoothing", "alpha",
     "U", "p", "wait"};


phaseTimer::phaseTimer(const fileName& caseDir, const bool barriers)
:
    running_(N),
    barriers_(barriers && Pstream::parRun())
{
    for (double& s : seconds_)
    {
        s = 0;
    }
    if (Pstream::master())
    {
        mkDir(caseDir/"postProcessing");
        file_.reset(new OFstream(caseDir/"postProcessing"/"timing.dat"));
        file_() << "# time";
        for (const char* n : phaseNames)
        {
            file_() << ' ' << n << "_s";
        }
        file_() << " total_s";
        for (const char* n : phaseNames)
        {
            file_() << ' ' << n << "_pct";
        }
        file_() << endl;
    }
}


void phaseTimer::start(phase p)
{
    if (barriers_)
    {
        const auto arrived = std::chrono::steady_clock::now();
        MPI_Barrier(MPI_COMM_WORLD);
        seconds_[WAIT] += std::chrono::duration<double>
        (
            std::chrono::steady_clock::now() - arrived
        ).count();
    }
    running_ = p;
    started_ = std::chrono::steady_clock::now();
}


void phaseTimer::stop()
{
    if (running_ < N)
    {
        seconds_[running_] += std::chrono::duration<double>
        (
            std::chrono::steady_clock::now() - started_
        ).count();
    }
    running_ = N;
}


void phaseTimer::write(scalar time)
{
    if (!file_.valid())
    {
        return;
    }
    double total = 0;
    for (double s : seconds_)
    {
        total += s;
    }
    file_() << time;
    for (double s : seconds_)
    {
        file_() << ' ' << s;
    }
    file_() << ' ' << total;
    for (double s : seconds_)
    {
        file_() << ' ' << (total > 0 ? 100*s/total : 0);
    }
    file_() << endl;
}


string phaseTimer::summary() const
{
    double total = 0;
    for (double s : seconds_)
    {
        total += s;
    }
    std::ostringstream os;
    os << std::fixed << std::setprecision(1);
    for (int i = 0; i < N; ++i)
    {
        os << phaseNames[i] << ' ' << (total > 0 ? 100*seconds_[i]/total : 0)
           << "% ";
    }
    os << "(of " << total << " s)";
    return os.str();
}


string phaseTimer::overRanks() const
{
    std::ostringstream os;
    os << std::fixed << std::setprecision(2);
    for (int i = 0; i < N; ++i)
    {
        scalar most = seconds_[i];
        scalar sum = seconds_[i];
        reduce(most, maxOp<scalar>());
        reduce(sum, sumOp<scalar>());
        os << phaseNames[i] << ' ' << most << '/' << sum/Pstream::nProcs()
           << (i + 1 < N ? " " : "");
    }
    os << " (s, most/mean over " << Pstream::nProcs() << " rank(s)"
       << (barriers_ ? ", a barrier before each phase)" : ")");
    return os.str();
}


string phaseTimer::peakMemory()
{
    rusage usage;
    getrusage(RUSAGE_SELF, &usage);
    const scalar mb = usage.ru_maxrss/1024.0;   // Linux: kilobytes
    scalar most = mb;
    scalar sum = mb;
    reduce(most, maxOp<scalar>());
    reduce(sum, sumOp<scalar>());
    std::ostringstream os;
    os << std::fixed << std::setprecision(1) << "peak resident memory per rank "
       << most << " MB max, " << sum/Pstream::nProcs() << " MB mean";
    return os.str();
}

} // End namespace Foam
