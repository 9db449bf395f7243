/*---------------------------------------------------------------------------*\
    cfdemSolverVOF - the DEM's schedule of events: LIGGGHTS commands to run
    at given DEM steps, read from a file of "STEP command" lines (# comments
    and blank lines skipped), e.g. "5200 unfix gate_move" to stop the gate.
    Every STEP must be a multiple of the DEM steps per CFD step: the DEM
    stops there with the fluid at the same time. This class only keeps the
    schedule; demEngine runs what is due after each of its runs.
\*---------------------------------------------------------------------------*/

#ifndef demEvents_H
#define demEvents_H

#include <string>
#include <vector>

namespace Foam
{

class demEvents
{
public:

    struct event
    {
        long step;
        std::string command;
        int line;
        bool done;
    };

private:

    std::vector<event> events_;
    std::string file_;

public:

    demEvents() = default;

    //- Read the schedule; stops with the file and line of a malformed one
    demEvents(const std::string& file, long quantum);

    const std::string& file() const { return file_; }

    int size() const { return int(events_.size()); }

    //- How many have run
    int nDone() const;

    //- The events with step <= step not yet run, in file order, marked as
    //  run
    std::vector<const event*> takeDue(long step);
};

} // End namespace Foam

#endif
