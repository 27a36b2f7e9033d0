/// \file Running the real rbcsph binary from a test: scratch directories named per process
/// (two checkouts' suites may run side by side), a child with its output to a log, its exit
/// code, a file's bytes. Shared by the regression tests that kill, interrupt and resume runs.
#pragma once

#include <fcntl.h>
#include <sys/wait.h>
#include <unistd.h>

#include <filesystem>
#include <fstream>
#include <sstream>
#include <string>
#include <vector>

namespace rbcsph::test {

inline const std::string kBin = RBCSPH_BINARY;

/// An empty path under the temp directory: PREFIX_PID_NAME (removed if it exists).
inline std::filesystem::path scratch(const std::string& prefix, const std::string& name) {
    const std::filesystem::path p =
        std::filesystem::temp_directory_path() / (prefix + "_" + std::to_string(::getpid()) + "_" + name);
    std::filesystem::remove_all(p);
    return p;
}

/// Start rbcsph with args (stdout/stderr to `log`); returns the pid.
inline pid_t spawn(const std::vector<std::string>& args, const std::filesystem::path& log) {
    const pid_t pid = ::fork();
    if (pid == 0) {
        const int fd = ::open(log.c_str(), O_WRONLY | O_CREAT | O_TRUNC, 0644);
        ::dup2(fd, 1);
        ::dup2(fd, 2);
        std::vector<char*> argv;
        argv.push_back(const_cast<char*>(kBin.c_str()));
        for (const auto& a : args) argv.push_back(const_cast<char*>(a.c_str()));
        argv.push_back(nullptr);
        ::execv(kBin.c_str(), argv.data());
        ::_exit(127);
    }
    return pid;
}

/// Exit code of a finished child (128 + signal if killed).
inline int waitFor(pid_t pid) {
    int st = 0;
    ::waitpid(pid, &st, 0);
    return WIFEXITED(st) ? WEXITSTATUS(st) : 128 + WTERMSIG(st);
}

inline int run(const std::vector<std::string>& args, const std::filesystem::path& log) {
    return waitFor(spawn(args, log));
}

inline std::string slurp(const std::filesystem::path& p) {
    std::ifstream in(p, std::ios::binary);
    std::ostringstream s;
    s << in.rdbuf();
    return s.str();
}

}  // namespace rbcsph::test
