#include "dist/cluster.hpp"

#include <unistd.h>

#include <cstdlib>

namespace gilab {

namespace {

class SingleProcess final : public Cluster {
  public:
    SingleProcess() {
        char name[256] = {};
        gethostname(name, sizeof name - 1);
        host_ = name;
    }
    int rank() const override { return 0; }
    int size() const override { return 1; }
    const std::string& host() const override { return host_; }
    void sum_to_root(double*, size_t) override {}
    int64_t max_all(int64_t v) override { return v; }
    void broadcast(std::string&) override {}
    void send_to_root(const void*, size_t) override {}
    void receive_from(int, void*, size_t) override {}
    std::vector<std::string> gather(const std::string& mine) override { return {mine}; }
    [[noreturn]] void abort(int exit_code) override { _exit(exit_code); }

  private:
    std::string host_;
};

} // namespace

std::unique_ptr<Cluster> single_process() { return std::make_unique<SingleProcess>(); }

int launcher_world_size() {
    if (const char* off = std::getenv("GILAB_NO_MPI"); off && *off && std::string(off) != "0")
        return 0;
    for (const char* name : {"OMPI_COMM_WORLD_SIZE", "PMI_SIZE"})
        if (const char* v = std::getenv(name); v && *v) return std::atoi(v);
    return 0;
}

} // namespace gilab
