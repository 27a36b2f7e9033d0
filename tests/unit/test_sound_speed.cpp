// The "auto" sound speed of a cell case (docs/equations.md section 9): the membrane's Laplace
// jump tau a kappa_max and the sound speed that holds the density to delta under it, checked
// on closed forms: a regular N-gon's curvature, the linear EOS's dp = c^2 rho delta, and
// buildScene's choice of the larger of Morris' and the membrane's terms (a given speed kept).
#include <gtest/gtest.h>

#include <cmath>
#include <numbers>
#include <vector>

#include "integrate/timestep.hpp"
#include "io/config.hpp"
#include "scenario/case.hpp"
#include "scenario/scene.hpp"

using namespace rbcsph;

namespace {
scenario::Scene shearScene(const std::vector<std::string>& overrides = {}) {
    const auto c = scenario::Case::fromFile(std::string(RBCSPH_SOURCE_DIR) + "/cases/shear.toml", overrides);
    return scenario::buildScene(c.spec());
}
}  // namespace

TEST(SoundSpeed, TheLaplaceJumpIsStressTimesHalfLengthTimesCurvature) {
    // T = tau a (N/m), dp = T kappa (Pa): 0.5 Pa x 4 um x 1/(1 um) = 2 Pa.
    EXPECT_DOUBLE_EQ(integrate::membranePressureJump(0.5, 4e-6, 1e6), 2.0);
    EXPECT_DOUBLE_EQ(integrate::membranePressureJump(-0.5, 4e-6, 1e6), 2.0);  // either shear sense
}

TEST(SoundSpeed, TheSpeedForAPressureHoldsTheLinearEosToItsDensityVariation) {
    // Linear EOS: dp = c^2 (rho - rho0) = c^2 rho0 delta, so c^2 rho delta = dp exactly.
    const Real c = integrate::soundSpeedForPressure(2.33, 1025.0, 0.005);
    EXPECT_NEAR(c * c * 1025.0 * 0.005, 2.33, 1e-12);
    EXPECT_NEAR(integrate::soundSpeedForPressure(2.33, 1025.0), std::sqrt(2.33 / 10.25), 1e-15);  // delta = 1 %
}

TEST(SoundSpeed, ARegularPolygonsCurvatureIsItsTurningAngleOverItsSide) {
    // N points on a circle of radius R: turning angle 2 pi/N over the side 2 R sin(pi/N) at
    // every point; -> 1/R as N grows.
    for (int n : {6, 88, 176}) {
        const Real R = 2.8e-6;
        std::vector<Vec2> ring;
        for (int k = 0; k < n; ++k) {
            const Real t = 2 * std::numbers::pi * k / n;
            ring.push_back({R * std::cos(t), R * std::sin(t)});
        }
        const Real expect = (2 * std::numbers::pi / n) / (2 * R * std::sin(std::numbers::pi / n));
        EXPECT_NEAR(scenario::maxRingCurvature(ring), expect, 1e-9 * expect) << n << " points";
    }
}

TEST(SoundSpeed, AutoInACellTakesTheLargerOfMorrisAndTheMembranesTerm) {
    const scenario::Scene sc = scenario::buildScene(scenario::Case::fromFile(std::string(RBCSPH_SOURCE_DIR) + "/cases/shear.toml").spec());
    const scenario::CellSoundSpeed& bc = sc.cellSound;
    const scenario::CellPart& cell = sc.cells.front();
    // The shear case: tau = mu 2U/H = 1e-3 x 4e-3 / 7e-6 Pa; a and kappa from the rest shape.
    EXPECT_NEAR(bc.flowStress, 1e-3 * 4e-3 / 7e-6, 1e-12);
    EXPECT_NEAR(bc.pressureJump, bc.flowStress * cell.halfLength * cell.maxCurvature, 1e-12 * bc.pressureJump);
    // The rest shape is about 7.6 um long with rims ~1 um in radius (docs/validation.md 2).
    EXPECT_NEAR(2 * cell.halfLength, 7.59e-6, 0.02e-6);
    EXPECT_GT(cell.maxCurvature, 0.8e6);
    EXPECT_LT(cell.maxCurvature, 1.3e6);
    EXPECT_GT(bc.membrane, bc.flow);
    EXPECT_EQ(sc.soundSpeed, bc.membrane);
    EXPECT_EQ(sc.params.fluid.eos.c, sc.soundSpeed);
    // The viscous limit still decides dt (c below 0.25 h / dt_viscous).
    EXPECT_GT(sc.limits.cfl, sc.limits.viscous);
}

TEST(SoundSpeed, AGivenSoundSpeedIsKept) {
    const scenario::Scene sc = shearScene({"fluid.sound_speed=0.3"});
    EXPECT_EQ(sc.soundSpeed, 0.3);
    EXPECT_EQ(sc.params.fluid.eos.c, 0.3);
}
