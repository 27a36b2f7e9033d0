// Validation of the SPH solver against analytic start-up channel flows (issue 2; REFERENCES.md
// section 3; Morris, Fox & Zhu 1997 figures 3-4). Profiles are binned per particle row and
// compared with the series solution; errors are relative to the steady peak speed.
#include <gtest/gtest.h>

#include <cmath>
#include <cstdio>
#include <functional>
#include <limits>
#include <string>
#include <vector>

#include "analysis/analytic.hpp"
#include "analysis/layered.hpp"
#include "analysis/profile.hpp"
#include "scenario/case.hpp"
#include "scenario/channel.hpp"
#include "scenario/fluids.hpp"
#include "scenario/scene.hpp"
#include "sim/simulation.hpp"

using namespace rbcsph;

namespace {

struct Sample {
    Real t;
    analysis::ProfileError err;
    Real centre;  ///< SPH centre-line speed (m/s)
    analysis::Profile profile;
};

/// Run a case file (with overrides) as `rbcsph run` builds it (Case -> buildScene ->
/// makeSimulation: the case's viscous step, implicit unless it says otherwise) and sample the
/// profile at each of `frames` output intervals against `reference(y, t)` (default: the
/// analytic start-up flow; dt = "auto" divides the interval exactly).
std::vector<Sample> runChannel(const std::string& caseName, const std::vector<int>& frames,
                               const std::vector<std::string>& overrides = {},
                               std::function<Real(Real, Real)> reference = {}, Real peak = 0) {
    const scenario::Case cs = scenario::Case::fromFile(std::string(RBCSPH_SOURCE_DIR) + "/cases/" + caseName, overrides);
    const scenario::ChannelCase& c = cs.spec().channel;
    scenario::Scene scene = scenario::buildScene(cs.spec());
    if (!reference) {
        reference = [&c](Real y, Real t) { return scenario::channelAnalytic(c, y, t); };
        peak = analysis::channelPeakSpeed(c.bodyForce, c.bottomVelocity, c.topVelocity, c.viscosity / c.density, c.width);
    }
    auto sim = scenario::makeSimulation(scene, std::move(scene.particles));
    sim::Simulation& s = *sim;
    s.initialise();
    std::vector<Sample> out;
    long long done = 0;
    for (int f : frames) {
        const auto target = std::llround(f * c.outputInterval / s.dt());
        for (; done < target; ++done) s.step();
        const Real t = s.time();
        auto p = analysis::binVelocityX(s.particles(), Phase::Plasma, 0.0, c.width, scene.across);
        const auto e = analysis::profileError(p, [&](Real y) { return reference(y, t); }, peak);
        const Real centre = 0.5 * (p.vx[p.vx.size() / 2] + p.vx[(p.vx.size() - 1) / 2]);
        out.push_back({t, e, centre, std::move(p)});
    }
    return out;
}

std::string spacingOverride(Real width, int across) {
    char b[64];
    std::snprintf(b, sizeof b, "fluid.spacing=%.17g", width / across);
    return b;
}
std::string lengthOverride(Real width, int across) {
    char b[64];
    std::snprintf(b, sizeof b, "domain.length=%.17g", 10 * width / across);
    return b;
}

// Frames of the Morris 1997 comparison: t = 0.0225, 0.045, 0.1125, 0.225 s and steady 0.9 s
// (output.interval = 0.0225 s); for the capillary cases the same fractions of W^2/nu.
const std::vector<int> kFrames{1, 2, 5, 10, 40};

// Issue 2 tolerances: each transient profile within 2 % of the peak speed, steady within 1 %.
constexpr Real kTransientTol = 0.02;
constexpr Real kSteadyTol = 0.01;

void expectWithinTolerances(const std::vector<Sample>& s) {
    for (std::size_t k = 0; k + 1 < s.size(); ++k)
        EXPECT_LT(s[k].err.linf, kTransientTol) << "t = " << s[k].t;
    EXPECT_LT(s.back().err.linf, kSteadyTol) << "steady state, t = " << s.back().t;
}

}  // namespace

// The case files' own viscous step: implicit for the Poiseuille cases (dt at the acoustic limit,
// 13.8 and 26.5 times the viscous one); the Couette cases keep the explicit step (their files
// say why: the start from a step in wall velocity at t1).
TEST(PoiseuilleStartup, Morris1997MatchesAnalytic) {
    const auto s = runChannel("poiseuille_startup.toml", kFrames);
    expectWithinTolerances(s);
    // Centre-line speeds of REFERENCES.md section 3 (from the series): 4.465e-6, 8.469e-6,
    // 1.650e-5, 2.220e-5, 2.5e-5 m/s; within 2 % of the peak 2.5e-5 m/s.
    const Real ref[] = {4.465e-6, 8.469e-6, 1.650e-5, 2.220e-5, 2.5e-5};
    for (std::size_t k = 0; k < s.size(); ++k) EXPECT_NEAR(s[k].centre, ref[k], 0.02 * 2.5e-5) << "t = " << s[k].t;
}

TEST(CouetteStartup, Morris1997MatchesAnalytic) {
    const auto s = runChannel("couette_startup.toml", kFrames);
    expectWithinTolerances(s);
    // Centre-line v(L/2) of REFERENCES.md section 3: 4.61e-7, 2.39e-6, 7.26e-6, 1.077e-5, 1.25e-5.
    // The 40-particle channel has no row at L/2: the mean of the two middle rows is the
    // linear interpolation, exact for the steady profile; 2 % of v0 = 2.5e-5 m/s.
    const Real ref[] = {4.61e-7, 2.39e-6, 7.26e-6, 1.077e-5, 1.25e-5};
    for (std::size_t k = 0; k < s.size(); ++k) EXPECT_NEAR(s[k].centre, ref[k], 0.02 * 2.5e-5) << "t = " << s[k].t;
}

TEST(PoiseuilleStartup, CapillaryScaleMatchesAnalytic) {
    expectWithinTolerances(runChannel("poiseuille_capillary.toml", kFrames));
}

TEST(CouetteStartup, CapillaryScaleMatchesAnalytic) {
    expectWithinTolerances(runChannel("couette_capillary.toml", kFrames));
}

TEST(PoiseuilleStartup, ErrorFallsWithResolution) {
    // 30, 45 and 60 particles across at the Morris parameters, compared at t = 0.225 s. The
    // error is dominated by the wall treatment (first order in dx near the wall): each step up
    // in resolution must lower both norms.
    Real prevL2 = std::numeric_limits<Real>::infinity(), prevLinf = prevL2;
    for (int across : {30, 45, 60}) {
        const auto s = runChannel("poiseuille_startup.toml", {10},
                                  {spacingOverride(1e-3, across), lengthOverride(1e-3, across)});
        const auto& e = s.back().err;
        RecordProperty("linf_" + std::to_string(across), std::to_string(e.linf));
        std::printf("  %d across: L2 %.3e  Linf %.3e\n", across, e.l2, e.linf);
        EXPECT_LT(e.l2, prevL2) << across << " across";
        EXPECT_LT(e.linf, prevLinf) << across << " across";
        EXPECT_LT(e.linf, kTransientTol);
        prevL2 = e.l2;
        prevLinf = e.linf;
    }
}

// Issue 14: the implicit viscous step at 10 times the explicit viscous limit (Morris
// parameters: 0.125 h^2/nu = 1.320e-4 s; dt = 0.0225/17 s = 1.3235e-3 s divides the output
// interval), against the analytic series with the same tolerances as the explicit step
// (2 % of the peak transient, 1 % steady; issue 2) and the same centre-line speeds.
TEST(ImplicitViscosity, Morris1997StartupAtTenTimesTheViscousLimit) {
    const std::vector<std::string> tenTimes{"time.viscosity=implicit", "time.dt=1.3235294117647059e-3"};
    const auto p = runChannel("poiseuille_startup.toml", kFrames, tenTimes);
    expectWithinTolerances(p);
    const Real pref[] = {4.465e-6, 8.469e-6, 1.650e-5, 2.220e-5, 2.5e-5};
    for (std::size_t k = 0; k < p.size(); ++k) EXPECT_NEAR(p[k].centre, pref[k], 0.02 * 2.5e-5) << "t = " << p[k].t;
    const auto c = runChannel("couette_startup.toml", kFrames, tenTimes);
    expectWithinTolerances(c);
    const Real cref[] = {4.61e-7, 2.39e-6, 7.26e-6, 1.077e-5, 1.25e-5};
    for (std::size_t k = 0; k < c.size(); ++k) EXPECT_NEAR(c[k].centre, cref[k], 0.02 * 2.5e-5) << "t = " << c[k].t;
}

// The implicit step (backward Euler for the viscous term, the splitting of docs/equations.md
// 7.1) is first order in dt. Start-up Couette (the harshest start: a step in wall velocity) at
// t = 0.045 s with dt = 0.0225/17, /34, /68, /136 s (10, 5, 2.5 and 1.25 times the viscous
// limit): the differences between successive runs, d_k = max |v(dt_k) - v(dt_k / 2)|, halve
// with dt, so the order log2(d_k / d_{k+1}) must lie in [0.8, 1.2] (a second-order scheme gives
// ~2, an inconsistent one ~0). Differences of the implicit runs themselves, not errors against
// the explicit run, whose own first-order time error (its forces see the half-step velocity) is
// of the size of the finest differences. The errors against it are printed for the record.
TEST(ImplicitViscosity, ErrorIsFirstOrderInDt) {
    const auto ref = runChannel("couette_startup.toml", {2}, {"time.viscosity=explicit"});
    const Real v0 = 2.5e-5;
    auto maxDiff = [v0](const analysis::Profile& a, const analysis::Profile& b) {
        Real e = 0;
        for (std::size_t k = 0; k < a.vx.size(); ++k) e = std::max(e, std::fabs(a.vx[k] - b.vx[k]) / v0);
        return e;
    };
    std::vector<analysis::Profile> runs;
    for (int steps : {17, 34, 68, 136}) {
        char dt[64];
        std::snprintf(dt, sizeof dt, "time.dt=%.17g", 0.0225 / steps);
        const auto s = runChannel("couette_startup.toml", {2}, {"time.viscosity=implicit", dt});
        ASSERT_NEAR(s.back().t, ref.back().t, 1e-12);
        std::printf("  dt = 0.0225/%d s: max |v - v_explicit| = %.3e of v0\n", steps, maxDiff(s.back().profile, ref.back().profile));
        runs.push_back(s.back().profile);
    }
    std::vector<Real> d;
    for (std::size_t k = 0; k + 1 < runs.size(); ++k) d.push_back(maxDiff(runs[k], runs[k + 1]));
    for (std::size_t k = 0; k + 1 < d.size(); ++k) {
        const Real order = std::log2(d[k] / d[k + 1]);
        std::printf("  differences %.3e, %.3e: order %.3f\n", d[k], d[k + 1], order);
        RecordProperty("order_" + std::to_string(k), std::to_string(order));
        EXPECT_GE(order, 0.8);
        EXPECT_LE(order, 1.2);
    }
}

namespace {
/// The steady Linf error (of the layered solution's peak) of a layered case after its end.
Real layeredSteadyError(const std::string& caseName, const std::vector<std::string>& overrides) {
    const scenario::Case cs = scenario::Case::fromFile(std::string(RBCSPH_SOURCE_DIR) + "/cases/" + caseName, overrides);
    const auto layers = scenario::layeredChannel(cs.spec().fluids, cs.spec().channel);
    EXPECT_TRUE(layers.has_value());
    const analysis::LayeredChannel lc = *layers;
    const int frames = static_cast<int>(std::llround(cs.spec().channel.endTime / cs.spec().channel.outputInterval));
    const auto s = runChannel(caseName, {frames}, overrides, [lc](Real y, Real) { return lc.velocity(y); },
                              lc.peakSpeed());
    return s.back().err.linf;
}
}  // namespace

// Issue 14: two fluids in layers (plasma 1.2 mPa s below y = W/2, a fluid 5 or 20 times more
// viscous above; cases/*_layered.toml), steady profiles against the piecewise analytic solution
// (analysis/layered.hpp) within 1 % of the peak speed (the tolerance), explicit and
// implicit at 40 particles across, implicit also at 80. With the interface viscosity's harmonic
// mean the errors are 0.10-0.49 % at 40 across (docs/validation.md); Morris' arithmetic mean
// gives 1.3-10 % there, so these fail if the interface viscosity goes back to it.
TEST(LayeredFlows, SteadyProfilesMatchThePiecewiseSolution) {
    for (const char* flow : {"couette_layered.toml", "poiseuille_layered.toml"})
        for (const char* mu2 : {"6e-3", "24e-3"})
            for (const char* step : {"explicit", "implicit"}) {
                const std::vector<std::string> o{std::string("region[0].viscosity=") + mu2,
                                                 std::string("time.viscosity=") + step};
                const Real e = layeredSteadyError(flow, o);
                std::printf("  %s mu2 = %s %s, 40 across: steady Linf %.3f %%\n", flow, mu2, step, 100 * e);
                EXPECT_LT(e, kSteadyTol) << flow << " mu2 " << mu2 << " " << step;
            }
}

TEST(LayeredFlows, SteadyProfilesMatchAtTwiceTheResolution) {
    for (const char* flow : {"couette_layered.toml", "poiseuille_layered.toml"})
        for (const char* mu2 : {"6e-3", "24e-3"}) {
            const std::vector<std::string> o{std::string("region[0].viscosity=") + mu2, "fluid.spacing=0.125e-6"};
            const Real e = layeredSteadyError(flow, o);
            std::printf("  %s mu2 = %s implicit, 80 across: steady Linf %.3f %%\n", flow, mu2, 100 * e);
            EXPECT_LT(e, kSteadyTol) << flow << " mu2 " << mu2;
        }
}
