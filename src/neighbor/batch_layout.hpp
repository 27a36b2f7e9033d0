#pragma once
/// \file The half list (or any list of runs of consecutive indices) packed for one SIMD target's
/// vector width. The StripList packs 8-lane `Batch`es (AVX-512: one vector each); a target with
/// 4 lanes (AVX2) or 2 (SSE4, NEON) or 1 (the portable fallback) gets the same runs packed into
/// batches of its own width, so that every batch is one vector there too.
///
/// Targets without masked loads (SSE4, NEON, the fallback) read whole vectors, so their batches
/// are placed (`BatchLayout::inBounds`): each run sits at the lane offset that keeps its whole
/// window [base, base + lanes) inside [0, n), the lanes outside the run masked off as usual.
/// Targets with masked loads and stores (AVX-512, AVX2) touch only the lanes of the mask and
/// take the runs from lane 0 as `StripList::packRuns` does (where hiBase may lie below 0).
#include <algorithm>
#include <bit>
#include <cstdint>
#include <vector>

#include "core/error.hpp"
#include "neighbor/strip_list.hpp"

namespace rbcsph::neighbor {

/// How one target reads batches: lanes per batch (1, 2, 4 or 8) and whether every lane's
/// window must lie inside the arrays.
struct BatchLayout {
    std::uint32_t lanes = 8;
    bool inBounds = false;
    friend bool operator==(const BatchLayout&, const BatchLayout&) = default;
};

/// Pack runs (in increasing order of index, none empty) into batches of `lanes` lanes of at
/// most two runs each, every run's window [base, base + lanes) inside [0, n), for n >= lanes:
/// a run that would reach past n is shifted to higher lanes (its base then lies below its first
/// index); a second run that does not fit after the first starts the next batch.
template <std::uint32_t Lanes, class Emit>
void packRunsInBounds(const StripList::Range* runs, std::size_t count, std::uint32_t n, Emit&& emit) {
    static_assert(Lanes <= 8, "a Batch holds at most 8 lanes");
    if (count == 0) return;
    RBCSPH_CHECK_GE(n, Lanes);
    StripList::Batch cur;
    std::uint32_t used = 0;  // lanes of cur before the next free one
    auto flush = [&] {
        if (cur.hiMask == 0) cur.hiBase = static_cast<std::int32_t>(cur.lo);  // a valid window too
        emit(cur);
        cur = StripList::Batch{};
        used = 0;
    };
    for (std::size_t k = 0; k < count; ++k)
        for (std::uint32_t j = runs[k].begin; j < runs[k].end;) {
            // The first lane u >= used whose window j - u + [0, Lanes) ends inside n, and
            // starts at or above 0 (u <= j).
            const std::uint32_t u = std::max(used, j + Lanes > n ? j + Lanes - n : 0u);
            if (u >= Lanes || u > j) {  // no room left in cur (cur is never empty here)
                flush();
                continue;
            }
            const std::uint32_t take = std::min(runs[k].end - j, Lanes - u);
            const auto bits = static_cast<std::uint8_t>(((1u << take) - 1u) << u);
            if (cur.loMask == 0) {
                cur.lo = j - u;
                cur.loMask = bits;
            } else {
                cur.hiBase = static_cast<std::int32_t>(j - u);
                cur.hiMask = bits;
            }
            used = u + take;
            j += take;
            if (used == Lanes || cur.hiMask != 0) flush();
        }
    if (used > 0) flush();
}

/// Pack runs for a layout (see packRunsInBounds and StripList::packRuns).
template <class Emit>
void packRunsFor(BatchLayout layout, const StripList::Range* runs, std::size_t count, std::uint32_t n,
                 Emit&& emit) {
    auto plain = [&]<std::uint32_t L>() {
        if (layout.inBounds) packRunsInBounds<L>(runs, count, n, emit);
        else StripList::packRuns<StripList::Batch, L>(runs, count, emit);
    };
    switch (layout.lanes) {
        case 1: plain.template operator()<1>(); break;
        case 2: plain.template operator()<2>(); break;
        case 4: plain.template operator()<4>(); break;
        case 8: plain.template operator()<8>(); break;
        default: RBCSPH_CHECK(false && "a batch has 1, 2, 4 or 8 lanes");
    }
}

/// The runs of one particle's batches (those of StripList::batches(i)), consecutive pieces of
/// one run joined again: the runs packRuns was given, in their order.
inline void runsOfBatches(const StripList::Batch* bt, std::uint32_t nb, std::vector<StripList::Range>& out) {
    out.clear();
    auto add = [&](std::uint32_t b, std::uint32_t e) {
        if (!out.empty() && out.back().end == b) out.back().end = e;
        else out.push_back({b, e});
    };
    for (std::uint32_t k = 0; k < nb; ++k) {
        const std::uint32_t lo = bt[k].loMask, hi = bt[k].hiMask;
        // The first run fills lanes from 0 on, the second the lanes after it.
        const auto nlo = static_cast<std::uint32_t>(std::popcount(lo));
        if (nlo > 0) add(bt[k].lo, bt[k].lo + nlo);
        if (hi != 0) {
            const auto first = static_cast<std::uint32_t>(std::countr_zero(hi));
            const auto b = static_cast<std::uint32_t>(bt[k].hiBase + static_cast<std::int32_t>(first));
            add(b, b + static_cast<std::uint32_t>(std::popcount(hi)));
        }
    }
}

/// A half list (or a wall's candidates) repacked for one layout: particle i's batches are
/// batches[start[i], start[i + 1]).
struct PackedBatches {
    BatchLayout layout;
    std::vector<std::uint32_t> start;
    std::vector<StripList::Batch> batches;
};

/// The half list of `list` packed for `layout` (FluidForces' and the viscous operator's
/// copies for the targets whose layout is not the list's own 8 masked lanes).
inline void packHalfList(const StripList& list, BatchLayout layout, PackedBatches& out) {
    const std::size_t n = list.size();
    out.layout = layout;
    out.start.assign(n + 1, 0);
    out.batches.clear();
    std::vector<StripList::Range> runs;
    for (std::size_t i = 0; i < n; ++i) {
        runsOfBatches(list.batches(i), list.batchCount(i), runs);
        packRunsFor(layout, runs.data(), runs.size(), static_cast<std::uint32_t>(n),
                    [&](const StripList::Batch& b) { out.batches.push_back(b); });
        out.start[i + 1] = static_cast<std::uint32_t>(out.batches.size());
    }
}

}  // namespace rbcsph::neighbor
