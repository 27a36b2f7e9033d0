// core/team.hpp: the team's spin barrier orders every thread's writes before it against every
// read after it, is reusable at once, and teamBarrier() waits on the barrier of the region that
// declared it (OpenMP's otherwise).
#include <gtest/gtest.h>
#include <omp.h>

#include <atomic>
#include <vector>

#include "core/team.hpp"

namespace {
using rbcsph::SpinBarrier;
using rbcsph::TeamBarrierScope;
using rbcsph::teamBarrier;

// Each round every thread writes its slot with the round's number, waits, and reads every
// slot: all must hold this round (the writes before the barrier are seen after it); a second
// wait keeps the next round's writes away from this round's reads. Any reordering across the
// barrier, or a thread let through early, shows as a stale or too new value in some round.
void checkRounds(int threads, int rounds, bool viaScope) {
    std::vector<long> slot(static_cast<std::size_t>(threads) * 16, -1);  // 16 apart: own cache lines
    std::atomic<long> wrong{0};
    SpinBarrier barrier;
#pragma omp parallel num_threads(threads)
    {
        const TeamBarrierScope scope(barrier);
        const int t = omp_get_thread_num(), nt = omp_get_num_threads();
        auto wait = [&] {
            if (viaScope) teamBarrier();
            else barrier.wait(nt);
        };
        for (long r = 0; r < rounds; ++r) {
            slot[static_cast<std::size_t>(t) * 16] = r;
            wait();
            for (int k = 0; k < nt; ++k)
                if (slot[static_cast<std::size_t>(k) * 16] != r) wrong.fetch_add(1, std::memory_order_relaxed);
            wait();
        }
    }
    EXPECT_EQ(wrong.load(), 0) << threads << " threads";
}

TEST(SpinBarrier, OrdersWritesBeforeItAgainstReadsAfterIt) {
    // Exact: no value may be stale or early (the barrier's guarantee; 20,000 rounds give the
    // threads many chances to race on a 2-core machine and on larger ones).
    for (int threads : {1, 2, 3, 4}) checkRounds(threads, 20000, false);
}

TEST(SpinBarrier, TeamBarrierWaitsOnTheRegionsOwn) {
    for (int threads : {1, 2, 4}) checkRounds(threads, 20000, true);
}

TEST(SpinBarrier, ScopeRestoresTheOuterBarrierAndALevelWithoutOneFallsBackToOpenMp) {
    // A nested region (one thread when nesting is off, as by default) has no scope of its own:
    // teamBarrier() there is OpenMP's (a team of one: returns at once), and the outer region's
    // barrier is the one in force again after it.
    SpinBarrier outer;
    std::atomic<long> wrong{0};
    std::vector<long> slot(2 * 16, -1);
#pragma omp parallel num_threads(2)
    {
        const TeamBarrierScope scope(outer);
        const int t = omp_get_thread_num(), nt = omp_get_num_threads();
#pragma omp parallel num_threads(1)
        teamBarrier();
        for (long r = 0; r < 1000; ++r) {
            slot[static_cast<std::size_t>(t) * 16] = r;
            teamBarrier();
            for (int k = 0; k < nt; ++k)
                if (slot[static_cast<std::size_t>(k) * 16] != r) wrong.fetch_add(1, std::memory_order_relaxed);
            teamBarrier();
        }
    }
    EXPECT_EQ(wrong.load(), 0);
    // Outside every region teamBarrier() is a no-op.
    teamBarrier();
}

}  // namespace
