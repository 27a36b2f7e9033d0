// Issue 17 on a shortened cell run: cases/shear.toml for 100 us (11,500 steps, 575 shifts),
// the discretisation measured every 10 us (analysis/discretisation.hpp). With the case's
// defaults (particle shifting, the sound speed's membrane term) every frame keeps the issue's
// thresholds: nearest-neighbour 1st percentile >= 0.7 dx and minimum >= 0.5 dx, largest empty
// disc <= 1.5 dx, |rho/rho0 - 1| 99th percentile <= 1 % and maximum <= 3 % in every phase, no
// fluid on the wrong side of the membrane. The paper's plain scheme with the Morris 1997 sound
// speed of the flow alone passes the density threshold in the cytoplasm within the same
// 100 us (1.1 % at 80 us, 1.4 % at 100 us, measured), so the test fails if the membrane term
// of the sound speed is lost. The full 10 ms and 60 ms runs are in docs/validation.md.
#include <gtest/gtest.h>

#include <string>
#include <vector>

#include "analysis/cell_metrics.hpp"
#include "analysis/discretisation.hpp"
#include "io/config.hpp"
#include "scenario/case.hpp"
#include "scenario/scene.hpp"
#include "sim/simulation.hpp"

using namespace rbcsph;

namespace {

struct Frame {
    Real t;
    analysis::DiscretisationQuality q;
    int wrongSide;
};

std::vector<Frame> runShear(const std::vector<std::string>& overrides, Real end, int frames) {
    const auto c = scenario::Case::fromFile(std::string(RBCSPH_SOURCE_DIR) + "/cases/shear.toml", overrides);
    scenario::Scene scene = scenario::buildScene(c.spec());
    auto sim = scenario::makeSimulation(scene, std::move(scene.particles));
    sim::Simulation& s = *sim;
    s.initialise();
    const scenario::ChannelCase& ch = c.spec().channel;
    analysis::CellTracker tracker(0, scene.cells.front().membraneCount, 0.5 * ch.width);
    std::vector<Frame> out;
    auto measure = [&] {
        out.push_back({s.time(), analysis::measureDiscretisation(s.particles(), s.cells(), ch.spacing),
                       tracker.measure(s.particles(), s.params().box, s.indexOfId()).wrongSide});
    };
    measure();
    const long long steps = std::llround(end / s.dt()), every = steps / frames;
    for (long long k = 1; k <= steps; ++k) {
        s.step();
        if (k % every == 0) measure();
    }
    return out;
}

}  // namespace

TEST(DiscretisationQuality, TheShearCaseWithItsDefaultsKeepsEveryThreshold) {
    const auto frames = runShear({}, 1e-4, 10);
    ASSERT_EQ(frames.size(), 11u);
    const analysis::DiscretisationThresholds issue17{};
    for (const auto& f : frames) {
        const auto v = analysis::thresholdViolations(f.q, issue17);
        EXPECT_TRUE(v.empty()) << "t = " << f.t << " s: " << v.front();
        EXPECT_EQ(f.wrongSide, 0) << "t = " << f.t << " s";
    }
}

TEST(DiscretisationQuality, ThePlainSchemeWithTheFlowsSoundSpeedPassesTheDensityThreshold) {
    // fluid.sound_speed = Morris 1997 of the flow alone (0.167 m/s, what "auto" gave before the
    // membrane term), no shifting: the paper's scheme as the code ran it before issue 17.
    const auto frames = runShear({"sph.regularisation=\"none\"", "fluid.sound_speed=0.16695677422593644"}, 1e-4, 10);
    Real worst = 0;
    for (const auto& f : frames) worst = std::max(worst, f.q.density[1].p99);
    EXPECT_GT(worst, analysis::DiscretisationThresholds{}.densityP99Max)
        << "the cytoplasm's 99th percentile stayed within 1 % (measured 1.4 % at 100 us)";
}
