/*---------------------------------------------------------------------------*\
    cfdemSolverVOF - wall time per solver phase, so a slow run says where
    the time goes. Written by the master to postProcessing/timing.dat at
    every write time (cumulative seconds per phase, then each share). At
    the end, the ranks' peak memory.
\*---------------------------------------------------------------------------*/

#ifndef phaseTimer_H
#define phaseTimer_H

#include "fileName.H"
#include "OFstream.H"
#include "autoPtr.H"

#include <chrono>

namespace Foam
{

class phaseTimer
{
public:

    //- SMOOTHING: the implicit diffusion of eps, Ksl and Ksl Us
    //  (smoothingLength), timed apart from the void fraction and the forces
    //  it serves; WAIT: time in the barrier before each phase (only with
    //  barriers)
    enum phase
    {
        DEM, LOCATE, VOIDFRACTION, FORCES, EXCHANGE, SMOOTHING, ALPHA, U, P,
        WAIT, N
    };

private:

    double seconds_[N];
    std::chrono::steady_clock::time_point started_;
    phase running_;
    // A barrier before each phase: a rank's wait for the others is then its
    // own phase, and each phase's time is that rank's work in it
    const bool barriers_;
    autoPtr<OFstream> file_;

public:

    phaseTimer(const fileName& caseDir, bool barriers);

    void start(phase p);
    void stop();
    //- The phase being timed (N: none)
    phase running() const
    {
        return running_;
    }

    //- Append a line of cumulative times (master only)
    void write(scalar time);

    //- Shares in percent, one line, for the log
    string summary() const;
    //- Each phase's seconds, most and mean over the ranks, one line for the
    //  log (collective)
    string overRanks() const;

    //- Peak resident memory of the ranks so far, max and mean, one line
    //  for the log (collective)
    static string peakMemory();
};

} // End namespace Foam

#endif
