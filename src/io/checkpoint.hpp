#pragma once
/// \file Checkpoints: the whole state of a run in one binary file, so that a resumed run
/// continues bit for bit where it stopped (docs/reliability.md).
///
/// Layout (little-endian): magic "RBCSPHCK", u32 format version, u64 payload size, payload,
/// u64 FNV-1a checksum of the payload. Payload: f64 time, i64 step, u64 particle count, every
/// field of ParticleSet's field table in table order (name-tagged), then named f64 arrays of
/// extra state (output counters, metric histories). Written to FILE.tmp, fsync'ed, and renamed;
/// the previous checkpoint is kept as FILE.prev until the new one is complete.
#include <cstdint>
#include <filesystem>
#include <map>
#include <string>
#include <vector>

#include "core/particles.hpp"

namespace rbcsph::io {

/// 2: the particle table gained avx, avy (the implicit viscous step's warm start).
inline constexpr std::uint32_t kCheckpointVersion = 2;

struct Checkpoint {
    Real time = 0;
    long long step = 0;
    ParticleSet particles;
    std::map<std::string, std::vector<Real>> extra;
};

/// Write atomically; an existing FILE becomes FILE.prev first (after the new one is complete).
void writeCheckpoint(const std::filesystem::path& file, const Checkpoint& c);

/// Read and verify (magic, version, size, checksum, field names). Throws UserError naming the
/// file and what is wrong.
Checkpoint readCheckpoint(const std::filesystem::path& file);

}  // namespace rbcsph::io
