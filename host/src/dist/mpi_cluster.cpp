// The cluster over MPI (Open MPI from Debian). Linked into the gilab executable only.
#include "dist/cluster.hpp"

#include "util/error.hpp"

#include <mpi.h>

#include <unistd.h>

#include <algorithm>
#include <climits>
#include <cstdio>

namespace gilab {

namespace {

// MPI counts are ints: large buffers go in pieces of at most this many elements.
constexpr size_t kChunk = size_t(1) << 26;

class MpiCluster final : public Cluster {
  public:
    MpiCluster(int& argc, char**& argv) {
        int provided = 0;
        // Only the main thread calls MPI; TBB's workers never do.
        MPI_Init_thread(&argc, &argv, MPI_THREAD_FUNNELED, &provided);
        MPI_Comm_rank(MPI_COMM_WORLD, &rank_);
        MPI_Comm_size(MPI_COMM_WORLD, &size_);
        char name[MPI_MAX_PROCESSOR_NAME];
        int len = 0;
        MPI_Get_processor_name(name, &len);
        host_.assign(name, size_t(len));
    }
    ~MpiCluster() override { MPI_Finalize(); }

    int rank() const override { return rank_; }
    int size() const override { return size_; }
    const std::string& host() const override { return host_; }

    void sum_to_root(double* data, size_t n) override {
        for (size_t at = 0; at < n; at += kChunk) {
            int count = int(std::min(kChunk, n - at));
            if (rank_ == 0)
                MPI_Reduce(MPI_IN_PLACE, data + at, count, MPI_DOUBLE, MPI_SUM, 0, MPI_COMM_WORLD);
            else
                MPI_Reduce(data + at, nullptr, count, MPI_DOUBLE, MPI_SUM, 0, MPI_COMM_WORLD);
        }
    }

    int64_t max_all(int64_t v) override {
        long long in = v, out = 0;
        MPI_Allreduce(&in, &out, 1, MPI_LONG_LONG, MPI_MAX, MPI_COMM_WORLD);
        return out;
    }

    void broadcast(std::string& bytes) override {
        long long n = (long long)bytes.size();
        MPI_Bcast(&n, 1, MPI_LONG_LONG, 0, MPI_COMM_WORLD);
        bytes.resize(size_t(n));
        for (size_t at = 0; at < size_t(n); at += kChunk)
            MPI_Bcast(bytes.data() + at, int(std::min(kChunk, size_t(n) - at)), MPI_CHAR, 0,
                      MPI_COMM_WORLD);
    }

    void send_to_root(const void* data, size_t bytes) override {
        const char* p = static_cast<const char*>(data);
        for (size_t at = 0; at < bytes; at += kChunk)
            MPI_Send(p + at, int(std::min(kChunk, bytes - at)), MPI_CHAR, 0, 2, MPI_COMM_WORLD);
    }
    void receive_from(int rank, void* data, size_t bytes) override {
        char* p = static_cast<char*>(data);
        for (size_t at = 0; at < bytes; at += kChunk)
            MPI_Recv(p + at, int(std::min(kChunk, bytes - at)), MPI_CHAR, rank, 2, MPI_COMM_WORLD,
                     MPI_STATUS_IGNORE);
    }

    // Rank by rank: the pieces can be large (a compare run's images), and rank 0 takes them
    // one after the other instead of holding a second copy of all of them in flight.
    std::vector<std::string> gather(const std::string& mine) override {
        std::vector<std::string> all;
        if (rank_ == 0) {
            all.resize(size_t(size_));
            all[0] = mine;
            for (int r = 1; r < size_; ++r) {
                long long n = 0;
                MPI_Recv(&n, 1, MPI_LONG_LONG, r, 0, MPI_COMM_WORLD, MPI_STATUS_IGNORE);
                all[size_t(r)].resize(size_t(n));
                for (size_t at = 0; at < size_t(n); at += kChunk)
                    MPI_Recv(all[size_t(r)].data() + at, int(std::min(kChunk, size_t(n) - at)),
                             MPI_CHAR, r, 1, MPI_COMM_WORLD, MPI_STATUS_IGNORE);
            }
        } else {
            long long n = (long long)mine.size();
            MPI_Send(&n, 1, MPI_LONG_LONG, 0, 0, MPI_COMM_WORLD);
            for (size_t at = 0; at < mine.size(); at += kChunk)
                MPI_Send(mine.data() + at, int(std::min(kChunk, mine.size() - at)), MPI_CHAR, 0, 1,
                         MPI_COMM_WORLD);
        }
        return all;
    }

    [[noreturn]] void abort(int exit_code) override {
        std::fflush(stderr);
        MPI_Abort(MPI_COMM_WORLD, exit_code);
        _exit(exit_code); // MPI_Abort does not return; this is for the compiler
    }

  private:
    int rank_ = 0, size_ = 1;
    std::string host_;
};

} // namespace

std::unique_ptr<Cluster> join_cluster(int& argc, char**& argv) {
    if (launcher_world_size() < 1) return single_process();
    return std::make_unique<MpiCluster>(argc, argv);
}

} // namespace gilab
