#pragma once
/// \file Per-particle passes shared out between threads in fixed chunks: the kernels run whole
/// vectors from a chunk's start and the last particles one lane at a time, so with chunks of a
/// fixed size (a multiple of every target's lanes) each particle is computed by the same
/// instructions whatever the thread count (results bit-identical between thread counts).
#include <algorithm>
#include <cstddef>

#include "core/team.hpp"
#include "core/types.hpp"

namespace rbcsph::simd {

/// Particles per chunk: a multiple of the widest vector (8 doubles). 256 particles' fifteen
/// arrays (30 kB) stay in a core's L1 between two kernels run on the same chunk, the call per
/// chunk costs a few % of a pass, and the 2,416 particles of the shear case make 10 chunks,
/// 5 for each of two threads.
inline constexpr std::size_t kChunk = 256;

inline std::size_t chunkCount(std::size_t n) noexcept { return (n + kChunk - 1) / kChunk; }

/// f(begin, end) for each chunk of [0, n), shared out between the caller's team (teamFor:
/// all chunks on the calling thread outside a region), then the team's barrier.
template <class F>
void forChunks(std::size_t n, F&& f) {
    teamFor(chunkCount(n), [&](std::size_t c) { f(c * kChunk, std::min(n, (c + 1) * kChunk)); });
}

/// The same in a parallel region of its own (when n >= kParallelMinParticles).
template <class F>
void parallelChunks(std::size_t n, F&& f) {
    teamRegion(n >= kParallelMinParticles, [&] { forChunks(n, f); });
}

}  // namespace rbcsph::simd
