// Validation of the SPH solver against analytic start-up channel flows (issue 2; REFERENCES.md
// section 3; Morris, Fox & Zhu 1997 figures 3-4). Profiles are binned per particle row and
// compared with the series solution; errors are relative to the steady peak speed.
#include <gtest/gtest.h>

#include <cmath>
#include <limits>
#include <string>
#include <vector>

#include "analysis/analytic.hpp"
#include "analysis/profile.hpp"
#include "io/config.hpp"
#include "scenario/channel.hpp"
#include "sim/simulation.hpp"

using namespace rbcsph;

namespace {

struct Sample {
    Real t;
    analysis::ProfileError err;
    Real centre;  ///< SPH centre-line speed (m/s)
};

/// Run a case file (with overrides) and sample the profile error at each time in `fractions` of
/// the output interval (integers: dt divides the interval exactly when dt = "auto").
std::vector<Sample> runChannel(const std::string& caseName, const std::vector<int>& frames,
                               const std::vector<std::string>& overrides = {}) {
    auto cfg = io::Config::fromFile(std::string(RBCSPH_SOURCE_DIR) + "/cases/" + caseName);
    for (const auto& o : overrides) cfg.applyOverride(o);
    cfg.string("case.kind", "");
    cfg.string("case.description", "");
    const auto c = scenario::parseChannelCase(cfg);
    cfg.finish();
    auto b = scenario::buildChannel(c);
    const Real nu = c.viscosity / c.density;
    const Real peak = analysis::channelPeakSpeed(c.bodyForce, c.bottomVelocity, c.topVelocity, nu, c.width);
    sim::Simulation s(b.params, std::move(b.particles));
    s.initialise();
    std::vector<Sample> out;
    long long done = 0;
    for (int f : frames) {
        const auto target = std::llround(f * c.outputInterval / s.dt());
        for (; done < target; ++done) s.step();
        const Real t = s.time();
        const auto p = analysis::binVelocityX(s.particles(), Phase::Plasma, 0.0, c.width, b.across);
        const auto e = analysis::profileError(p, [&](Real y) { return scenario::channelAnalytic(c, y, t); }, peak);
        const Real centre = 0.5 * (p.vx[p.vx.size() / 2] + p.vx[(p.vx.size() - 1) / 2]);
        out.push_back({t, e, centre});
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
