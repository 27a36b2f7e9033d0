// The vector kernels on every SIMD target this machine can run (simd::availableTargets(): on an
// AVX-512 machine AVX3, AVX2, SSE4 and the portable fallback), each against the plain formula:
// the batches packed for a target's width cover the half list's runs in order and read only
// inside the arrays; the kicks, the drift, the displacement and the screen equal the formulas
// of core/box.hpp and integrate/kick_drift.hpp; the pressure equals Eos::pressure. Then the
// target's choice: RBCSPH_SIMD forces one (reported in bench's JSON and run.json), and a value
// that names no available target is bad input (one line, exit 2, nothing written). The pair
// loop and the walls per target: test_pair_loop.cpp; whole runs per target:
// tests/regression/test_simd_runs.cpp.
#include <gtest/gtest.h>
#include <sys/wait.h>

#include <algorithm>
#include <cmath>
#include <cstdio>
#include <filesystem>
#include <fstream>
#include <limits>
#include <random>
#include <set>
#include <sstream>
#include <string>
#include <vector>

#include "core/box.hpp"
#include "core/particles.hpp"
#include "integrate/kick_drift.hpp"
#include "neighbor/batch_layout.hpp"
#include "neighbor/strip_list.hpp"
#include "simd/target.hpp"
#include "sph/eos.hpp"
#include "sph/fluid_forces.hpp"

using namespace rbcsph;
namespace fs = std::filesystem;

namespace {
constexpr Real kEps = std::numeric_limits<Real>::epsilon();

std::string quote(const std::string& s) {
    std::string q = "'";
    for (char c : s) q += c == '\'' ? std::string("'\\''") : std::string(1, c);
    return q + "'";
}

struct Outcome {
    int exitCode = -1;
    std::string err;
};
/// The program with RBCSPH_SIMD=value (its stderr kept, stdout dropped).
Outcome runWithSimd(const std::string& value, const std::string& args) {
    Outcome o;
    const std::string cmd = "RBCSPH_SIMD=" + quote(value) + " exec " + quote(RBCSPH_BINARY) + " " + args + " 2>&1 >/dev/null";
    FILE* pipe = ::popen(cmd.c_str(), "r");
    if (!pipe) return o;
    char buf[4096];
    std::size_t got;
    while ((got = std::fread(buf, 1, sizeof buf, pipe)) > 0) o.err.append(buf, got);
    const int st = ::pclose(pipe);
    o.exitCode = WIFEXITED(st) ? WEXITSTATUS(st) : -1;
    return o;
}

std::string slurp(const fs::path& p) {
    std::ifstream in(p);
    std::stringstream ss;
    ss << in.rdbuf();
    return ss.str();
}

fs::path scratch(const std::string& name) {
    const fs::path d = fs::temp_directory_path() / ("rbcsph_simd_" + name + "_" + std::to_string(::getpid()));
    fs::remove_all(d);
    return d;
}

/// The indices of a batch's lanes in lane order.
std::vector<std::uint32_t> lanesOf(const neighbor::StripList::Batch& b) {
    std::vector<std::uint32_t> out;
    for (std::uint32_t k = 0; k < 8; ++k)
        if (b.mask() >> k & 1u) out.push_back(b.index(k));
    return out;
}
}  // namespace

TEST(SimdTargets, EachAvailableTargetIsCompiledNamedAndSelectable) {
    const auto compiled = simd::compiledTargets(), available = simd::availableTargets();
    ASSERT_FALSE(available.empty());
    std::set<std::size_t> slots;
    for (simd::Target t : available) {
        EXPECT_NE(std::find(compiled.begin(), compiled.end(), t), compiled.end()) << simd::targetName(t);
        EXPECT_TRUE(slots.insert(simd::dispatchIndex(t)).second) << simd::targetName(t) << " has a slot of its own";
        // An option names the best available target it covers: "avx512" is AVX3_DL where a
        // -march=native build on such a machine compiles both AVX3_DL and AVX3.
        const simd::Target named = simd::targetFromOption(simd::optionName(t), available);
        const auto firstOfName = std::find_if(available.begin(), available.end(), [&](simd::Target u) {
            return simd::optionName(u) == simd::optionName(t);
        });
        EXPECT_EQ(named, *firstOfName) << simd::optionName(t);
    }
    // The portable fallback runs everywhere and is the last (least) choice.
    EXPECT_EQ(simd::optionName(available.back()), "scalar");
    EXPECT_EQ(simd::targetFromOption("avx1024", available), 0);
}

TEST(BatchLayout, BatchesOfEveryWidthHoldTheRunsInOrderAndReadInsideTheArrays) {
    // Runs as a half list has them: increasing, disjoint, one reaching the last index.
    constexpr std::uint32_t n = 64;
    std::mt19937 gen(3);
    std::uniform_int_distribution<std::uint32_t> len(1, 11), gap(1, 5);
    for (int trial = 0; trial < 200; ++trial) {
        std::vector<neighbor::StripList::Range> runs;
        std::vector<std::uint32_t> want;
        for (std::uint32_t j = trial % 3;;) {
            const std::uint32_t e = std::min(n, j + len(gen));
            runs.push_back({j, e});
            for (std::uint32_t k = j; k < e; ++k) want.push_back(k);
            j = e + gap(gen);
            if (j >= n) break;
        }
        for (std::uint32_t lanes : {1u, 2u, 4u, 8u})
            for (bool inBounds : {false, true}) {
                const neighbor::BatchLayout layout{lanes, inBounds};
                std::vector<std::uint32_t> got;
                neighbor::packRunsFor(layout, runs.data(), runs.size(), n, [&](const neighbor::StripList::Batch& b) {
                    EXPECT_EQ(b.loMask & b.hiMask, 0) << "a lane in both runs";
                    EXPECT_EQ(b.mask() >> lanes, 0) << "lanes beyond the width";
                    if (inBounds) {  // every lane's window of the vector lies inside [0, n)
                        EXPECT_LE(b.lo + lanes, n);
                        EXPECT_GE(b.hiBase, 0);
                        EXPECT_LE(static_cast<std::uint32_t>(b.hiBase) + lanes, n);
                    }
                    for (std::uint32_t j : lanesOf(b)) got.push_back(j);
                });
                EXPECT_EQ(got, want) << lanes << " lanes, in bounds " << inBounds << ", trial " << trial;
            }
        // The runs come back from the list's own 8-lane packing.
        std::vector<neighbor::StripList::Batch> list;
        neighbor::StripList::packRuns(runs.data(), runs.size(), [&](const neighbor::StripList::Batch& b) { list.push_back(b); });
        std::vector<neighbor::StripList::Range> back;
        neighbor::runsOfBatches(list.data(), static_cast<std::uint32_t>(list.size()), back);
        ASSERT_EQ(back.size(), runs.size());
        for (std::size_t k = 0; k < runs.size(); ++k) {
            EXPECT_EQ(back[k].begin, runs[k].begin);
            EXPECT_EQ(back[k].end, runs[k].end);
        }
    }
}

namespace {
/// Particles with random state, a few walls among them, some about to cross the periodic seam.
ParticleSet randomParticles(const Box& box, std::size_t n, unsigned seed) {
    std::mt19937 gen(seed);
    std::uniform_real_distribution<Real> ux(box.xlo, box.xhi), uy(box.ylo, box.yhi), uv(-1.0, 1.0), ur(1000, 1050);
    ParticleSet ps;
    for (std::size_t i = 0; i < n; ++i) {
        const Phase ph = i % 7 == 3 ? Phase::Wall : i % 5 == 1 ? Phase::Cytoplasm : Phase::Plasma;
        Vec2 r{ux(gen), uy(gen)};
        if (i % 11 == 0) r.x = box.xhi - 1e-9 * (1 + uv(gen));  // at the seam
        ps.add({r, {uv(gen), uv(gen)}, ur(gen), 1e-10, 1025, 1e-3, ph, -1, static_cast<std::int64_t>(i)});
        ps.ax.back() = 1e3 * uv(gen);
        ps.ay.back() = 1e3 * uv(gen);
        ps.drho.back() = 1e4 * uv(gen);
    }
    return ps;
}
}  // namespace

TEST(Kicks, EveryTargetGivesThePlainFormulaOfTheKickTheDriftAndTheDisplacement) {
    // 1,037 particles: chunks of 512 and a tail that is not a whole vector on any target.
    for (bool periodic : {true, false})
        for (bool wallsMove : {true, false}) {
            Box box{0.0, 1e-5, 0.0, 5e-6, periodic};
            const ParticleSet start = randomParticles(box, 1037, 7);
            std::vector<Real> x0 = start.x, y0 = start.y;
            for (std::size_t i = 0; i < x0.size(); i += 3) x0[i] = box.wrapX(x0[i] + 2e-7), y0[i] -= 1e-7;
            const Real dtK = 5e-9, dtD = 1e-8;
            // The plain formula (integrate/kick_drift.hpp, core/box.hpp), one particle at a time.
            ParticleSet ref = start;
            Real worst = 0;
            for (std::size_t i = 0; i < ref.size(); ++i) {
                const bool wall = ref.phase[i] == static_cast<std::int32_t>(Phase::Wall);
                const Real k = wall ? 0.0 : dtK, d = wall ? (wallsMove ? dtD : 0.0) : dtD;
                ref.vx[i] += k * ref.ax[i];
                ref.vy[i] += k * ref.ay[i];
                ref.rho[i] += k * ref.drho[i];
                ref.x[i] = box.wrapXOnce(ref.x[i] + d * ref.vx[i]);
                ref.y[i] += d * ref.vy[i];
                worst = std::max(worst, box.minimumImageDistance2(ref.x[i] - x0[i], ref.y[i] - y0[i], box.invLxImage()));
            }
            for (simd::Target t : simd::availableTargets()) {
                ParticleSet got = start;
                const Real w = integrate::kickDrift(got, box, dtK, dtD, x0.data(), y0.data(), wallsMove, t);
                const std::string what = simd::targetName(t) + (periodic ? " periodic" : " closed") +
                                         (wallsMove ? ", walls move" : ", walls stay");
                // A target may fuse a multiply and an add (one rounding instead of two): a few
                // ulp of the terms' scale; a wrong or missing term is many orders above.
                for (std::size_t i = 0; i < ref.size(); ++i) {
                    ASSERT_NEAR(got.vx[i], ref.vx[i], 4 * kEps * 2.0) << what << ", particle " << i;
                    ASSERT_NEAR(got.vy[i], ref.vy[i], 4 * kEps * 2.0) << what << ", particle " << i;
                    ASSERT_NEAR(got.rho[i], ref.rho[i], 4 * kEps * 1100.0) << what << ", particle " << i;
                    ASSERT_NEAR(got.x[i], ref.x[i], 4 * kEps * box.lx()) << what << ", particle " << i;
                    ASSERT_NEAR(got.y[i], ref.y[i], 4 * kEps * box.ly()) << what << ", particle " << i;
                }
                EXPECT_GT(worst, 0.0);
                EXPECT_NEAR(std::sqrt(w), std::sqrt(worst), 16 * kEps * box.lx()) << what;
            }
        }
}

TEST(Kicks, EveryTargetsScreenCatchesEachFaultWhereverItIs) {
    const Box box{0.0, 1e-5, 0.0, 5e-6, true};
    const integrate::StateScreen sc{box.xlo, box.xhi, box.ylo, box.yhi, 0.5, 1.5};
    const ParticleSet good = randomParticles(box, 1037, 11);
    auto nan = std::numeric_limits<Real>::quiet_NaN(), inf = std::numeric_limits<Real>::infinity();
    struct Fault {
        const char* what;
        void (*apply)(ParticleSet&, std::size_t, Real, Real);
    };
    const Fault faults[] = {
        {"NaN velocity", [](ParticleSet& ps, std::size_t i, Real v, Real) { ps.vx[i] = v; }},
        {"infinite acceleration", [](ParticleSet& ps, std::size_t i, Real, Real w) { ps.ay[i] = w; }},
        {"outside along y", [](ParticleSet& ps, std::size_t i, Real, Real) { ps.y[i] = -1e-7; }},
        {"density below its band", [](ParticleSet& ps, std::size_t i, Real, Real) { ps.rho[i] = 400; }},
        {"density above its band", [](ParticleSet& ps, std::size_t i, Real, Real) { ps.rho[i] = 1600; }},
    };
    for (simd::Target t : simd::availableTargets()) {
        ParticleSet ok = good;
        EXPECT_TRUE(integrate::passesScreen(ok, sc, t)) << simd::targetName(t);
        EXPECT_TRUE(integrate::kickAndScreen(ok, 0.0, sc, t)) << simd::targetName(t);
        // The first particle, one inside a vector, the first of the second chunk and the last
        // (the tail lanes).
        for (std::size_t i : {std::size_t{0}, std::size_t{13}, std::size_t{512}, good.size() - 1})
            for (const Fault& f : faults) {
                ParticleSet bad = good;
                f.apply(bad, i, nan, inf);
                const std::string what = simd::targetName(t) + ": " + f.what + " at particle " + std::to_string(i);
                EXPECT_FALSE(integrate::passesScreen(bad, sc, t)) << what;
                EXPECT_FALSE(integrate::kickAndScreen(bad, 1e-9, sc, t)) << what;
            }
    }
}

TEST(Pressure, EveryTargetGivesTheEquationOfStateAndLeavesWallsAlone) {
    const Box box{0.0, 1e-5, 0.0, 5e-6, true};
    const ParticleSet start = randomParticles(box, 1037, 5);
    for (sph::EosKind kind : {sph::EosKind::Linear, sph::EosKind::Tait}) {
        sph::FluidParams fp;
        fp.h = 1e-7;
        fp.eos = sph::Eos{kind, 10.0, 3.0};
        for (simd::Target t : simd::availableTargets()) {
            ParticleSet got = start;
            sph::FluidForces(fp, t).computePressure(got);
            for (std::size_t i = 0; i < got.size(); ++i) {
                if (got.phase[i] == static_cast<std::int32_t>(Phase::Wall)) {
                    ASSERT_EQ(got.p[i], start.p[i]) << "walls keep their pressure";
                    continue;
                }
                const Real want = fp.eos.pressure(start.rho[i], start.rho0[i]);
                // Seven products and a difference near 1 (Tait): a few ulp of B = rho0 c^2 / 7.
                ASSERT_NEAR(got.p[i], want, 16 * kEps * start.rho0[i] * fp.eos.c * fp.eos.c)
                    << simd::targetName(t) << ", particle " << i;
            }
        }
    }
}

TEST(RbcsphSimd, AValueNamingNoTargetIsBadInputBeforeAnythingIsWritten) {
    const std::string casePath = std::string(RBCSPH_SOURCE_DIR) + "/cases/poiseuille_startup.toml";
    // Unknown, and known but not on this processor (NEON on x86, AVX2 on ARM).
#if defined(__x86_64__) || defined(__i386__)
    const std::string absent = "neon";
#else
    const std::string absent = "avx2";
#endif
    for (const std::string& value : {std::string("avx1024"), absent}) {
        const fs::path out = scratch("bad_" + value);
        const Outcome o = runWithSimd(value, "run " + quote(casePath) + " --out " + quote(out.string()));
        EXPECT_EQ(o.exitCode, 2) << o.err;
        EXPECT_EQ(std::count(o.err.begin(), o.err.end(), '\n'), 1) << "one line: " << o.err;
        EXPECT_EQ(o.err.rfind("rbcsph: error: RBCSPH_SIMD=" + value + ": ", 0), 0u) << o.err;
        EXPECT_NE(o.err.find("(available: "), std::string::npos) << o.err;
        EXPECT_NE(o.err.find("scalar"), std::string::npos) << "the list names the fallback: " << o.err;
        EXPECT_FALSE(fs::exists(out)) << "nothing written";
    }
}

TEST(RbcsphSimd, AForcedTargetRunsAndIsReportedInBenchJsonAndRunJson) {
    for (simd::Target t : simd::availableTargets()) {
        // One run per option, of the target that option selects (the best it covers).
        if (simd::targetFromOption(simd::optionName(t), simd::availableTargets()) != t) continue;
        const fs::path json = scratch("bench_" + simd::optionName(t)).concat(".json");
        const Outcome o = runWithSimd(simd::optionName(t), "bench -p lammps-5k -j 1 -r 1 --steps 2 --json " + quote(json.string()));
        ASSERT_EQ(o.exitCode, 0) << o.err;
        const std::string want = "\"simd_target\": \"" + simd::targetName(t) + "\"";
        EXPECT_NE(slurp(json).find(want), std::string::npos) << want << " in " << slurp(json);
        EXPECT_NE(o.err.find("simd=" + simd::targetName(t)), std::string::npos) << o.err;
        fs::remove(json);
    }
    const simd::Target fallback = simd::availableTargets().back();
    const fs::path out = scratch("run");
    const Outcome o = runWithSimd("scalar", "run " + quote(std::string(RBCSPH_SOURCE_DIR) + "/cases/poiseuille_capillary.toml") +
                                                " --set time.end=1e-8 --set output.interval=1e-8 --no-plots --out " + quote(out.string()));
    ASSERT_EQ(o.exitCode, 0) << o.err;
    EXPECT_NE(slurp(out / "run.json").find("\"simd_target\": \"" + simd::targetName(fallback) + "\""), std::string::npos)
        << slurp(out / "run.json");
    fs::remove_all(out);
}
