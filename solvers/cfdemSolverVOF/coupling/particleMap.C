#include "particleMap.H"

#include <algorithm>
#include <cmath>

namespace Foam
{

// Apart from LIGGGHTS' own messages on the same communicator (all of which
// are done by the time the DEM returns)
static const int messageTag = 7391;


particleMap::particleMap(MPI_Comm comm, const double lo[3], const double hi[3])
:
    comm_(comm),
    nProcs_(1),
    myRank_(0),
    tolerance_(0),
    nHeld_(0)
{
    MPI_Comm_size(comm_, &nProcs_);
    MPI_Comm_rank(comm_, &myRank_);
    double box[6] = {lo[0], lo[1], lo[2], hi[0], hi[1], hi[2]};
    boxes_.resize(6*nProcs_);
    MPI_Allgather(box, 6, MPI_DOUBLE, boxes_.data(), 6, MPI_DOUBLE, comm_);

    // A point on the face between two ranks' boxes reaches both: the cell
    // locator decides which of them holds it
    double span = 0;
    for (int p = 0; p < nProcs_; ++p)
    {
        for (int d = 0; d < 3; ++d)
        {
            span = std::max(span, boxes_[6*p + 3 + d] - boxes_[6*p + d]);
        }
    }
    tolerance_ = 1e-9*span;

    all_.own.resize(nProcs_);
    all_.held.resize(nProcs_);
    shared_.own.resize(nProcs_);
    shared_.held.resize(nProcs_);
    sendBuf_.resize(nProcs_);
    recvBuf_.resize(nProcs_);
}


bool particleMap::reaches(int p, const double x[3], double reach) const
{
    const double* b = &boxes_[6*p];
    double d2 = 0;
    for (int d = 0; d < 3; ++d)
    {
        if (b[d] > b[3 + d])
        {
            return false;   // a rank without cells
        }
        const double out = std::max({0.0, b[d] - x[d], x[d] - b[3 + d]});
        d2 += out*out;
    }
    const double r = reach + tolerance_;
    return d2 <= r*r;
}


void particleMap::distribute
(
    const int n,
    std::vector<double>& ownerRows,
    const int k,
    const std::vector<double>& reach,
    std::vector<double>& heldRows
)
{
    for (int p = 0; p < nProcs_; ++p)
    {
        all_.own[p].clear();
        all_.held[p].clear();
        shared_.own[p].clear();
        shared_.held[p].clear();
    }
    for (int i = 0; i < n; ++i)
    {
        double* row = &ownerRows[std::size_t(i)*k];
        int holders = 0;
        for (int p = 0; p < nProcs_; ++p)
        {
            if (reaches(p, row, reach[i]))
            {
                all_.own[p].push_back(i);
                ++holders;
            }
        }
        row[k - 1] = holders;
    }

    std::vector<int> sendCount(nProcs_), recvCount(nProcs_);
    for (int p = 0; p < nProcs_; ++p)
    {
        sendCount[p] = int(all_.own[p].size());
    }
    MPI_Alltoall(sendCount.data(), 1, MPI_INT, recvCount.data(), 1, MPI_INT, comm_);
    nHeld_ = 0;
    for (int p = 0; p < nProcs_; ++p)
    {
        for (int j = 0; j < recvCount[p]; ++j)
        {
            all_.held[p].push_back(nHeld_++);
        }
    }

    heldRows.resize(std::size_t(nHeld_)*k);
    forward(all_, ownerRows.data(), k, heldRows.data());
    ownRow_.assign(nHeld_, -1);
    for (std::size_t j = 0; j < all_.own[myRank_].size(); ++j)
    {
        ownRow_[all_.held[myRank_][j]] = all_.own[myRank_][j];
    }

    for (int p = 0; p < nProcs_; ++p)
    {
        for (const int i : all_.own[p])
        {
            if (ownerRows[std::size_t(i)*k + k - 1] > 1.5)
            {
                shared_.own[p].push_back(i);
            }
        }
        for (const int j : all_.held[p])
        {
            if (heldRows[std::size_t(j)*k + k - 1] > 1.5)
            {
                shared_.held[p].push_back(j);
            }
        }
    }
}


void particleMap::transfer
(
    const std::vector<std::vector<int>>& from,
    const std::vector<std::vector<int>>& to,
    const int k
) const
{
    requests_.clear();
    for (int p = 0; p < nProcs_; ++p)
    {
        if (p == myRank_ || to[p].empty())
        {
            continue;
        }
        recvBuf_[p].resize(to[p].size()*k);
        requests_.emplace_back();
        MPI_Irecv(recvBuf_[p].data(), int(recvBuf_[p].size()), MPI_DOUBLE, p,
            messageTag, comm_, &requests_.back());
    }
    for (int p = 0; p < nProcs_; ++p)
    {
        if (p == myRank_ || from[p].empty())
        {
            continue;
        }
        requests_.emplace_back();
        MPI_Isend(sendBuf_[p].data(), int(sendBuf_[p].size()), MPI_DOUBLE, p,
            messageTag, comm_, &requests_.back());
    }
    MPI_Waitall(int(requests_.size()), requests_.data(), MPI_STATUSES_IGNORE);
}


void particleMap::forward
(
    const links& l,
    const double* owner,
    const int k,
    double* held,
    const bool self
) const
{
    for (int p = 0; p < nProcs_; ++p)
    {
        const std::vector<int>& own = l.own[p];
        if (p == myRank_)
        {
            for (std::size_t j = 0; self && j < own.size(); ++j)
            {
                std::copy_n(owner + std::size_t(own[j])*k, k,
                    held + std::size_t(l.held[p][j])*k);
            }
            continue;
        }
        sendBuf_[p].resize(own.size()*k);
        for (std::size_t j = 0; j < own.size(); ++j)
        {
            std::copy_n(owner + std::size_t(own[j])*k, k, &sendBuf_[p][j*k]);
        }
    }
    transfer(l.own, l.held, k);
    for (int p = 0; p < nProcs_; ++p)
    {
        if (p == myRank_)
        {
            continue;
        }
        const std::vector<int>& held_p = l.held[p];
        for (std::size_t j = 0; j < held_p.size(); ++j)
        {
            std::copy_n(&recvBuf_[p][j*k], k, held + std::size_t(held_p[j])*k);
        }
    }
}


void particleMap::reverse
(
    const links& l,
    const double* held,
    const int k,
    double* owner,
    const bool self
) const
{
    for (int p = 0; p < nProcs_; ++p)
    {
        const std::vector<int>& held_p = l.held[p];
        if (p == myRank_)
        {
            for (std::size_t j = 0; self && j < held_p.size(); ++j)
            {
                const double* a = held + std::size_t(held_p[j])*k;
                double* b = owner + std::size_t(l.own[p][j])*k;
                for (int c = 0; c < k; ++c)
                {
                    b[c] += a[c];
                }
            }
            continue;
        }
        sendBuf_[p].resize(held_p.size()*k);
        for (std::size_t j = 0; j < held_p.size(); ++j)
        {
            std::copy_n(held + std::size_t(held_p[j])*k, k, &sendBuf_[p][j*k]);
        }
    }
    transfer(l.held, l.own, k);
    for (int p = 0; p < nProcs_; ++p)
    {
        if (p == myRank_)
        {
            continue;
        }
        const std::vector<int>& own = l.own[p];
        for (std::size_t j = 0; j < own.size(); ++j)
        {
            const double* a = &recvBuf_[p][j*k];
            double* b = owner + std::size_t(own[j])*k;
            for (int c = 0; c < k; ++c)
            {
                b[c] += a[c];
            }
        }
    }
}

} // End namespace Foam
