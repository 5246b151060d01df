// The ranks of a distributed run: what the renderer, the film and the CLI need from MPI, behind
// an interface so that the host library, its tests and the Python module do not link MPI. The
// executable provides the implementation (mpi_cluster.cpp, or no_mpi_cluster.cpp in a build
// without MPI). Every call is collective: all ranks make it, in the same order.
#pragma once

#include <cstddef>
#include <cstdint>
#include <memory>
#include <string>
#include <vector>

namespace gilab {

class Cluster {
  public:
    virtual ~Cluster() = default;
    virtual int rank() const = 0;
    virtual int size() const = 0;
    virtual const std::string& host() const = 0; // this rank's host name

    bool root() const { return rank() == 0; }
    // The rank that takes share `i` of work dealt out round-robin: tile i of every pass
    // (interleaved, so that each rank gets tiles from all over the image), compare's row i.
    int share_owner(size_t i) const { return int(i % size_t(size())); }

    // The element-wise sum over the ranks, into rank 0's `data` (the others' stay as they are).
    // Where exactly one rank holds a non-zero value the sum is that value, bit for bit.
    virtual void sum_to_root(double* data, size_t n) = 0;
    // The largest of the ranks' values, on every rank.
    virtual int64_t max_all(int64_t v) = 0;
    // Rank 0's bytes, on every rank.
    virtual void broadcast(std::string& bytes) = 0;
    // Point to point, to rank 0 and at rank 0 from one rank: what one rank sends arrives in the
    // order sent. For large data that already has a home on both sides (the film's tiles).
    virtual void send_to_root(const void* data, size_t bytes) = 0;
    virtual void receive_from(int rank, void* data, size_t bytes) = 0;
    // Every rank's bytes, in rank order, at rank 0; empty elsewhere.
    virtual std::vector<std::string> gather(const std::string& mine) = 0;
    // Ends every rank of the run at once (after a failure that the others cannot know of).
    [[noreturn]] virtual void abort(int exit_code) = 0;

    // "rank 1 (of 3) on host-a": how messages name a rank.
    std::string describe() const {
        return "rank " + std::to_string(rank()) + " (of " + std::to_string(size()) + ") on " +
               host();
    }
};

// Joins the run this process was started in: MPI when mpirun (or a scheduler through PMI/PMIx)
// started it, else a cluster of one. Throws when started as one of several ranks by a gilab
// built without MPI. Lives until the end of main (MPI_Finalize on destruction).
std::unique_ptr<Cluster> join_cluster(int& argc, char**& argv);

// The number of ranks a launcher announced in the environment (Open MPI's mpirun, or PMI as
// MPICH's and Slurm's set it); 0 when none did. GILAB_NO_MPI=1 makes it 0: the renders `gilab
// compare` starts inherit the environment of a rank, and must run as processes of their own.
int launcher_world_size();

// A cluster of this process alone.
std::unique_ptr<Cluster> single_process();

} // namespace gilab
