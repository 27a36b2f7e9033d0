#pragma once
/// \file Sums in a fixed order: a vector is cut into chunks of kReductionChunk entries, each
/// chunk is summed on its own (one thread) as four interleaved partial sums (entries k with
/// k - chunk start = 0, 1, 2, 3 mod 4; then (s0 + s1) + (s2 + s3)), and the chunks' sums are
/// added in chunk order. The result therefore depends on the vector alone, not on the number
/// of threads that computed the chunks (the thread-count independence of docs/reliability.md
/// extends to the solver). Four sums in turn, not one: a single running sum waits for each
/// addition's latency.
#include <cstddef>
#include <span>
#include <vector>

#include "core/types.hpp"

namespace rbcsph::solver {

/// Entries per chunk of a fixed-order sum. Small enough that a team's threads get about equal
/// shares of the shear case's 4,832-entry vectors (19 chunks: 10 and 9; at 1,024 entries 3 and 2,
/// and the conjugate-gradient loop's passes waited for the first thread: shear.toml 1 ms on two
/// threads, the viscosity phase 2.07 -> 1.90 s).
inline constexpr std::size_t kReductionChunk = 256;
/// solveCg and dot called from serial code open a parallel region only from this size on (the
/// chunks are the same, so the result is too; only the fork/join cost is saved). Called by
/// every thread of a region, the solver shares its loops out whatever the size (core/team.hpp).
inline constexpr std::size_t kParallelMinEntries = 1 << 15;

/// Entries [k0, k1) of one chunk summed in the order above, two sums at once: g(k, a, b) adds
/// entry k's shares to the partial sums a and b (references to one of four each).
template <class G>
void chunkPartials2(std::size_t k0, std::size_t k1, Real (&a)[4], Real (&b)[4], G&& g) {
    a[0] = a[1] = a[2] = a[3] = 0;
    b[0] = b[1] = b[2] = b[3] = 0;
    std::size_t k = k0;
    for (; k + 4 <= k1; k += 4) {
        g(k, a[0], b[0]);
        g(k + 1, a[1], b[1]);
        g(k + 2, a[2], b[2]);
        g(k + 3, a[3], b[3]);
    }
    for (std::size_t u = 0; k < k1; ++k, ++u) g(k, a[u], b[u]);
}
/// The same for one sum: g(k, s).
template <class G>
void chunkPartials(std::size_t k0, std::size_t k1, Real (&s)[4], G&& g) {
    Real unused[4];
    chunkPartials2(k0, k1, s, unused, [&g](std::size_t k, Real& a, Real&) { g(k, a); });
}
inline Real combine(const Real (&s)[4]) { return (s[0] + s[1]) + (s[2] + s[3]); }

/// sum_k a_k b_k in the fixed order above.
Real dot(std::span<const Real> a, std::span<const Real> b);

/// Per-chunk partial sums of f(k) over k in [0, n), then added in chunk order. f must be pure.
/// `partials` is scratch (resized). The building block of dot() and of the solver's fused loops.
template <class F>
Real chunkedSum(std::size_t n, F&& f, std::vector<Real>& partials) {
    const std::size_t chunks = (n + kReductionChunk - 1) / kReductionChunk;
    partials.assign(chunks, 0.0);
    Real* part = partials.data();
#pragma omp parallel for schedule(static) if (n >= kParallelMinEntries)
    for (std::size_t c = 0; c < chunks; ++c) {
        const std::size_t k0 = c * kReductionChunk;
        const std::size_t k1 = k0 + kReductionChunk < n ? k0 + kReductionChunk : n;
        Real s[4];
        chunkPartials(k0, k1, s, [&f](std::size_t k, Real& acc) { acc += f(k); });
        part[c] = combine(s);
    }
    Real total = 0;
    for (std::size_t c = 0; c < chunks; ++c) total += part[c];
    return total;
}

}  // namespace rbcsph::solver
