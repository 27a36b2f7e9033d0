/// \file Google Benchmark kernels: neighbour builds, the pair loop, walls, membrane force and a
/// whole step, on the LAMMPS problem at 5k ... 320k particles (items = particles processed).
/// Run: build/bench/bench_kernels --benchmark_min_time=0.5 [--benchmark_format=json]
#include <benchmark/benchmark.h>

#include "bench_problems.hpp"
#include "boundary/wall_adami2012.hpp"
#include "neighbor/cell_list.hpp"
#include "neighbor/strip_list.hpp"
#include "sph/fluid_forces.hpp"

namespace {
using namespace rbcsph;

/// bench::PreparedLammps with a cell list too.
struct Prepared : bench::PreparedLammps {
    neighbor::CellList cells;
    explicit Prepared(long n) : bench::PreparedLammps(n) { cells.build(b.params.box, cutoff, b.particles.x, b.particles.y); }
};

void sizes(benchmark::internal::Benchmark* b) {
    for (long n : {5300L, 20600L, 81200L, 322400L}) b->Arg(n);
    b->Unit(benchmark::kMicrosecond);
}

void BM_CellListBuild(benchmark::State& st) {
    Prepared p(st.range(0));
    for (auto _ : st) p.cells.build(p.b.params.box, p.cutoff, p.b.particles.x, p.b.particles.y);
    st.SetItemsProcessed(st.iterations() * static_cast<long>(p.b.particles.size()));
}
BENCHMARK(BM_CellListBuild)->Apply(sizes);

void BM_StripListBuild(benchmark::State& st) {
    Prepared p(st.range(0));
    auto& ps = p.b.particles;
    for (auto _ : st) {
        auto order = p.list.sortOrder(p.b.params.box, p.cutoff, p.skin, ps.x, ps.y);
        benchmark::DoNotOptimize(order.data());
        p.list.build(p.b.params.box, p.cutoff, p.skin, ps.x, ps.y);
    }
    st.SetItemsProcessed(st.iterations() * static_cast<long>(ps.size()));
    st.counters["candidates/particle"] = static_cast<double>(p.list.candidateCount()) / static_cast<double>(ps.size());
}
BENCHMARK(BM_StripListBuild)->Apply(sizes);

void BM_DisplacementCheck(benchmark::State& st) {
    Prepared p(st.range(0));
    for (auto _ : st) benchmark::DoNotOptimize(p.list.needsRebuild(p.b.particles.x, p.b.particles.y));
    st.SetItemsProcessed(st.iterations() * static_cast<long>(p.b.particles.size()));
}
BENCHMARK(BM_DisplacementCheck)->Apply(sizes);

void BM_FluidRatesStripList(benchmark::State& st) {
    Prepared p(st.range(0));
    for (auto _ : st) p.fluid.computeRates(p.b.particles, p.list);
    st.SetItemsProcessed(st.iterations() * static_cast<long>(p.b.particles.size()));
}
BENCHMARK(BM_FluidRatesStripList)->Apply(sizes);

void BM_FluidRatesCellList(benchmark::State& st) {
    Prepared p(st.range(0));
    for (auto _ : st) p.fluid.computeRates(p.b.particles, p.cells);
    st.SetItemsProcessed(st.iterations() * static_cast<long>(p.b.particles.size()));
}
BENCHMARK(BM_FluidRatesCellList)->Apply(sizes);

void BM_PressureAndWalls(benchmark::State& st) {
    Prepared p(st.range(0));
    for (auto _ : st) {
        p.fluid.computePressure(p.b.particles);
        p.walls.update(p.b.particles, p.list, p.fluid, p.b.params.bodyForce);
    }
    st.SetItemsProcessed(st.iterations() * static_cast<long>(p.b.particles.size()));
}
BENCHMARK(BM_PressureAndWalls)->Apply(sizes);

void BM_Step(benchmark::State& st) {
    auto b = bench::lammpsPoiseuille(bench::lammpsSize(st.range(0)).first, bench::lammpsSize(st.range(0)).second);
    sim::Simulation s(b.params, std::move(b.particles));
    s.initialise();
    for (auto _ : st) s.step();
    st.SetItemsProcessed(st.iterations() * static_cast<long>(s.particles().size()));
}
BENCHMARK(BM_Step)->Apply(sizes);

/// The membrane spring-network force (coupling::MembraneForces) of cases/shear.toml's cell.
void BM_MembraneForce(benchmark::State& st) {
    auto s = bench::shearCase();
    s->initialise();
    ForceTerm& term = *s->forceTerms().front();
    const ForceContext ctx{s->particles(), s->params().box, s->indexOfId(), s->time()};
    for (auto _ : st) term.addForces(ctx);
    st.SetItemsProcessed(st.iterations() * 88);
    st.SetLabel("88 membrane particles");
}
BENCHMARK(BM_MembraneForce)->Unit(benchmark::kMicrosecond);

/// A whole step of cases/shear.toml (2,416 particles, membrane included).
void BM_StepShear(benchmark::State& st) {
    auto s = bench::shearCase();
    s->initialise();
    for (auto _ : st) s->step();
    st.SetItemsProcessed(st.iterations() * static_cast<long>(s->particles().size()));
}
BENCHMARK(BM_StepShear)->Unit(benchmark::kMicrosecond);

}  // namespace

BENCHMARK_MAIN();
