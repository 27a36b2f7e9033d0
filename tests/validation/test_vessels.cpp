// Validation of walls of any shape (issue 12; docs/geometry.md, docs/validation.md section 4):
// Taylor-Couette flow against A r + B / r and its start-up, the flat channel's start-up flows with
// the walls given as [[wall]] plates or polygons, and the flux through a gentle periodic stenosis
// against lubrication theory. The full runs and both layouts: scripts/validation_geometry.sh.
#include <gtest/gtest.h>

#include <cmath>
#include <limits>
#include <string>
#include <vector>

#include "analysis/analytic.hpp"
#include "analysis/annulus.hpp"
#include "analysis/profile.hpp"
#include "analysis/section_flux.hpp"
#include "scenario/case.hpp"
#include "scenario/channel.hpp"
#include "scenario/scene.hpp"
#include "scenario/walls.hpp"

using namespace rbcsph;

namespace {

const std::string kSource = RBCSPH_SOURCE_DIR;

/// A case built as `rbcsph run` builds it, initialised.
struct CaseRun {
    scenario::Case cs;
    scenario::Scene scene;
    std::unique_ptr<sim::Simulation> sim;
    explicit CaseRun(const std::string& file, const std::vector<std::string>& overrides)
        : cs(scenario::Case::fromFile(kSource + "/" + file, overrides)), scene(scenario::buildScene(cs.spec())) {
        ParticleSet ps = std::move(scene.particles);
        sim = scenario::makeSimulation(scene, std::move(ps));
        sim->initialise();
    }
    const scenario::ChannelCase& channel() const { return cs.spec().channel; }
    /// Step to time t (a whole number of steps: dt = "auto" divides the output interval).
    void stepTo(Real t) {
        const auto target = std::llround(t / sim->dt());
        while (sim->stepCount() < target) sim->step();
    }
};

std::string set(const std::string& key, Real v) {
    char b[96];
    std::snprintf(b, sizeof b, "%s=%.17g", key.c_str(), v);
    return b;
}

struct AnnulusErrors {
    Real steady = 0;        ///< Linf against A r + B / r at the end, of the peak speed
    Real startup = 0;       ///< largest Linf against the start-up reference over the early frames
};

/// cases/taylor_couette.toml at spacing dx for 1.2e-5 s (1.3 gap^2 / nu: its slowest mode has
/// decayed to 3e-6), the inner (or the outer) circle spinning at 1 mm/s.
AnnulusErrors taylorCouette(Real dx, bool outerSpins) {
    std::vector<std::string> o{set("fluid.spacing", dx), "time.end=1.2e-5", "output.frames=false"};
    if (outerSpins) {
        o.push_back("wall[0].angular_velocity=0");
        o.push_back("wall[1].angular_velocity=200");
    }
    CaseRun r("cases/taylor_couette.toml", o);
    // Only wall particles within reach of the fluid were laid: each within 2h + dx/2 of a fluid
    // particle (brute force).
    {
        const auto& ps = r.sim->particles();
        const Real reach = 2 * r.sim->params().fluid.h + 0.5 * dx;
        std::size_t far = 0, walls = 0;
        for (std::size_t w = 0; w < ps.size(); ++w) {
            if (ps.phaseOf(w) != Phase::Wall) continue;
            ++walls;
            bool near = false;
            for (std::size_t f = 0; f < ps.size() && !near; ++f)
                near = ps.phaseOf(f) != Phase::Wall && norm(ps.pos(w) - ps.pos(f)) <= reach;
            far += !near;
        }
        EXPECT_GT(walls, 0u);
        EXPECT_EQ(far, 0u) << "wall particles out of the fluid's reach";
    }
    const auto a = scenario::annulus(*r.channel().bodies);
    if (!a) {
        ADD_FAILURE() << "cases/taylor_couette.toml: two concentric circles";
        return {};
    }
    const analysis::TaylorCouette tc{a->r1, a->r2, a->omega1, a->omega2};
    EXPECT_NEAR(tc.peak(), 1e-3, 1e-15) << "both cases have a wall at 1 mm/s";
    const Real nu = r.channel().viscosity / r.channel().density;
    analysis::AnnulusStartup startup(tc, nu, r.channel().outputInterval);
    const int bins = static_cast<int>(std::lround((a->r2 - a->r1) / dx));
    AnnulusErrors e;
    for (Real t : {1e-6, 2e-6, 4e-6, 1.2e-5}) {
        r.stepTo(t);
        const auto p = analysis::binAzimuthalVelocity(r.sim->particles(), Phase::Plasma, r.sim->params().box, a->centre,
                                                      a->r1, a->r2, bins);
        startup.advanceTo(r.sim->time());
        e.startup = std::max(e.startup, analysis::profileError(p, [&](Real x) { return startup.value(x); }, tc.peak()).linf);
        e.steady = analysis::profileError(p, [&](Real x) { return tc.steady(x); }, tc.peak()).linf;
    }
    return e;
}

}  // namespace

// Issue 12: steady within 1 % of the peak speed at two resolutions, the error falling with dx;
// the start-up within the channel cases' transient tolerance, 2 % of the peak. Measured (fitted
// layout): inner 0.37 % and 0.20 %, outer 0.23 % and 0.14 % (docs/validation.md 4.1).
TEST(TaylorCouette, InnerSpinningMatchesArPlusBOverRAndConverges) {
    const auto coarse = taylorCouette(0.2e-6, false);  // 15 spacings across the gap
    const auto fine = taylorCouette(0.1e-6, false);    // 30
    std::printf("  inner: steady Linf %.4f -> %.4f, start-up %.4f -> %.4f\n", coarse.steady, fine.steady, coarse.startup,
                fine.startup);
    EXPECT_LT(coarse.steady, 0.01);
    EXPECT_LT(fine.steady, 0.01);
    EXPECT_LT(fine.steady, coarse.steady) << "the error falls as dx falls";
    EXPECT_LT(coarse.startup, 0.02);
    EXPECT_LT(fine.startup, 0.02);
}

TEST(TaylorCouette, OuterSpinningMatchesArPlusBOverRAndConverges) {
    const auto coarse = taylorCouette(0.2e-6, true);
    const auto fine = taylorCouette(0.1e-6, true);
    std::printf("  outer: steady Linf %.4f -> %.4f, start-up %.4f -> %.4f\n", coarse.steady, fine.steady, coarse.startup,
                fine.startup);
    EXPECT_LT(coarse.steady, 0.01);
    EXPECT_LT(fine.steady, 0.01);
    EXPECT_LT(fine.steady, coarse.steady);
    EXPECT_LT(coarse.startup, 0.02);
    EXPECT_LT(fine.startup, 0.02);
}

// A flat channel given as [[wall]] plates or as polygons reproduces the Morris 1997 start-up
// flows to the channel validation's tolerances (test_channel_flows.cpp): each transient profile
// within 2 % of the peak speed, the steady one within 1 %. Measured: the [walls] plates' errors
// (Poiseuille 0.21 %, Couette 0.03 % steady; docs/validation.md 4.2).
TEST(FlatChannel, PlatesAndPolygonsReproduceStartupPoiseuilleAndCouette) {
    for (const char* name : {"poiseuille_plates", "poiseuille_polygon", "couette_plates", "couette_polygon"}) {
        CaseRun r(std::string("tests/data/geometry/") + name + ".toml", {});
        const auto& c = r.channel();
        const auto f = scenario::flatChannel(*r.scene.walls, c.spacing);
        ASSERT_TRUE(f.has_value()) << name << ": the walls bound a flat channel";
        EXPECT_NEAR(f->width, 1e-3, 1e-12) << name;
        const Real nu = c.viscosity / c.density;
        const Real peak = analysis::channelPeakSpeed(c.bodyForce, f->bottomVelocity, f->topVelocity, nu, f->width);
        const int bins = static_cast<int>(std::lround(f->width / c.spacing));
        for (int frame : {1, 2, 5, 10, 40}) {
            r.stepTo(frame * c.outputInterval);
            const Real t = r.sim->time();
            const auto p = analysis::binVelocityX(r.sim->particles(), Phase::Plasma, f->y0, f->y0 + f->width, bins,
                                                  analysis::BinAt::Mean);
            const auto e = analysis::profileError(p, [&](Real y) { return scenario::channelAnalytic(c, *f, y, t); }, peak);
            EXPECT_LT(e.linf, frame == 40 ? 0.01 : 0.02) << name << ", t = " << t;
        }
    }
}

// A gentle periodic stenosis (cases/stenosis_flux.toml: length ten widths, severity 0.3) at 40
// spacings across: the flux through every cross-section equal within 1 % (averaged over the
// second half of the run, when the flow is steady), and equal to lubrication theory's
// Q = rho F L / (12 mu integral dx / h^3) within 3 % (issue 12). Measured: 0.57 % and +0.33 %;
// at 20 across 1.0 % and +1.2 % (docs/validation.md 4.3).
TEST(Stenosis, FluxEqualThroughEverySectionAndLubricationTheory) {
    CaseRun r("cases/stenosis_flux.toml", {"fluid.spacing=2.5e-7"});
    const auto& c = r.channel();
    const auto along = static_cast<int>(std::lround(c.length / c.spacing));
    std::vector<Real> x;
    for (int k = 0; k < along; ++k) x.push_back((k + 0.5) * c.spacing);
    std::vector<Real> mean(x.size(), 0.0);
    int frames = 0;
    for (int k = 1; k <= 20; ++k) {
        r.stepTo(k * c.outputInterval);
        if (r.sim->time() < 0.5 * c.endTime * (1 - 1e-9)) continue;
        const auto q = analysis::sectionFlux(r.sim->particles(), r.sim->params().box, x, c.spacing);
        for (std::size_t s = 0; s < x.size(); ++s) mean[s] += q.flux[s];
        ++frames;
    }
    ASSERT_EQ(frames, 11);
    Real all = 0;
    for (Real& q : mean) all += (q /= frames) / static_cast<Real>(mean.size());
    Real spread = 0;
    for (Real q : mean) spread = std::max(spread, std::fabs(q / all - 1));
    const geometry::Walls& walls = *r.scene.walls;
    const Real lubrication = analysis::lubricationFlux([&](Real xx) { return walls.openHeight(xx, 1e-12); }, 0.0, c.length,
                                                       c.bodyForce, c.viscosity / c.density, along);
    std::printf("  flux %.5g m^2/s, spread between sections %.4f, lubrication %.5g (%+.4f)\n", all, spread, lubrication,
                all / lubrication - 1);
    EXPECT_LT(spread, 0.01);
    EXPECT_NEAR(all / lubrication, 1.0, 0.03);
}
