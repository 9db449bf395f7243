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

    enum phase { DEM, LOCATE, VOIDFRACTION, FORCES, EXCHANGE, ALPHA, U, P, N };

private:

    double seconds_[N];
    std::chrono::steady_clock::time_point started_;
    phase running_;
    autoPtr<OFstream> file_;

public:

    explicit phaseTimer(const fileName& caseDir);

    void start(phase p);
    void stop();

    //- Append a line of cumulative times (master only)
    void write(scalar time);

    //- Shares in percent, one line, for the log
    string summary() const;

    //- Peak resident memory of the ranks so far, max and mean, one line
    //  for the log (collective)
    static string peakMemory();
};

} // End namespace Foam

#endif
