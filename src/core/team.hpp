#pragma once
/// \file Code written once for one thread or for every thread of a parallel region ("a team"):
/// its loops are orphaned `omp for`s (shared out between the team's threads, or all run by the
/// one thread outside a region), its serial parts `omp single`s, and every thread computes the
/// same scalars from shared partial sums. Such code can run inside the step's one parallel
/// region (sim::Simulation::step: no fork and join of its own) or, called from serial code, in
/// a region of its own.
///
/// The team's barriers are `teamBarrier()`, not `#pragma omp barrier` or a worksharing
/// construct's implicit one (the loops say `nowait`): libgomp's barrier makes a futex system
/// call every time, even in a team of one thread (measured on the development guest: 1.0 us a
/// barrier with one thread, 1.3 us with two, against ~0.2 us for a cache line handed between
/// its two cores, bench/bench_cores.cpp), and the implicit step takes 30-40 of them a step.
#include <atomic>
#include <thread>
#include <utility>

#if defined(_OPENMP)
#include <omp.h>
#endif

namespace rbcsph {

/// Waits until done() by spinning: a short spin with the processor's pause hint, then yielding
/// the core; yielding at once when the team of `threads` has more threads than the process may
/// run on (SpinBarrier::cores(), as libgomp throttles its own spin then). No system call while
/// the threads have cores of their own. The team's barriers and the pair loop's flags
/// (FluidForces::waitFor) wait through it.
template <class Done>
void spinUntil(int threads, Done&& done) noexcept;

/// A barrier for the threads of one team that waits by spinning (spinUntil). Every write a
/// thread made before wait() is visible to every thread after it (the arrivals' release, the
/// last arrival's acquire and release of the generation). Reusable at once: a thread that
/// leaves and arrives again counts for the next generation.
class SpinBarrier {
public:
    void wait(int threads) noexcept {
        if (threads <= 1) return;
        const unsigned generation = generation_.load(std::memory_order_acquire);
        if (arrived_.fetch_add(1, std::memory_order_acq_rel) == threads - 1) {
            arrived_.store(0, std::memory_order_relaxed);
            generation_.store(generation + 1, std::memory_order_release);
            return;
        }
        spinUntil(threads, [&] { return generation_.load(std::memory_order_acquire) != generation; });
    }
    /// The processors this process may run on (its affinity mask, as libgomp counts them for
    /// its own default and throttling; at least 1), counted once (team.cpp).
    static int cores() noexcept;
    /// The processor's spin-wait hint.
    static void pause() noexcept {
#if defined(__x86_64__) || defined(__i386__)
        __builtin_ia32_pause();
#elif defined(__aarch64__)
        asm volatile("yield");
#endif
    }

private:
    alignas(64) std::atomic<int> arrived_{0};
    alignas(64) std::atomic<unsigned> generation_{0};
};

template <class Done>
void spinUntil(int threads, Done&& done) noexcept {
    const int spinLimit = threads <= SpinBarrier::cores() ? 4096 : 0;
    for (int spins = 0; !done(); ++spins) {
        if (spins < spinLimit) SpinBarrier::pause();
        else std::this_thread::yield();
    }
}

namespace detail {
/// The barrier of the innermost region that declared one (TeamBarrierScope), and its level.
inline thread_local SpinBarrier* teamBarrierOf = nullptr;
inline thread_local int teamBarrierLevel = -1;
}  // namespace detail

/// Declared by every thread at the start of a parallel region (and destroyed at its end):
/// teamBarrier() in the region, and in the team code it calls, waits on `b`.
class TeamBarrierScope {
public:
    explicit TeamBarrierScope(SpinBarrier& b) noexcept
        : previous_(detail::teamBarrierOf), previousLevel_(detail::teamBarrierLevel) {
        detail::teamBarrierOf = &b;
#if defined(_OPENMP)
        detail::teamBarrierLevel = omp_get_level();
#endif
    }
    ~TeamBarrierScope() {
        detail::teamBarrierOf = previous_;
        detail::teamBarrierLevel = previousLevel_;
    }
    TeamBarrierScope(const TeamBarrierScope&) = delete;
    TeamBarrierScope& operator=(const TeamBarrierScope&) = delete;

private:
    SpinBarrier* previous_;
    int previousLevel_;
};

/// A barrier of the caller's team: the region's SpinBarrier where it declared one, OpenMP's
/// otherwise (nothing outside a region).
inline void teamBarrier() noexcept {
#if defined(_OPENMP)
    if (detail::teamBarrierOf != nullptr && detail::teamBarrierLevel == omp_get_level()) {
        detail::teamBarrierOf->wait(omp_get_num_threads());
        return;
    }
#pragma omp barrier
#endif
}

/// Whether the caller is one of several threads of an active parallel region.
inline bool inTeam() noexcept {
#if defined(_OPENMP)
    return omp_in_parallel() != 0;
#else
    return false;
#endif
}

/// f() by every thread of a parallel region of its own (when `parallel` and more than one
/// thread may run) with a SpinBarrier in force for teamBarrier(), else by the caller alone with
/// no region at all: libgomp's fork and join cost 1.1 us even for a team of one thread
/// (measured; its orphaned constructs, `omp for`, `single`, `master`, run serially outside a
/// region, at no cost). Called inside a team, a region of its own is nested: as OpenMP does,
/// one thread each.
template <class F>
void teamRegion(bool parallel, F&& f) {
    SpinBarrier barrier;
#if defined(_OPENMP)
    if (omp_in_parallel() || (parallel && omp_get_max_threads() > 1)) {
#pragma omp parallel if (parallel)
        {
            const TeamBarrierScope scope(barrier);
            f();
        }
        return;
    }
#endif
    const TeamBarrierScope scope(barrier);
    f();
}

/// f(k) for k in [0, count), shared out between the caller's team (an orphaned `omp for`, static
/// schedule; all on the caller outside a region), then the team's barrier: the loop every team
/// pass is made of (simd::forChunks, the viscous operator's rows, the solver's chunks).
template <class I, class F>
void teamFor(I count, F&& f) {
#pragma omp for schedule(static) nowait
    for (I k = 0; k < count; ++k) f(k);
    teamBarrier();
}

/// f() on one thread of the caller's team (`omp single` without its barrier), then the team's
/// barrier.
template <class F>
void teamSingle(F&& f) {
#pragma omp single nowait
    f();
    teamBarrier();
}

/// r = f() run by the caller's team if it is in one (every thread gets its own r), else by a
/// region of its own (several threads when `parallel`), whose main thread's r is returned.
template <class F>
auto asTeam(bool parallel, F&& f) {
    if (inTeam()) return f();
    decltype(f()) out{};
    teamRegion(parallel, [&] {
        auto r = f();
#pragma omp master
        out = std::move(r);
    });
    return out;
}

}  // namespace rbcsph
