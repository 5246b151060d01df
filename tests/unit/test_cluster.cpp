// The cluster of one process, and a build without MPI started by mpirun (no_mpi_cluster.cpp).
#include "dist/agreement.hpp"
#include "dist/cluster.hpp"
#include "util/error.hpp"

#include <gtest/gtest.h>

#include <cstdlib>

using namespace gilab;

namespace {

// Sets environment variables for one test and restores them after.
class Env {
  public:
    void set(const char* name, const char* value) {
        const char* old = std::getenv(name);
        saved_.push_back({name, old ? old : "", old != nullptr});
        setenv(name, value, 1);
    }
    ~Env() {
        for (auto it = saved_.rbegin(); it != saved_.rend(); ++it)
            it->had ? setenv(it->name.c_str(), it->value.c_str(), 1) : unsetenv(it->name.c_str());
    }

  private:
    struct Saved {
        std::string name, value;
        bool had;
    };
    std::vector<Saved> saved_;
};

int argc = 1;
char arg0[] = "gilab";
char* args[] = {arg0, nullptr};
char** argv = args;

TEST(Cluster, WithoutALauncherIsThisProcessAlone) {
    Env env;
    env.set("OMPI_COMM_WORLD_SIZE", "");
    env.set("PMI_SIZE", "");
    auto c = join_cluster(argc, argv);
    EXPECT_EQ(c->size(), 1);
    EXPECT_TRUE(c->root());
    EXPECT_FALSE(c->host().empty());
    double x[2] = {1.5, -2};
    c->sum_to_root(x, 2);
    EXPECT_EQ(x[0], 1.5);
    EXPECT_EQ(c->max_all(7), 7);
    EXPECT_EQ(c->gather("mine"), std::vector<std::string>{"mine"});
}

TEST(Cluster, ABuildWithoutMpiRefusesToBeOneOfSeveralRanks) {
    Env env;
    env.set("OMPI_COMM_WORLD_SIZE", "3");
    try {
        join_cluster(argc, argv);
        FAIL() << "no error";
    } catch (const Error& e) {
        std::string m = e.what();
        EXPECT_NE(m.find("built without MPI"), std::string::npos) << m;
        EXPECT_NE(m.find("3 ranks"), std::string::npos) << m;
    }
    // The renders `gilab compare` starts from a rank are processes of their own.
    env.set("GILAB_NO_MPI", "1");
    EXPECT_EQ(join_cluster(argc, argv)->size(), 1);
    EXPECT_EQ(launcher_world_size(), 0);
}

TEST(Cluster, SetUpAgreementOfOneProcessReportsItsFailure) {
    auto c = single_process();
    testing::internal::CaptureStderr();
    bool ok = agree_on_setup(*c, []() -> std::string { throw Error("no such scene"); });
    std::string err = testing::internal::GetCapturedStderr();
    EXPECT_FALSE(ok);
    EXPECT_EQ(err, "gilab: error: no such scene\n");
    EXPECT_TRUE(agree_on_setup(*c, [] { return std::string("digest"); }));
}

TEST(Cluster, InputsDigestDependsOnArgumentsAndFileContents) {
    EXPECT_EQ(inputs_digest({"a", "b"}, {}), inputs_digest({"a", "b"}, {}));
    EXPECT_NE(inputs_digest({"a", "b"}, {}), inputs_digest({"ab"}, {}));
    EXPECT_NE(inputs_digest({"a"}, {}),
              inputs_digest({"a"}, {std::string(GILAB_SOURCE_DIR) + "/scenes/cornell-box.xml"}));
}

} // namespace
