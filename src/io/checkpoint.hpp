#pragma once
/// \file Checkpoints: the whole state of a run in one binary file, so that a resumed run
/// continues bit for bit where it stopped (docs/reliability.md).
///
/// Layout (little-endian): magic "RBCSPHCK", u32 format version, u64 payload size, payload,
/// u64 FNV-1a checksum of the payload. Payload: f64 time, i64 step, u64 particle count, every
/// field of ParticleSet's field table in table order (name-tagged), then named f64 arrays of
/// extra state (output counters, metric histories), then (version 2) named texts (the resolved
/// case of a checkpoint written from Python, so that it resumes alone). Written to FILE.tmp,
/// fsync'ed, and renamed; the previous checkpoint is kept as FILE.prev until the new one is
/// complete. Version 1 files (no texts) are still read.
#include <cstdint>
#include <filesystem>
#include <map>
#include <string>
#include <vector>

#include "core/particles.hpp"

namespace rbcsph::io {

/// 1: the first format; 2: named texts after the arrays (the resolved case of a Python
/// checkpoint); 3: the particle table gained avx, avy (the implicit viscous step's warm start;
/// read as 0 from older files, which no implicit step wrote).
inline constexpr std::uint32_t kCheckpointVersion = 3;
/// The oldest version readCheckpoint reads.
inline constexpr std::uint32_t kCheckpointOldestVersion = 1;

struct Checkpoint {
    Real time = 0;
    long long step = 0;
    ParticleSet particles;
    std::map<std::string, std::vector<Real>> extra;
    std::map<std::string, std::string> text;  ///< e.g. "case.resolved_toml" (empty in version 1 files)
};

/// Write atomically; an existing FILE becomes FILE.prev first (after the new one is complete).
void writeCheckpoint(const std::filesystem::path& file, const Checkpoint& c);

/// Read and verify (magic, version, size, checksum, field names). Throws UserError naming the
/// file and what is wrong.
Checkpoint readCheckpoint(const std::filesystem::path& file);

}  // namespace rbcsph::io
