// Validation of the paper's experiments on shortened runs (issue 4): a cell in Poiseuille flow
// (section 3.1) and in shear flow (section 3.2). Full runs are recorded in docs/validation.md.
#include <gtest/gtest.h>

#include <cmath>
#include <numbers>
#include <string>
#include <vector>

#include "analysis/analytic.hpp"
#include "analysis/cell_metrics.hpp"
#include "analysis/profile.hpp"
#include "geometry/walls.hpp"
#include "io/config.hpp"
#include "scenario/case.hpp"
#include "scenario/scene.hpp"
#include "sim/simulation.hpp"

using namespace rbcsph;

namespace {

struct CellRun {
    std::vector<Real> t;
    std::vector<analysis::CellMetrics> m;
    std::vector<Real> plasmaMean, plasmaMax;
    Vec2 momentum;
    Real momentumScale = 0;
};

scenario::CaseSpec loadCell(const std::string& name, const std::vector<std::string>& overrides) {
    return scenario::Case::fromFile(std::string(RBCSPH_SOURCE_DIR) + "/cases/" + name, overrides).spec();
}

/// Run a cell case to `end` (s), measuring every `every` steps.
CellRun runCell(const scenario::CaseSpec& c, Real end, int samples) {
    auto scene = scenario::buildScene(c);
    ParticleSet particles = std::move(scene.particles);
    auto sim = scenario::makeSimulation(scene, std::move(particles));
    sim::Simulation& s = *sim;
    s.initialise();
    analysis::CellTracker tracker(0, scene.cells.at(0).membraneCount, 0.5 * c.channel.width);
    CellRun r;
    const auto steps = std::llround(end / s.dt());
    auto sample = [&] {
        r.t.push_back(s.time());
        r.m.push_back(tracker.measure(s.particles(), s.params().box, s.indexOfId()));
        const auto& ps = s.particles();
        Real sum = 0, mx = -1e300;
        int n = 0;
        for (std::size_t i = 0; i < ps.size(); ++i)
            if (ps.phaseOf(i) == Phase::Plasma) { sum += ps.vx[i]; mx = std::max(mx, ps.vx[i]); ++n; }
        r.plasmaMean.push_back(sum / n);
        r.plasmaMax.push_back(mx);
    };
    sample();
    for (long long k = 1; k <= steps; ++k) {
        s.step();
        if (k % std::max(1LL, steps / samples) == 0) sample();
    }
    const auto& ps = s.particles();
    for (std::size_t i = 0; i < ps.size(); ++i) {
        if (ps.phaseOf(i) == Phase::Wall) continue;
        r.momentum += ps.mass[i] * ps.vel(i);
        r.momentumScale += ps.mass[i] * norm(ps.vel(i));
    }
    return r;
}

void expectNoLeakAndAreaKept(const CellRun& r) {
    for (std::size_t k = 0; k < r.m.size(); ++k) {
        EXPECT_EQ(r.m[k].wrongSide, 0) << "fluid crossed the membrane at t = " << r.t[k];
        // Issue 4: cell area conserved within 1 %.
        EXPECT_NEAR(r.m[k].area / r.m[0].area, 1.0, 0.01) << "t = " << r.t[k];
    }
}

}  // namespace

TEST(CellInPoiseuille, MovesBetweenMeanAndMaxPlasmaSpeedAndTurnsConcaveAtTheRear) {
    // 60 us (0.6 of the viscous time W^2/nu) of cases/poiseuille.toml with a 12 um period.
    const auto c = loadCell("poiseuille.toml", {"domain.length=12e-6"});
    const auto r = runCell(c, 6e-5, 12);
    expectNoLeakAndAreaKept(r);
    const auto& first = r.m.front();
    const auto& last = r.m.back();
    // Downstream, faster than the plasma on average and slower than its fastest particles
    // (Tsubota 2006, Shi 2012: the cell moves between the mean and the maximum plasma speed).
    EXPECT_GT(last.velocity.x, r.plasmaMean.back());
    EXPECT_LT(last.velocity.x, r.plasmaMax.back());
    EXPECT_GT(last.centroid.x, first.centroid.x);
    // Parachute forming: the rear concavity deepens, the front flattens (both start equal for the
    // biconcave shape). In 60 us each moves by ~4.5 % (measured; the full 10 ms run in
    // docs/validation.md goes much further); 2 % is far above round-off and catches a wrong sign.
    EXPECT_NEAR(first.rearDepth, first.frontDepth, 1e-3 * first.rearDepth);
    EXPECT_GT(last.rearDepth, first.rearDepth * 1.02);
    EXPECT_LT(last.frontDepth, first.frontDepth * 0.98);
    // Symmetric about the axis: the mirrored outline lies within 0.1 % of the length of itself,
    // and the centroid stays on the axis within 1 % of the width.
    EXPECT_LT(last.symmetryError, 1e-3);
    EXPECT_NEAR(last.centroid.y, 0.5 * c.channel.width, 0.01 * c.channel.width);
}

TEST(CellInShear, TankTreadsClockwiseWithCirculatingCytoplasm) {
    // 40 us of cases/shear.toml (0.8 of the viscous time H^2/nu = 50 us).
    const auto c = loadCell("shear.toml", {});
    const auto r = runCell(c, 4e-5, 8);
    expectNoLeakAndAreaKept(r);
    // The tagged particle's material angle advances clockwise (negative) at every sample of the
    // second half, as the shear (top plate +x) imposes.
    for (std::size_t k = r.m.size() / 2; k < r.m.size(); ++k) {
        Real d = r.m[k].taggedMaterialAngle - r.m[k - 1].taggedMaterialAngle;
        d -= 2 * std::numbers::pi * std::round(d / (2 * std::numbers::pi));
        EXPECT_LT(d, 0.0) << "t = " << r.t[k];
    }
    // Cytoplasm rotates clockwise too, and the major axis tilts towards the extension axis
    // (positive inclination for this shear).
    EXPECT_LT(r.m.back().cytoplasmRotation, 0.0);
    EXPECT_GT(r.m.back().inclination, 0.0);
    // Momentum budget: the plates move in opposite directions, so the fluid's net x-momentum
    // stays small against sum m|v| (1 % of it).
    EXPECT_LT(std::fabs(r.momentum.x), 0.01 * r.momentumScale);
}

TEST(CellInShear, StifferTable1CellDeformsLess) {
    // Same flow for 20 us: the change of the deformation index of the table-1 cell (stiffer by
    // 170x in bending, 17,000x in stretching) must be smaller than the default cell's.
    const auto soft = runCell(loadCell("shear.toml", {}), 2e-5, 2);
    const auto stiff = runCell(loadCell("shear.toml", {"membrane.preset=\"table-1\""}), 2e-5, 2);
    const Real dSoft = std::fabs(soft.m.back().deformationIndex - soft.m.front().deformationIndex);
    const Real dStiff = std::fabs(stiff.m.back().deformationIndex - stiff.m.front().deformationIndex);
    EXPECT_LT(dStiff, dSoft);
    EXPECT_GT(dSoft, 0.0);
}

TEST(CellCases, WithoutTheCellTheChannelFlowIsAnalytic) {
    // The fluid of each cell case alone (same width, fluid and drive; a short period) reaches
    // the analytic start-up profile: within 2 % of the peak speed at 0.225 W^2/nu and 1 % at
    // 0.9 W^2/nu (issue 2's tolerances).
    for (const char* name : {"poiseuille.toml", "shear.toml"}) {
        auto ch = loadCell(name, {}).channel;
        ch.length = 2e-6;
        auto b = scenario::buildChannel(ch);
        sim::Simulation s(b.params, std::move(b.particles));
        s.initialise();
        const Real nu = ch.viscosity / ch.density;
        const Real tau = ch.width * ch.width / nu;
        const Real peak = analysis::channelPeakSpeed(ch.bodyForce, ch.bottomVelocity, ch.topVelocity, nu, ch.width);
        for (auto [frac, tol] : {std::pair{0.225, 0.02}, std::pair{0.9, 0.01}}) {
            while (s.time() < frac * tau) s.step();
            const Real t = s.time();
            const auto p = analysis::binVelocityX(s.particles(), Phase::Plasma, 0.0, ch.width, b.across);
            const auto e = analysis::profileError(p, [&](Real y) { return scenario::channelAnalytic(ch, y, t); }, peak);
            EXPECT_LT(e.linf, tol) << name << " at t = " << t;
        }
    }
}

TEST(CellInStenosis, ShortRunEnteringTheThroatKeepsItsAreaAndNoLeak) {
    // A shortened form of cases/stenosis.toml (the full 12 ms run, 35 min on one thread, is
    // recorded in docs/validation.md 4.4: the cell passes the throat and its deformation index
    // peaks there): the cell placed where the vessel narrows (centroid 12 um, the throat at
    // 15 um, its front 1 um from the throat), 40 us. Its axis is the vessel's (the middle of the
    // fluid across it, 5 um for this symmetric stenosis), it moves towards the throat, keeps its
    // area within 1 % and no fluid crosses its membrane (issue 12).
    const auto c = loadCell("stenosis.toml", {"membrane.centre_x=12e-6"});
    ASSERT_TRUE(c.channel.vessel);
    auto scene = scenario::buildScene(c);
    ParticleSet particles = std::move(scene.particles);
    auto sim = scenario::makeSimulation(scene, std::move(particles));
    sim->initialise();
    const geometry::Walls* walls = scene.walls.get();
    analysis::CellTracker tracker(0, scene.cells.at(0).membraneCount, 0.5 * c.channel.width);
    tracker.setAxis([walls](Vec2 p) {
        const auto [a, b] = walls->openInterval(p, 1e-12);
        return 0.5 * (a + b);
    });
    CellRun r;
    const auto steps = std::llround(4e-5 / sim->dt());
    for (long long k = 0; k <= steps; ++k) {
        if (k > 0) sim->step();
        if (k % (steps / 4) != 0) continue;
        r.t.push_back(sim->time());
        r.m.push_back(tracker.measure(sim->particles(), sim->params().box, sim->indexOfId()));
        EXPECT_NEAR(tracker.lastAxisY(), 5e-6, 1e-9) << "the stenosis is symmetric about y = 5 um";
    }
    expectNoLeakAndAreaKept(r);
    EXPECT_GT(r.m.back().centroid.x, r.m.front().centroid.x) << "downstream, into the throat";
    EXPECT_GT(r.m.back().velocity.x, 0.0);
}
