/*---------------------------------------------------------------------------*\
    cfdemSolverVOF - which rank's cells each particle touches, and the
    messages between the rank that owns a particle in the DEM and the ranks
    that hold a copy of it for their cells.

    The DEM and the CFD split the domain each their own way. Every rank knows
    the boxes of every rank's cells (one per piece: a rank may hold both ends
    of a tank); an owned particle is sent to each rank with a box within its
    stencil's reach (its centre's rank only,
    for a point stencil), and to no other. A rank thus holds its own
    particles plus a halo along its faces, ~N/P of them, never all N; where
    the two splits agree, nearly every particle stays on its rank.

    forward() copies per-particle values from the owners to the copies,
    reverse() sums the copies' values into the owners. The same two run over
    the shared subset alone (particles held by more than one rank), the only
    ones whose stencil sums need the other ranks.
\*---------------------------------------------------------------------------*/

#ifndef particleMap_H
#define particleMap_H

#include <mpi.h>
#include <vector>

namespace Foam
{

class particleMap
{
public:

    //- Who sends what to whom: own[p] lists owned particles that rank p
    //  holds, held[p] the particles held here that rank p owns, in the same
    //  order on both sides
    struct links
    {
        std::vector<std::vector<int>> own;
        std::vector<std::vector<int>> held;
    };

private:

    MPI_Comm comm_;
    int nProcs_;
    int myRank_;

    //- Every rank's cell boxes, lo x y z, hi x y z each: rank p's are
    //  boxes_[6 first_[p]] to boxes_[6 first_[p + 1]] (none: no cells)
    std::vector<double> boxes_;
    std::vector<int> first_;
    double tolerance_;

    links all_;
    links shared_;
    int nHeld_;
    std::vector<int> ownRow_;

    mutable std::vector<std::vector<double>> sendBuf_;
    mutable std::vector<std::vector<double>> recvBuf_;
    mutable std::vector<MPI_Request> requests_;

    //- Post the receives of recvBuf_ and the sends of sendBuf_, wait for all
    void transfer(const std::vector<std::vector<int>>& from,
        const std::vector<std::vector<int>>& to, int k) const;

public:

    //- This rank's cell boxes (lo x y z, hi x y z each; none for no
    //  cells): one per piece, as a rank may hold cells at both ends of a
    //  tank, whose one box would reach every particle. Collective.
    particleMap(MPI_Comm comm, const std::vector<double>& boxes);

    //- Whether a point lies within reach of rank p's cells
    bool reaches(int p, const double x[3], double reach) const;

    //- Decide where the n owned particles go (reach[i] around the point
    //  in the first three columns of row i of ownerRows, k columns), write
    //  into each row's last column how many ranks hold it, and send each
    //  row once to every rank that holds it: the copies' rows arrive in
    //  heldRows, in the order of the links. Collective.
    void distribute(int n, std::vector<double>& ownerRows, int k,
        const std::vector<double>& reach, std::vector<double>& heldRows);

    int nHeld() const { return nHeld_; }

    //- Owners' rows (k columns) to their copies' rows; without self, only
    //  the copies other ranks own
    void forward(const links& l, const double* owner, int k, double* held,
        bool self = true) const;

    //- Copies' rows (k columns) added onto their owners' rows; without
    //  self, only the copies of other ranks' particles
    void reverse(const links& l, const double* held, int k, double* owner,
        bool self = true) const;

    //- For each held copy, its row among this rank's own particles, or -1
    //  for a copy of another rank's
    const std::vector<int>& ownRow() const { return ownRow_; }

    const links& all() const { return all_; }
    const links& shared() const { return shared_; }
};

} // End namespace Foam

#endif
