// The steady layered-channel solution (analysis/layered.hpp; REFERENCES.md section 5), the
// reference of the two-layer validation flows: the plates' velocities, velocity and shear stress
// continuous at the interfaces, mu v'' = -f in each layer, and the single-fluid limits (Couette
// line, Poiseuille parabola F W^2 / (8 nu) at the centre).
#include <gtest/gtest.h>

#include <cmath>

#include "analysis/layered.hpp"

using namespace rbcsph;

TEST(LayeredChannel, OneLayerIsTheCouetteLineAndThePoiseuilleParabola) {
    const Real W = 1e-5, mu = 1.2e-3, rho = 1025, F = 200;
    const analysis::LayeredChannel c({{W, mu, 0.0}}, 0.0, 1e-3);
    for (Real y : {0.0, 0.3 * W, W}) EXPECT_NEAR(c.velocity(y), 1e-3 * y / W, 1e-15);
    const analysis::LayeredChannel p({{W, mu, rho * F}}, 0.0, 0.0);
    EXPECT_NEAR(p.velocity(0.5 * W), rho * F * W * W / (8 * mu), 1e-12);
    EXPECT_NEAR(p.peakSpeed(), rho * F * W * W / (8 * mu), 1e-12);
    EXPECT_NEAR(p.shearStress(0.0), rho * F * W / 2, 1e-9);
}

TEST(LayeredChannel, TwoLayersKeepVelocityAndShearStressContinuous) {
    // Plasma 1.2 mPa s below a = 0.4 W, a fluid 20 times more viscous above, a body force and a
    // moving plate together; one-sided finite differences (h = 1e-6 W) of v give mu v' = tau on
    // each side of the interface, and tau jumps nowhere; v(0) = vb, v(W) = vt.
    const Real W = 1e-5, a = 0.4 * W, mu1 = 1.2e-3, mu2 = 24e-3, f = 1025 * 200.0;
    const analysis::LayeredChannel c({{a, mu1, f}, {W, mu2, f}}, -1e-4, 1e-3);
    EXPECT_NEAR(c.velocity(0.0), -1e-4, 1e-16);
    EXPECT_NEAR(c.velocity(W), 1e-3, 1e-15);
    const Real h = 1e-6 * W;
    const Real below = mu1 * (c.velocity(a) - c.velocity(a - h)) / h;
    const Real above = mu2 * (c.velocity(a + h) - c.velocity(a)) / h;
    EXPECT_NEAR(below, c.shearStress(a), 1e-4 * std::fabs(c.shearStress(a)) + f * h);
    EXPECT_NEAR(above, c.shearStress(a), 1e-4 * std::fabs(c.shearStress(a)) + f * h);
    EXPECT_NEAR(c.shearStress(a - h), c.shearStress(a + h), 2.1 * f * h);
    // mu v'' = -f inside each layer (central differences).
    for (Real y : {0.2 * W, 0.7 * W}) {
        const Real mu = y < a ? mu1 : mu2, g = 1e-3 * W;
        const Real v2 = (c.velocity(y + g) - 2 * c.velocity(y) + c.velocity(y - g)) / (g * g);
        EXPECT_NEAR(mu * v2, -f, 1e-6 * f) << y;
    }
}
