#include "child.hpp"

#include "util/error.hpp"

#include <fcntl.h>
#include <spawn.h>
#include <sys/resource.h>
#include <sys/wait.h>
#include <unistd.h>

#include <cerrno>
#include <chrono>
#include <cstring>
#include <filesystem>
#include <fstream>

extern char** environ;

namespace gilab {

namespace {

std::string last_line(const std::string& path) {
    std::ifstream in(path);
    std::string line, last;
    while (std::getline(in, line))
        if (!line.empty()) last = line;
    return last;
}

} // namespace

ChildResult run_self(const std::vector<std::string>& args, const std::string& log_path) {
    std::string exe = std::filesystem::read_symlink("/proc/self/exe").string();
    std::vector<std::string> all = {exe};
    all.insert(all.end(), args.begin(), args.end());
    std::vector<char*> argv;
    for (std::string& a : all)
        argv.push_back(a.data());
    argv.push_back(nullptr);

    // A render of its own, also when this process is a rank of an MPI run: the environment
    // mpirun gave this process would make the child try to join that run.
    // Its image module is loaded before it renders, so that its render time is the integrator's.
    std::vector<std::string> env_strings = {"GILAB_NO_MPI=1", "GILAB_RENDER_TIME_ALONE=1"};
    for (char** e = environ; *e; ++e)
        if (std::strncmp(*e, "GILAB_NO_MPI=", 13) != 0 &&
            std::strncmp(*e, "GILAB_RENDER_TIME_ALONE=", 24) != 0)
            env_strings.push_back(*e);
    std::vector<char*> env;
    for (std::string& e : env_strings)
        env.push_back(e.data());
    env.push_back(nullptr);

    posix_spawn_file_actions_t fa;
    posix_spawn_file_actions_init(&fa);
    posix_spawn_file_actions_addopen(&fa, STDOUT_FILENO, log_path.c_str(),
                                     O_WRONLY | O_CREAT | O_TRUNC, 0644);
    posix_spawn_file_actions_adddup2(&fa, STDOUT_FILENO, STDERR_FILENO);
    auto t0 = std::chrono::steady_clock::now();
    pid_t pid = 0;
    int rc = posix_spawn(&pid, exe.c_str(), &fa, nullptr, argv.data(), env.data());
    posix_spawn_file_actions_destroy(&fa);
    if (rc != 0) throw Error("cannot start '" + exe + "': " + std::strerror(rc));

    int status = 0;
    rusage ru{};
    while (wait4(pid, &status, 0, &ru) < 0)
        if (errno != EINTR) throw Error(std::string("waiting for a render: ") + strerror(errno));
    ChildResult r;
    r.wall_seconds = std::chrono::duration<double>(std::chrono::steady_clock::now() - t0).count();
    r.cpu_seconds = double(ru.ru_utime.tv_sec + ru.ru_stime.tv_sec) +
                    1e-6 * double(ru.ru_utime.tv_usec + ru.ru_stime.tv_usec);
    r.peak_rss_mib = double(ru.ru_maxrss) / 1024.0; // KiB on Linux
    r.exit_code = WIFEXITED(status) ? WEXITSTATUS(status) : 128 + WTERMSIG(status);
    if (r.exit_code != 0) {
        r.last_error = last_line(log_path);
        if (WIFSIGNALED(status))
            r.last_error = std::string("killed by ") + strsignal(WTERMSIG(status)) +
                           (r.last_error.empty() ? "" : "; last output: " + r.last_error);
    }
    return r;
}

} // namespace gilab
