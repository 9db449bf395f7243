#include "demEvents.H"
#include "error.H"

#include <cctype>
#include <cstdlib>
#include <fstream>

namespace Foam
{

demEvents::demEvents(const std::string& file, long quantum)
:
    file_(file)
{
    std::ifstream in(file);
    if (!in)
    {
        FatalErrorInFunction
            << "Cannot read the DEM events file " << file.c_str()
            << " (demEvents in constant/couplingProperties)"
            << exit(FatalError);
    }

    std::string text;
    int lineNo = 0;
    while (std::getline(in, text))
    {
        ++lineNo;
        const std::size_t b = text.find_first_not_of(" \t\r");
        const std::size_t e = text.find_last_not_of(" \t\r");
        if (b == std::string::npos || text[b] == '#')
        {
            continue;
        }
        text = text.substr(b, e - b + 1);

        const char* s = text.c_str();
        char* end = nullptr;
        const long step = std::strtol(s, &end, 10);
        const std::size_t c = text.find_first_not_of(" \t", end - s);
        const bool gap = std::isspace(static_cast<unsigned char>(*end));
        if (end == s || !gap || c == std::string::npos)
        {
            FatalErrorInFunction
                << file.c_str() << " line " << lineNo << ": expected"
                << " 'STEP command', got '" << text.c_str() << "'"
                << exit(FatalError);
        }
        // Where the DEM stops and the fluid is at the same time
        if (step < 0 || step % quantum != 0)
        {
            FatalErrorInFunction
                << file.c_str() << " line " << lineNo << ": event step "
                << step << " is not a non-negative multiple of the DEM"
                << " steps per CFD step (" << quantum << "), where the DEM"
                << " and the fluid meet"
                << exit(FatalError);
        }
        events_.push_back({step, text.substr(c), lineNo, false});
    }
}


int demEvents::nDone() const
{
    int n = 0;
    for (const event& ev : events_)
    {
        n += ev.done;
    }
    return n;
}


std::vector<const demEvents::event*> demEvents::takeDue(long step)
{
    std::vector<const event*> due;
    for (event& ev : events_)
    {
        if (!ev.done && ev.step <= step)
        {
            ev.done = true;
            due.push_back(&ev);
        }
    }
    return due;
}

} // End namespace Foam
