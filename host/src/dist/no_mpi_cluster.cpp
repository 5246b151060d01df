// join_cluster in a gilab built without MPI: one process, and a clear refusal when a launcher
// started several.
#include "dist/cluster.hpp"

#include "util/error.hpp"

namespace gilab {

std::unique_ptr<Cluster> join_cluster(int&, char**&) {
    int n = launcher_world_size();
    if (n > 1)
        throw Error("this gilab was built without MPI, so it cannot run as one of the " +
                    std::to_string(n) +
                    " ranks mpirun started (install libopenmpi-dev, configure again and rebuild; "
                    "GILAB_NO_MPI=1 runs each rank as a render of its own)");
    return single_process();
}

} // namespace gilab
