#include "io/run_dir.hpp"

#include <unistd.h>

#include <chrono>
#include <ctime>

#include "core/build_info.hpp"
#include "core/error.hpp"
#include "simd/target.hpp"

namespace rbcsph::io {

void prepareOutputDir(const std::filesystem::path& dir, bool overwrite) {
    namespace fs = std::filesystem;
    std::error_code ec;
    if (fs::exists(dir, ec)) {
        if (!fs::is_directory(dir, ec))
            throw UserError(dir.string() + ": --out exists and is not a directory");
        if (!fs::is_empty(dir, ec)) {
            if (!overwrite)
                throw UserError(dir.string() +
                                ": output directory exists and is not empty (use --overwrite to replace it)");
            for (const auto& e : fs::directory_iterator(dir)) fs::remove_all(e.path(), ec);
            if (ec) throw UserError(dir.string() + ": cannot clear output directory: " + ec.message());
        }
    } else {
        fs::create_directories(dir, ec);
        if (ec) throw UserError(dir.string() + ": cannot create output directory: " + ec.message());
    }
    if (::access(dir.c_str(), W_OK) != 0)
        throw UserError(dir.string() + ": output directory is not writable");
}

std::string utcNow() {
    const std::time_t t = std::chrono::system_clock::to_time_t(std::chrono::system_clock::now());
    std::tm tm{};
    gmtime_r(&t, &tm);
    char buf[32];
    std::strftime(buf, sizeof buf, "%Y-%m-%dT%H:%M:%SZ", &tm);
    return buf;
}

Json buildInfoJson(int threads, const std::string& commandLine) {
    char host[256] = {0};
    ::gethostname(host, sizeof host - 1);
    Json j;
    j.set("program", "rbcsph")
        .set("version", build::kVersion)
        .set("git_commit", build::kGitCommit)
        .set("compiler", build::kCompiler)
        .set("build_type", build::kBuildType)
        .set("flags", build::kFlags)
        // The SIMD target the kernels run on (the best this processor has, or RBCSPH_SIMD's).
        .set("simd_target", simd::targetName(simd::chosenTarget()))
        .set("threads", threads)
        .set("host", std::string(host))
        .set("command", commandLine)
        .set("start_time", utcNow());
    return j;
}

}  // namespace rbcsph::io
