#pragma once
/// \file Code written once for one thread or for every thread of a parallel region ("a team"):
/// its loops are orphaned `omp for`s (shared out between the team's threads, or all run by the
/// one thread outside a region), its serial parts `omp single`s, and every thread computes the
/// same scalars from shared partial sums. Such code can run inside the step's one parallel
/// region (sim::Simulation::step: no fork and join of its own) or, called from serial code, in
/// a region of its own.
#include <utility>

#if defined(_OPENMP)
#include <omp.h>
#endif

namespace rbcsph {

/// Whether the caller is one of several threads of an active parallel region.
inline bool inTeam() noexcept {
#if defined(_OPENMP)
    return omp_in_parallel() != 0;
#else
    return false;
#endif
}

/// r = f() run by the caller's team if it is in one (every thread gets its own r), else by a
/// region of its own (several threads when `parallel`), whose main thread's r is returned.
template <class F>
auto asTeam(bool parallel, F&& f) {
    if (inTeam()) return f();
    decltype(f()) out{};
#pragma omp parallel if (parallel)
    {
        auto r = f();
#pragma omp master
        out = std::move(r);
    }
    return out;
}

}  // namespace rbcsph
