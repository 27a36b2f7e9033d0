// The rest shape (paper section 2.1): for both presets and two ring resolutions the minimiser
// converges on the force norm to a symmetric biconcave minimum of the right size; dissipative
// dynamics reaches the same state on the paper's time scale (about 0.15 s).
#include <gtest/gtest.h>

#include <cmath>
#include <numbers>
#include <string>

#include "membrane/membrane_params.hpp"
#include "membrane/relax.hpp"
#include "membrane/ring_energy.hpp"
#include "membrane/ring_shape.hpp"

using namespace rbcsph;
using namespace rbcsph::membrane;

namespace {

constexpr Real kPi = std::numbers::pi;
/// The paper's target diameter, "about 7.6 um" (section 2.1).
constexpr Real kPaperLength = 7.6e-6;

struct Case {
    std::string preset;
    int n;
};

MembraneParams paramsOf(const Case& c) {
    return makeParams(presetByName(c.preset), c.n, kPaperRadius, kPaperAreaFraction);
}

class RestShape : public ::testing::TestWithParam<Case> {};

}  // namespace

TEST_P(RestShape, ConvergedSymmetricBiconcaveMinimum) {
    const Case c = GetParam();
    const MembraneParams p = paramsOf(c);
    const RelaxResult r = makeRestShape(p, c.n, kPaperRadius);
    // Converged on the force norm (MinimiseOptions default: max |F_i| <= 1e-6 Kb/l0).
    EXPECT_TRUE(r.converged);
    EXPECT_LE(r.maxForce, 1e-6 * forceScale(p));
    EXPECT_EQ(r.energies.clampedAngles, 0);
    const ShapeMetrics m = measureShape(r.ring);
    // Issue 3: area within 0.1 % of se (the penalty leaves ~1e-5 here).
    EXPECT_NEAR(m.area, p.se, 1e-3 * p.se);
    // Issue 3: perimeter within 1 % of 2 pi R0 (the springs are compressed by ~0.3 %).
    EXPECT_NEAR(m.perimeter, 2 * kPi * kPaperRadius, 0.01 * 2 * kPi * kPaperRadius);
    // Length "about 7.6 um": the paper quotes two digits, so +-0.05 um is its own rounding;
    // the model gives 7.58-7.61 um for these cases.
    EXPECT_NEAR(m.length, kPaperLength, 0.05e-6);
    // Biconcave: the centre is thinner than the rims (1.55 vs 2.14 um).
    EXPECT_LT(m.centreThickness, 0.8 * m.rimThickness);
    // The two rims are equal by symmetry; the residual force tolerance leaves ~1e-5 relative.
    EXPECT_NEAR(m.rimThicknessA, m.rimThicknessB, 1e-4 * m.rimThickness);
    // A minimum, not a saddle: displace every coordinate at random by up to 5 % of l0 and
    // re-minimise; the energy returns to its value within 1e-5 relative (the energy error
    // of a state with residual force F is ~ N F^2 / (2 lambda_soft), at most 2e-7 measured),
    // while the saddles differ by more than 10 % (test below).
    const MinimumCheck mc = checkMinimum(r.ring, p, 0.05 * p.l0, 2024);
    EXPECT_TRUE(mc.converged);
    EXPECT_NEAR(mc.relativeChange, 0.0, 1e-5);
}

INSTANTIATE_TEST_SUITE_P(PresetsAndResolutions, RestShape,
                         ::testing::Values(Case{"section-2.1", 88}, Case{"section-2.1", 176},
                                           Case{"table-1", 88}, Case{"table-1", 176}),
                         [](const ::testing::TestParamInfo<Case>& caseInfo) {
                             std::string s = caseInfo.param.preset + "_N" +
                                             std::to_string(caseInfo.param.n);
                             for (char& ch : s) if (ch == '-' || ch == '.') ch = '_';
                             return s;
                         });

TEST(RestShape, ResolutionChangesTheShapeLittle) {
    // With the rescaled constants N = 88 and N = 176 describe the same continuum membrane:
    // lengths agree within 0.1 % and energies within 1 % (discretisation error ~ (l0/R)^2).
    const MembraneParams p88 = MembraneParams::section21(88);
    const MembraneParams p176 = MembraneParams::section21(176);
    const ShapeMetrics a = measureShape(makeRestShape(p88, 88, kPaperRadius).ring);
    const RelaxResult r176 = makeRestShape(p176, 176, kPaperRadius);
    const ShapeMetrics b = measureShape(r176.ring);
    EXPECT_NEAR(a.length, b.length, 1e-3 * a.length);
    EXPECT_NEAR(computeEnergies(makeRestShape(p88, 88, kPaperRadius).ring, p88).total(),
                r176.energies.total(), 0.01 * r176.energies.total());
}

TEST(RestShape, UnbrokenCircleStallsOnAHigherStationaryState) {
    // Without the mode-2 break the minimiser keeps the ring's full symmetry and stops on the
    // shrunken circle (a saddle): its energy is far above the biconcave minimum. This is why the
    // start is perturbed on purpose.
    const MembraneParams p = MembraneParams::section21();
    MinimiseOptions o;
    o.recordHistory = false;
    const RelaxResult round = minimiseEnergy(makeCircle(88, kPaperRadius), p, o);
    const RelaxResult rest = makeRestShape(p, 88, kPaperRadius);
    const ShapeMetrics m = measureShape(round.ring);
    EXPECT_GT(round.energies.total(), 1.1 * rest.energies.total());
    EXPECT_NEAR(m.reducedArea, 1.0, 1e-3);  // still a circle
}

TEST(RestShape, DynamicsSettlesOnThePapersTimeScaleToTheSameMinimum) {
    const MembraneParams p = MembraneParams::section21();
    std::vector<Vec2> start = makeCircle(88, kPaperRadius);
    perturbMode(start, 2, kDefaultMode2Amplitude);
    const Real mu = 1e-3;  // Pa s, paper section 3.1
    const Real zeta = membraneFriction(mu, p.l0, kPaperRadius);
    const TimeScales ts = timeScales(p, 88, kPaperRadius, mu, zeta);
    // REFERENCES.md section 1: mu R^3/kappa ~ 0.146 s.
    EXPECT_NEAR(ts.bending, 0.146, 0.005);
    DynamicsOptions d;
    d.friction = zeta;
    d.timeEnd = 3 * ts.bending;
    d.firstStep = ts.stiffest;
    d.maxStep = d.timeEnd / 500;
    const RelaxResult r = relaxDynamics(start, p, d);
    const RelaxResult rest = makeRestShape(p, 88, kPaperRadius);
    EXPECT_EQ(r.unconvergedSolves, 0);
    // Same state as the minimiser: energy within 1e-6 (the dynamics ends with a residual force
    // of ~1e-6 Kb/l0).
    EXPECT_NEAR(r.energies.total(), rest.energies.total(), 1e-6 * rest.energies.total());
    // The energy is monotone (backward Euler on a gradient flow decreases E every step, up to the
    // solver's round-off).
    for (std::size_t k = 1; k < r.history.size(); ++k)
        EXPECT_LE(r.history[k].energies.total(),
                  r.history[k - 1].energies.total() * (1 + 1e-9));
    // The paper: "after about 0.15 s ... the energy does not change". "Of order 0.15 s": within
    // a factor of three either way (measured: 0.085 s to reach 0.1 % of the final energy).
    const Real settle = settlingTime(r.history, 1e-3);
    EXPECT_GT(settle, 0.05);
    EXPECT_LT(settle, 0.45);
}
