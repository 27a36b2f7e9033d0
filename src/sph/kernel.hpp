#pragma once
/// \file The 2D cubic spline kernel (Monaghan & Lattanzio 1985), paper section 2.2.
///
/// Convention (docs/notation.md): h is the smoothing length, q = r/h, the support radius is 2h.
///   W(q) = sigma (1 - 1.5 q^2 + 0.75 q^3)   0 <= q < 1
///        = sigma 0.25 (2 - q)^3             1 <= q < 2
///        = 0                                q >= 2,        sigma = 10 / (7 pi h^2)  [1/m^2]
#include <numbers>

#include "core/types.hpp"

namespace rbcsph::sph {

struct CubicSpline2D {
    Real h;      ///< smoothing length (m)
    Real invH;   ///< 1/h (1/m)
    Real sigma;  ///< normalisation 10/(7 pi h^2) (1/m^2)

    explicit constexpr CubicSpline2D(Real h_) noexcept
        : h(h_), invH(1.0 / h_), sigma(10.0 / (7.0 * std::numbers::pi * h_ * h_)) {}

    constexpr Real support() const noexcept { return 2.0 * h; }

    /// W(r) (1/m^2).
    constexpr Real value(Real r) const noexcept {
        const Real q = r * invH;
        if (q < 1.0) return sigma * (1.0 - 1.5 * q * q + 0.75 * q * q * q);
        if (q < 2.0) { const Real t = 2.0 - q; return sigma * 0.25 * t * t * t; }
        return 0.0;
    }

    /// dW/dr (1/m^3); <= 0 everywhere.
    constexpr Real derivative(Real r) const noexcept {
        const Real q = r * invH;
        if (q < 1.0) return sigma * invH * (-3.0 * q + 2.25 * q * q);
        if (q < 2.0) { const Real t = 2.0 - q; return -sigma * invH * 0.75 * t * t; }
        return 0.0;
    }

    /// F(r) for 0 < r < 2h given 1/r, both pieces evaluated and one selected (no branch: for
    /// loops that are to vectorise, and a division saved where 1/r is known); the same value as
    /// gradFactor(r) up to round-off.
    constexpr Real gradFactorInside(Real r, Real invR) const noexcept {
        const Real q = r * invH, t = 2.0 - q;
        const Real inner = sigma * invH * invH * (-3.0 + 2.25 * q);
        const Real outer = -sigma * invH * 0.75 * t * t * invR;
        return q < 1.0 ? inner : outer;
    }

    /// F(r) = (dW/dr)/r (1/m^4), so that grad_i W_ij = F(r_ij) * (r_i - r_j).
    /// Finite at r -> 0: F(0) = -3 sigma / h^2.
    constexpr Real gradFactor(Real r) const noexcept {
        const Real q = r * invH;
        if (q < 1.0) return sigma * invH * invH * (-3.0 + 2.25 * q);
        if (q < 2.0) { const Real t = 2.0 - q; return -sigma * invH * 0.75 * t * t / r; }
        return 0.0;
    }
};

}  // namespace rbcsph::sph
