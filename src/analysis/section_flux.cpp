#include "analysis/section_flux.hpp"

#include <cmath>

#include "core/error.hpp"

namespace rbcsph::analysis {

namespace {
/// The cubic B-spline of knot spacing s, centred at 0, integral 1 (the 1D M4 kernel, h = s).
Real bspline(Real x, Real s) noexcept {
    const Real q = std::fabs(x) / s;
    if (q >= 2) return 0;
    const Real c = 2.0 / (3.0 * s);
    return q < 1 ? c * (1 - 1.5 * q * q + 0.75 * q * q * q) : c * 0.25 * (2 - q) * (2 - q) * (2 - q);
}
}  // namespace

SectionFluxes sectionFlux(const ParticleSet& ps, const Box& box, const std::vector<Real>& sections, Real spacing) {
    RBCSPH_CHECK_GT(spacing, 0.0);
    SectionFluxes out{std::vector<Real>(sections.size(), 0.0), std::vector<Real>(sections.size(), 0.0)};
    for (std::size_t k = 0; k < sections.size(); ++k) {
        Real q = 0, a = 0;
        for (std::size_t i = 0; i < ps.size(); ++i) {
            if (ps.phaseOf(i) == Phase::Wall) continue;
            const Real w = bspline(box.wrapDx(ps.x[i] - sections[k]), spacing);
            if (w == 0) continue;
            const Real v = ps.mass[i] / ps.rho0[i] * w;
            q += v * ps.vx[i];
            a += v;
        }
        out.flux[k] = q;
        out.area[k] = a;
    }
    return out;
}

Real lubricationFlux(const std::function<Real(Real)>& gap, Real x0, Real L, Real F, Real nu, int samples) {
    RBCSPH_CHECK_GT(samples, 0);
    Real integral = 0;
    const Real dxs = L / samples;
    for (int k = 0; k < samples; ++k) {
        const Real h = gap(x0 + (k + 0.5) * dxs);
        integral += dxs / (h * h * h);
    }
    return F * L / (12 * nu * integral);
}

}  // namespace rbcsph::analysis
