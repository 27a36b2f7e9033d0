#pragma once
/// \file The run directory: creation rules and run.json (build and run information).
#include <filesystem>
#include <string>

#include "io/json_writer.hpp"

namespace rbcsph::io {

/// Make `dir` ready for a new run. If it exists and is not empty: UserError unless `overwrite`,
/// in which case its contents are removed. Creates parents. Unwritable -> UserError.
void prepareOutputDir(const std::filesystem::path& dir, bool overwrite);

/// Version, git commit, compiler, build type and flags, OpenMP threads, host, start time (UTC).
Json buildInfoJson(int threads, const std::string& commandLine);

/// Current UTC time as ISO 8601 (e.g. "2026-12-14T15:37:00Z").
std::string utcNow();

}  // namespace rbcsph::io
