#pragma once
/// \file Neighbour ranges with a skin (a Verlet list made of contiguous index ranges), periodic
/// along x (or not, in a closed box: `Box::periodic`).
///
/// Particles are sorted into horizontal strips (height `R/3`, R = cutoff + skin) and by x
/// within each strip (`sortOrder`; the caller permutes its particles by it). For each particle
/// i and each strip within R, the particles of the strip whose x lies within the chord of the
/// circle of radius R over that strip, trimmed at both ends to the first and last particle
/// within R of i, form one contiguous index range (two where the window wraps around the
/// periodic x boundary). Every particle within R of i at build time is in a range of i, so
/// while no particle has moved more than skin/2 since the build (`needsRebuild`), every pair
/// closer than the cutoff is found. About 1.2 candidates per real neighbour (29 for 24 on the
/// LAMMPS benchmark's lattice, support 3 dx, skin 5 %), read with unit stride (no index
/// lists): loops over a range vectorise.
///
/// Distances are minimum images along x for particles flagged `nearEdge` (within R + skin of
/// the periodic boundary at build time), so particles may wrap across x between builds.
///
/// The half list (Newton's third law): since particles are sorted by strip, the candidates j > i
/// of i are its ranges clipped to indices above i, and each pair appears in exactly one of the
/// two half lists. They are stored as `Batch`es, vectors of 8 lanes filled in order from up to
/// two runs of consecutive indices (short ranges share a vector, long ones are split). A particle of strip s only meets
/// candidates of strips s..s+3, so `blocks` of 3 strips (contiguous index ranges) touch only
/// themselves and the next block: the even blocks can be processed at the same time, then the
/// odd ones, and every particle's sums come in the same order whatever the thread count.
#include <algorithm>
#include <array>
#include <cstdint>
#include <vector>

#include "core/box.hpp"
#include "core/types.hpp"

namespace rbcsph::neighbor {

class StripList {
public:
    /// Contiguous candidates [begin, end) of one particle.
    struct Range {
        std::uint32_t begin = 0, end = 0;
    };
    /// Strips within R of a particle (at most 7 for height R/3), each wrapping at most once.
    static constexpr int kMaxRanges = 16;

    /// Permutation new[k] = old[order[k]] sorting by strip, then x, then old index (cutoff,
    /// skin in m). Call before `build`, and permute the particles by it.
    std::vector<std::uint32_t> sortOrder(const Box& box, Real cutoff, Real skin, const std::vector<Real>& x,
                                         const std::vector<Real>& y);
    /// Build the ranges for particles already in `sortOrder` order; remember the positions.
    void build(const Box& box, Real cutoff, Real skin, const std::vector<Real>& x, const std::vector<Real>& y);
    /// Positions the ranges were built from (for checkpoints: `build` on them, in the same
    /// particle order, gives the same ranges).
    const std::vector<Real>& builtX() const noexcept { return x0_; }
    const std::vector<Real>& builtY() const noexcept { return y0_; }
    /// True if some particle moved more than skin/2 since the build (or nothing was built, or
    /// the particle count changed).
    bool needsRebuild(const std::vector<Real>& x, const std::vector<Real>& y) const;
    /// The same test from the largest squared displacement since the build, measured by the
    /// caller (integrate::kickDrift measures it while it moves the particles) for n particles.
    bool needsRebuild(Real maxDisplacement2, std::size_t n) const noexcept {
        return n != x0_.size() || n == 0 || !(maxDisplacement2 <= 0.25 * skin_ * skin_);
    }

    Real cutoff() const noexcept { return cutoff_; }
    Real skin() const noexcept { return skin_; }
    const Box& box() const noexcept { return box_; }
    std::size_t size() const noexcept { return count_.size(); }
    std::uint32_t rangeCount(std::size_t i) const noexcept { return count_[i]; }
    const Range* ranges(std::size_t i) const noexcept { return &ranges_[i * kMaxRanges]; }
    /// True if distances from i need the minimum image along x.
    bool nearEdge(std::size_t i) const noexcept { return nearEdge_[i] != 0; }
    /// Total candidates over all particles (for the benchmarks).
    std::size_t candidateCount() const;

    /// Eight lanes of the half list from up to two runs of consecutive indices: lane k is index
    /// lo + k where bit k of loMask is set, hiBase + k where bit k of hiMask is set (the second
    /// run starts at lane popcount(loMask); hiBase may be up to 7 below 0). A vector loop loads
    /// each array with two masked loads and stores j's share with two masked stores.
    struct Batch {
        std::uint32_t lo = 0;
        std::int32_t hiBase = 0;
        std::uint8_t loMask = 0, hiMask = 0;
        std::uint8_t mask() const noexcept { return static_cast<std::uint8_t>(loMask | hiMask); }
        std::uint32_t index(std::uint32_t lane) const noexcept {
            return (loMask >> lane & 1u) ? lo + lane : static_cast<std::uint32_t>(hiBase + static_cast<std::int32_t>(lane));
        }
    };
    /// Pack runs of consecutive indices, in order, into batches of 8 lanes of at most two runs
    /// each (a run that does not fit goes on in the next batch); emit(const Batch&) for each.
    /// Other lane counts (Lanes, and a batch type B with the fields of Batch and masks wide
    /// enough) for experiments (bench/bench_mixed_precision.cpp).
    template <class B = Batch, std::uint32_t Lanes = 8, class Emit>
    static void packRuns(const Range* runs, std::size_t count, Emit&& emit) {
        using Mask = decltype(B::loMask);
        static_assert(Lanes <= 8 * sizeof(Mask), "a lane mask too narrow for the lanes");
        B cur;
        std::uint32_t used = 0;
        for (std::size_t k = 0; k < count; ++k)
            for (std::uint32_t j = runs[k].begin; j < runs[k].end;) {
                const std::uint32_t take = std::min(runs[k].end - j, Lanes - used);
                const auto bits = static_cast<Mask>(((1u << take) - 1u) << used);
                if (cur.loMask == 0) {
                    cur.lo = j;  // the first run starts at lane 0
                    cur.loMask = bits;
                } else {
                    cur.hiBase = static_cast<std::int32_t>(j) - static_cast<std::int32_t>(used);
                    cur.hiMask = bits;
                }
                used += take;
                j += take;
                if (used == Lanes || cur.hiMask != 0) {
                    emit(cur);
                    cur = B{};
                    used = 0;
                }
            }
        if (used > 0) {
            cur.hiBase = static_cast<std::int32_t>(cur.lo);
            emit(cur);
        }
    }
    std::uint32_t batchCount(std::size_t i) const noexcept { return batchStart_[i + 1] - batchStart_[i]; }
    const Batch* batches(std::size_t i) const noexcept { return batches_.data() + batchStart_[i]; }
    /// Index of particle i's first batch (i = size(): the total), for sharing out work.
    std::uint32_t batchIndex(std::size_t i) const noexcept { return batchStart_[i]; }
    /// All of them: particle i's batches are [batchStarts()[i], batchStarts()[i + 1]).
    const std::uint32_t* batchStarts() const noexcept { return batchStart_.data(); }
    /// Total batches, and the lanes they use, over all particles (for the benchmarks).
    std::size_t batchTotal() const noexcept { return batches_.size(); }
    std::size_t batchLanesUsed() const;
    /// Blocks of 3 strips (the fewest for which this holds; more blocks share the work between
    /// threads more evenly): particles [blockBegin(b), blockBegin(b + 1)) of block b have
    /// half-list candidates only in blocks b and b + 1.
    std::size_t blockCount() const noexcept { return blockStart_.empty() ? 0 : blockStart_.size() - 1; }
    std::uint32_t blockBegin(std::size_t b) const noexcept { return blockStart_[b]; }
    /// A number no other build of any StripList had (caches keyed on it know when to refresh).
    std::uint64_t generation() const noexcept { return generation_; }
    /// Visit every j > i of the half list with 0 < |r_i - r_j|^2 < cutoff^2: the pairs of
    /// forEachNeighbor with j > i.
    template <class F>
    void forEachHalfNeighbor(std::size_t i, const Real* x, const Real* y, F&& f) const {
        const Batch* bt = batches(i);
        for (std::uint32_t k = 0; k < batchCount(i); ++k)
            for (std::uint32_t lane = 0; lane < 8; ++lane)
                if (bt[k].mask() >> lane & 1u) visitIfNear(i, bt[k].index(lane), x, y, f);
    }

    /// Visit every j != i with 0 < |r_i - r_j|^2 < cutoff^2 (minimum image along x), in a
    /// fixed order: f(j, dx, dy, r2) with (dx, dy) = r_i - r_j.
    template <class F>
    void forEachNeighbor(std::size_t i, const Real* x, const Real* y, F&& f) const {
        const Range* r = ranges(i);
        for (std::uint32_t k = 0; k < count_[i]; ++k)
            for (std::uint32_t j = r[k].begin; j < r[k].end; ++j) visitIfNear(i, j, x, y, f);
    }

private:
    /// f(j, dx, dy, r2) if 0 < r2 < cutoff^2, (dx, dy) = r_i - r_j (minimum image along x for
    /// particles near the periodic edge).
    template <class F>
    void visitIfNear(std::size_t i, std::uint32_t j, const Real* x, const Real* y, F& f) const {
        const Real dx = nearEdge_[i] != 0 ? box_.wrapDx(x[i] - x[j]) : x[i] - x[j];
        const Real dy = y[i] - y[j];
        const Real r2 = dx * dx + dy * dy;
        if (r2 < cutoff_ * cutoff_ && r2 > 0) f(j, dx, dy, r2);
    }

    Box box_{};
    Real cutoff_ = 0, skin_ = 0;
    Real stripHeight_ = 0;
    int strips_ = 0;
    std::vector<std::uint32_t> stripStart_;  ///< first index of each strip (+ end)
    std::vector<Range> ranges_;              ///< kMaxRanges per particle
    std::vector<std::uint8_t> count_, nearEdge_;
    std::vector<Real> x0_, y0_;              ///< positions at build
    std::vector<std::uint32_t> key_;
    std::vector<std::uint32_t> batchStart_;  ///< first batch of each particle (+ end)
    std::vector<Batch> batches_;
    std::vector<std::uint32_t> blockStart_;  ///< first index of each block of 3 strips (+ end)
    std::uint64_t generation_ = 0;
};

}  // namespace rbcsph::neighbor
