#include "particleMap.H"

#include <algorithm>
#include <cmath>

namespace Foam
{

// Apart from LIGGGHTS' own messages on the same communicator (all of which
// are done by the time the DEM returns)
static const int messageTag = 7391;


particleMap::particleMap(MPI_Comm comm, const std::vector<double>& boxes)
:
    comm_(comm),
    nProcs_(1),
    myRank_(0),
    tolerance_(0),
    nHeld_(0)
{
    MPI_Comm_size(comm_, &nProcs_);
    MPI_Comm_rank(comm_, &myRank_);
    const int mine = int(boxes.size());
    std::vector<int> counts(nProcs_), offsets(nProcs_ + 1, 0);
    MPI_Allgather(&mine, 1, MPI_INT, counts.data(), 1, MPI_INT, comm_);
    for (int p = 0; p < nProcs_; ++p)
    {
        offsets[p + 1] = offsets[p] + counts[p];
    }
    boxes_.resize(offsets[nProcs_]);
    MPI_Allgatherv
    (
        boxes.data(), mine, MPI_DOUBLE, boxes_.data(), counts.data(),
        offsets.data(), MPI_DOUBLE, comm_
    );
    first_.resize(nProcs_ + 1);
    for (int p = 0; p <= nProcs_; ++p)
    {
        first_[p] = offsets[p]/6;
    }

    // A point on the face between two ranks' boxes reaches both: the cell
    // locator decides which of them holds it
    double span = 0;
    for (std::size_t b = 0; b < boxes_.size(); b += 6)
    {
        for (int d = 0; d < 3; ++d)
        {
            span = std::max(span, boxes_[b + 3 + d] - boxes_[b + d]);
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
    const double r = reach + tolerance_;
    for (int k = first_[p]; k < first_[p + 1]; ++k)
    {
        const double* b = &boxes_[6*k];
        double d2 = 0;
        for (int d = 0; d < 3; ++d)
        {
            const double out = std::max({0.0, b[d] - x[d], x[d] - b[3 + d]});
            d2 += out*out;
        }
        if (d2 <= r*r)
        {
            return true;
        }
    }
    return false;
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
