// Cubic spline kernel (Monaghan & Lattanzio 1985): normalisation, support, derivatives.
#include <gtest/gtest.h>

#include <cmath>

#include "sph/kernel.hpp"

using rbcsph::Real;
using rbcsph::sph::CubicSpline2D;

namespace {
/// sum_j W(|r_j - r0|) dx^2 over a square lattice of spacing dx around an offset point.
Real latticeSum(const CubicSpline2D& k, Real dx, Real ox, Real oy) {
    const int n = static_cast<int>(std::ceil(k.support() / dx)) + 2;
    Real s = 0;
    for (int i = -n; i <= n; ++i)
        for (int j = -n; j <= n; ++j) s += k.value(std::hypot(i * dx - ox, j * dx - oy)) * dx * dx;
    return s;
}
}  // namespace

TEST(CubicSpline2D, IntegratesToOneOnAFineLattice) {
    // A lattice with dx = h/50 is a midpoint quadrature of the integral of W: its error is
    // O((dx/h)^2) ~ 1e-4 of the kernel's curvature; measured error ~1e-6, asserted 1e-5.
    const CubicSpline2D k(1.0e-6);
    EXPECT_NEAR(latticeSum(k, k.h / 50.0, 0.0, 0.0), 1.0, 1e-5);
    EXPECT_NEAR(latticeSum(k, k.h / 50.0, 0.3 * k.h / 50.0, 0.1 * k.h / 50.0), 1.0, 1e-5);
}

TEST(CubicSpline2D, NormalisedOnTheSimulationLattice) {
    // At h = 1.3 dx (the default h_over_dx) the lattice sum deviates from 1 by the kernel's
    // discretisation error; 1 % bounds it at h/dx in [1.2, 1.5] (measured < 0.5 %).
    for (Real hdx : {1.2, 1.3, 1.5}) {
        const Real dx = 0.2e-6;
        const CubicSpline2D k(hdx * dx);
        EXPECT_NEAR(latticeSum(k, dx, 0.0, 0.0), 1.0, 1e-2) << "h/dx = " << hdx;
    }
}

TEST(CubicSpline2D, ZeroAtAndBeyondSupport) {
    const CubicSpline2D k(2.6e-7);
    for (Real r : {k.support(), k.support() * (1 + 1e-12), 1.5 * k.support(), 10.0 * k.support()}) {
        EXPECT_EQ(k.value(r), 0.0);
        EXPECT_EQ(k.derivative(r), 0.0);
        EXPECT_EQ(k.gradFactor(r), 0.0);
    }
    EXPECT_GT(k.value(k.support() * (1 - 1e-6)), 0.0);
}

TEST(CubicSpline2D, ValueAtOriginIsSigma) {
    const CubicSpline2D k(0.3);
    EXPECT_DOUBLE_EQ(k.value(0.0), 10.0 / (7.0 * M_PI * 0.3 * 0.3));
}

TEST(CubicSpline2D, DerivativeMatchesCentralDifference) {
    // Central difference error is O(e^2 W''') ~ 1e-10 relative for e = 1e-5 h; away from the
    // kinks at q = 1 and q = 2 (where W''' jumps) 1e-7 relative is safe.
    const CubicSpline2D k(1.0);
    for (Real q = 0.05; q < 1.99; q += 0.0731) {
        if (std::fabs(q - 1.0) < 1e-3) continue;
        const Real e = 1e-5;
        const Real fd = (k.value(q + e) - k.value(q - e)) / (2 * e);
        EXPECT_NEAR(k.derivative(q), fd, 1e-7 * k.sigma) << "q = " << q;
        EXPECT_NEAR(k.gradFactor(q) * q, k.derivative(q), 1e-14 * k.sigma) << "q = " << q;
    }
}

TEST(CubicSpline2D, ContinuousAtTheJoin) {
    // W and dW/dr are continuous at q = 1 (the spline is C2).
    const CubicSpline2D k(1.0);
    EXPECT_NEAR(k.value(1.0 - 1e-12), k.value(1.0), 1e-11);
    EXPECT_NEAR(k.derivative(1.0 - 1e-12), k.derivative(1.0), 1e-11);
}
