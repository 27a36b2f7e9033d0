#pragma once
/// \file Analytic start-up channel flows between plates y = 0 and y = L (REFERENCES.md section 3;
/// Morris, Fox & Zhu 1997, eqs. 21-22). Both series converge fast for t > 0; `terms` caps them.
#include <cmath>
#include <numbers>

#include "core/types.hpp"

namespace rbcsph::analysis {

/// Start-up Poiseuille flow from rest under body force F (m/s^2) along x, fixed plates:
///   v = F/(2 nu) y (L - y) - sum_n 4 F L^2/(nu pi^3 (2n+1)^3) sin((2n+1) pi y/L) exp(-(2n+1)^2 pi^2 nu t/L^2)
inline Real poiseuilleStartup(Real y, Real t, Real F, Real nu, Real L, int terms = 200) noexcept {
    constexpr Real pi = std::numbers::pi;
    Real v = F / (2.0 * nu) * y * (L - y);
    for (int n = 0; n < terms; ++n) {
        const Real k = 2.0 * n + 1.0;
        const Real e = std::exp(-k * k * pi * pi * nu * t / (L * L));
        if (e < 1e-300) break;
        v -= 4.0 * F * L * L / (nu * pi * pi * pi * k * k * k) * std::sin(k * pi * y / L) * e;
    }
    return v;
}

/// Start-up Couette flow from rest, upper plate (y = L) at v0, lower plate fixed:
///   v = v0 y/L + sum_{n>=1} 2 v0/(n pi) (-1)^n sin(n pi y/L) exp(-n^2 pi^2 nu t/L^2)
inline Real couetteStartup(Real y, Real t, Real v0, Real nu, Real L, int terms = 2000) noexcept {
    constexpr Real pi = std::numbers::pi;
    Real v = v0 * y / L;
    for (int n = 1; n <= terms; ++n) {
        const Real e = std::exp(-n * n * pi * pi * nu * t / (L * L));
        if (e < 1e-300) break;
        v += 2.0 * v0 / (n * pi) * ((n % 2) ? -1.0 : 1.0) * std::sin(n * pi * y / L) * e;
    }
    return v;
}

/// Superposition for a channel of width L with body force F, lower plate at vb and upper at vt,
/// all switched on at t = 0 from rest (the equation is linear).
inline Real channelStartup(Real y, Real t, Real F, Real vb, Real vt, Real nu, Real L) noexcept {
    Real v = 0;
    if (F != 0) v += poiseuilleStartup(y, t, F, nu, L);
    if (vt != 0) v += couetteStartup(y, t, vt, nu, L);
    if (vb != 0) v += couetteStartup(L - y, t, vb, nu, L);
    return v;
}

/// Peak steady speed of that flow: max over y of |v(y, infinity)|, for normalising errors.
Real channelPeakSpeed(Real F, Real vb, Real vt, Real nu, Real L);

}  // namespace rbcsph::analysis
