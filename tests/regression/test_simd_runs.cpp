// Whole runs on every SIMD target this machine can run (simd::availableTargets()): the shear
// case (cases/shear.toml: walls, the periodic seam, the membrane's repulsion and spring forces,
// list rebuilds) stepped on each target agrees with the best target to round-off, and on each
// target one and two threads give bit-identical states (every sum in an order fixed by the
// neighbour list, and a particle's per-particle passes on the same lanes whatever the thread
// count: simd/chunks.hpp).
#include <gtest/gtest.h>
#include <omp.h>

#include <algorithm>
#include <array>
#include <cmath>
#include <string>
#include <vector>

#include "scenario/benchmark_problems.hpp"
#include "sim/simulation.hpp"
#include "simd/target.hpp"

using namespace rbcsph;

namespace {
const std::string kShear = std::string(RBCSPH_SOURCE_DIR) + "/cases/shear.toml";

/// x, y, vx, vy, rho, p of every particle in id order after `steps` steps on target t.
std::array<std::vector<Real>, 6> shearState(simd::Target t, int threads, int steps, long long* builds = nullptr) {
    omp_set_num_threads(threads);
    auto s = scenario::makeCellSimulation(kShear);
    s->setSimdTarget(t);
    s->initialise();
    for (int k = 0; k < steps; ++k) s->step();
    if (builds != nullptr) *builds = s->neighbourBuilds();
    const ParticleSet& ps = s->particles();
    std::array<std::vector<Real>, 6> out;
    for (std::size_t id = 0; id < ps.size(); ++id) {
        const std::size_t i = s->indexOfId()[id];
        const Real v[6] = {ps.x[i], ps.y[i], ps.vx[i], ps.vy[i], ps.rho[i], ps.p[i]};
        for (std::size_t f = 0; f < 6; ++f) out[f].push_back(v[f]);
    }
    omp_set_num_threads(1);
    return out;
}

constexpr const char* kFields[6] = {"x", "y", "vx", "vy", "rho", "p"};

/// The largest |a - b| of field f relative to its scale: the field's largest magnitude, the
/// largest speed for velocities, the range for the pressure (as bench/compare_state.py).
Real relativeDifference(const std::array<std::vector<Real>, 6>& a, const std::array<std::vector<Real>, 6>& b,
                        std::size_t f) {
    auto maxAbs = [](const std::vector<Real>& v) {
        Real m = 0;
        for (Real x : v) m = std::max(m, std::fabs(x));
        return m;
    };
    Real scale = maxAbs(a[f]);
    if (f == 2 || f == 3) scale = std::max(maxAbs(a[2]), maxAbs(a[3]));
    if (f == 5) scale = *std::max_element(a[5].begin(), a[5].end()) - *std::min_element(a[5].begin(), a[5].end());
    Real d = 0;
    for (std::size_t i = 0; i < a[f].size(); ++i) d = std::max(d, std::fabs(a[f][i] - b[f][i]));
    return d / scale;
}
}  // namespace

TEST(SimdRuns, EveryTargetStepsTheShearCaseAsTheBestTargetDoesToRoundOff) {
    const auto targets = simd::availableTargets();
    ASSERT_GE(targets.size(), 2u);
    // 900 steps: the list rebuilt once after its first build (the plates have moved the fluid
    // by half the skin after ~750 steps), particles across the seam.
    constexpr int kSteps = 900;
    long long builds = 0;
    const auto best = shearState(targets.front(), 1, kSteps, &builds);
    EXPECT_GE(builds, 2) << "a rebuild after the first build";
    for (std::size_t k = 1; k < targets.size(); ++k) {
        const auto got = shearState(targets[k], 1, kSteps);
        // The targets differ in the rounding of fused multiply-adds, 1/sqrt by estimate and
        // Newton steps or by division, and the order of the lanes' sums: a few ulp per pair
        // term. Over 900 steps that stays round-off. Measured with the case's defaults (particle
        // shifting, the membrane's sound speed 0.674 m/s), AVX3 against AVX2, SSE4 and the
        // scalar fallback: at most 1.1e-16 of the scale in x and y, 8.3e-16 in rho, 1.5e-14 in
        // v (c^2 = 16x the plain scheme's, whose velocities agreed to 4.1e-16: the pressure force
        // carries rho's last bits), and 6.1e-13 of the pressure range (c^2 times a small
        // density difference). The bounds leave a factor 10-15; a lost or doubled pair, or a
        // wrong term, moves p by > 1e-4 of its range at once.
        constexpr Real kBound[6] = {1e-14, 1e-14, 2e-13, 2e-13, 1e-14, 1e-11};
        for (std::size_t f = 0; f < 6; ++f)
            EXPECT_LT(relativeDifference(best, got, f), kBound[f])
                << kFields[f] << ", " << simd::targetName(targets[k]) << " against " << simd::targetName(targets.front());
    }
}

TEST(SimdRuns, OneAndTwoThreadsAreBitIdenticalOnEveryTarget) {
    // 2,416 particles: above kParallelMinParticles, so two threads share the loops.
    for (simd::Target t : simd::availableTargets()) {
        const auto one = shearState(t, 1, 150), two = shearState(t, 2, 150);
        for (std::size_t f = 0; f < 6; ++f)
            EXPECT_EQ(one[f], two[f]) << kFields[f] << " on " << simd::targetName(t) << ": 0 ulp expected";
    }
}
