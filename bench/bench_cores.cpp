/// \file Do this machine's threads run on cores of their own? A probe for reading the thread
/// scaling of `rbcsph bench` (docs/performance.md), not program code. Each benchmark runs the
/// same work on one thread, then on two at once (Google Benchmark's Threads(2): each thread its
/// own copy of the work, the rates summed over the threads):
/// - BM_CoresCompute: 24 independent multiply-add chains on doubles, bound by the core's
///   arithmetic ports;
/// - BM_CoresStream: x += c y over private buffers of the given size (kB per thread), bound
///   by the core's caches (300 kB is about the shear case's particle table).
/// On two cores of their own the two-thread rows have twice the one-thread rows' rate
/// (items_per_second, bytes_per_second; the CPU column the same); on the two hyperthreads of
/// one core (as many cloud "2 vCPU" machines are) BM_CoresCompute's rate stays about that of
/// one thread, and so would any step bound by arithmetic: two threads cannot give 1.7x there.
///   build/bench/bench_cores --benchmark_min_time=0.3
#include <benchmark/benchmark.h>

#include <array>
#include <atomic>
#include <cstddef>
#include <vector>

namespace {

void BM_CoresCompute(benchmark::State& st) {
    std::array<double, 24> a{};
    for (std::size_t k = 0; k < a.size(); ++k) a[k] = 1.0 + 1e-9 * static_cast<double>(k);
    const double m = 0.999999999, c = 1e-9;
    for (auto _ : st) {
        for (int it = 0; it < 100000; ++it)
            for (double& v : a) v = v * m + c;
        benchmark::DoNotOptimize(a);
    }
    st.SetItemsProcessed(st.iterations() * 100000 * static_cast<long>(a.size()));
}
BENCHMARK(BM_CoresCompute)->Threads(1)->Threads(2)->UseRealTime()->Unit(benchmark::kMicrosecond);

void BM_CoresStream(benchmark::State& st) {
    const std::size_t n = static_cast<std::size_t>(st.range(0)) * 1024 / sizeof(double) / 2;
    std::vector<double> x(n, 1.0), y(n, 2.0);
    for (auto _ : st) {
        double* __restrict xp = x.data();
        const double* __restrict yp = y.data();
        for (std::size_t i = 0; i < n; ++i) xp[i] += 1e-9 * yp[i];
        benchmark::DoNotOptimize(x.data());
        benchmark::ClobberMemory();
    }
    st.SetBytesProcessed(st.iterations() * static_cast<long>(3 * n * sizeof(double)));
}
BENCHMARK(BM_CoresStream)->Arg(32)->Arg(300)->Arg(1500)->Arg(8000)->Threads(1)->Threads(2)->UseRealTime()->Unit(benchmark::kMicrosecond);

/// A cache line handed back and forth between the two threads (each waits for the other's
/// write, then writes): the time of one hand-over (half a round trip) is what each of the
/// step's synchronisations and each rate's cache line written by the other core costs at least.
std::atomic<long> token{0};
void BM_CoresHandOver(benchmark::State& st) {
    const long me = st.thread_index();
    long next = me;  // thread 0 writes the even values, thread 1 the odd ones
    constexpr long kRounds = 10000;
    if (me == 0) token.store(0);
    for (auto _ : st) {
        for (long k = 0; k < kRounds; ++k) {
            while (token.load(std::memory_order_acquire) != next) {
            }
            token.store(next + 1, std::memory_order_release);
            next += 2;
        }
    }
    st.SetItemsProcessed(st.iterations() * kRounds);
}
BENCHMARK(BM_CoresHandOver)->Threads(2)->UseRealTime()->Unit(benchmark::kMicrosecond);

}  // namespace

BENCHMARK_MAIN();
