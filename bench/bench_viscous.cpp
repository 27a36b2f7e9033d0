/// \file Google Benchmark kernels of the implicit viscous step (issue 14) on the state of
/// cases/shear.toml after 200 steps (2,416 particles, the cell included): the operator's
/// assemble (pair weights, once per step), one product S x (once per conjugate-gradient
/// iteration), a whole solve, and the explicit pair loop on the same state for scale.
/// Run: build/bench/bench_viscous --benchmark_min_time=0.5 [--benchmark_format=json]
#include <benchmark/benchmark.h>

#include <vector>

#include "bench_problems.hpp"
#include "sph/fluid_forces.hpp"
#include "sph/viscous_operator.hpp"

namespace {
using namespace rbcsph;

struct ShearState {
    std::unique_ptr<sim::Simulation> s = bench::shearCase();
    Real eta2 = 0;
    ShearState() {
        s->initialise();
        for (int k = 0; k < 200; ++k) s->step();
        const auto& fp = s->params().fluid;
        eta2 = fp.etaFactor * fp.h * fp.h;
    }
};

/// The implicit step's dt for this case: the membrane limit (cases/shear.toml, "auto").
constexpr Real kDt = 9.65e-8;

void BM_ViscousAssemble(benchmark::State& st) {
    ShearState p;
    sph::ViscousOperator op;
    const sph::CubicSpline2D kernel(p.s->params().fluid.h);
    for (auto _ : st) op.assemble(p.s->particles(), p.s->neighbours(), kernel, p.eta2, kDt);
    st.SetItemsProcessed(st.iterations() * static_cast<long>(p.s->particles().size()));
    st.SetLabel(std::to_string(op.pairCount()) + " fluid pairs of " + std::to_string(op.candidateCount()) +
                " fluid candidates");
}
BENCHMARK(BM_ViscousAssemble)->Unit(benchmark::kMicrosecond);

void BM_ViscousApply(benchmark::State& st) {
    ShearState p;
    sph::ViscousOperator op;
    op.assemble(p.s->particles(), p.s->neighbours(), sph::CubicSpline2D(p.s->params().fluid.h), p.eta2, kDt);
    std::vector<Real> x(op.size()), y(op.size());
    const auto& ps = p.s->particles();
    for (std::size_t i = 0; i < ps.size(); ++i) {
        x[2 * i] = ps.vx[i];
        x[2 * i + 1] = ps.vy[i];
    }
    for (auto _ : st) {
        op.apply(x, y);
        benchmark::DoNotOptimize(y.data());
    }
    st.SetItemsProcessed(st.iterations() * static_cast<long>(ps.size()));
}
BENCHMARK(BM_ViscousApply)->Unit(benchmark::kMicrosecond);

/// A whole implicit step (assemble, right-hand side, warm start, solve, write-back) from the
/// same state each time.
void BM_ViscousSolve(benchmark::State& st) {
    ShearState p;
    sph::ImplicitViscosity v;
    const ParticleSet start = p.s->particles();
    ParticleSet ps = start;
    const solver::CgSettings cg{1e-6, 500};
    long long its = 0;
    for (auto _ : st) {
        st.PauseTiming();
        ps = start;
        st.ResumeTiming();
        its += v.step(ps, p.s->neighbours(), sph::CubicSpline2D(p.s->params().fluid.h), p.eta2, kDt, cg).iterations;
    }
    st.counters["iterations"] = benchmark::Counter(static_cast<double>(its), benchmark::Counter::kAvgIterations);
}
BENCHMARK(BM_ViscousSolve)->Unit(benchmark::kMicrosecond);

/// The explicit pair loop (FluidForces::computeRates) on the same state, for scale.
void BM_FluidRatesShear(benchmark::State& st) {
    ShearState p;
    sph::FluidForces f(p.s->params().fluid);
    ParticleSet ps = p.s->particles();
    for (auto _ : st) f.computeRates(ps, p.s->neighbours(), p.s->params().bodyForce);
    st.SetItemsProcessed(st.iterations() * static_cast<long>(ps.size()));
}
BENCHMARK(BM_FluidRatesShear)->Unit(benchmark::kMicrosecond);

}  // namespace

BENCHMARK_MAIN();
