#include "analysis/annulus.hpp"

#include <algorithm>
#include <cmath>

#include "core/error.hpp"

namespace rbcsph::analysis {

Real TaylorCouette::peak() const noexcept { return std::max(std::fabs(omega1) * r1, std::fabs(omega2) * r2); }

AnnulusStartup::AnnulusStartup(const TaylorCouette& tc, Real nu, Real interval, int cells)
    : tc_(tc), nu_(nu), dr_((tc.r2 - tc.r1) / cells), v_(static_cast<std::size_t>(cells) + 1, 0.0) {
    RBCSPH_CHECK_GT(tc.r2, tc.r1);
    RBCSPH_CHECK_GE(cells, 4);
    RBCSPH_CHECK_GT(interval, 0.0);
    const Real gap = tc.r2 - tc.r1;
    dt_ = interval / std::ceil(interval / (1e-3 * gap * gap / nu));
}

void AnnulusStartup::step(bool implicitEuler) {
    const Real dt = dt_;
    // (I - theta dt L) v' = (I + (1 - theta) dt L) v, theta = 1/2 (Crank-Nicolson) or 1;
    // L v_i = nu ((v_{i+1} - 2 v_i + v_{i-1}) / dr^2 + (v_{i+1} - v_{i-1}) / (2 r_i dr) - v_i / r_i^2).
    const std::size_t n = v_.size();
    const Real theta = implicitEuler ? 1.0 : 0.5;
    std::vector<Real> lo(n, 0.0), di(n, 1.0), up(n, 0.0), rhs(n, 0.0);
    rhs[0] = tc_.omega1 * tc_.r1;
    rhs[n - 1] = tc_.omega2 * tc_.r2;
    for (std::size_t i = 1; i + 1 < n; ++i) {
        const Real r = tc_.r1 + static_cast<Real>(i) * dr_;
        const Real a = nu_ * (1 / (dr_ * dr_) - 1 / (2 * r * dr_));  // coefficient of v_{i-1}
        const Real c = nu_ * (1 / (dr_ * dr_) + 1 / (2 * r * dr_));  // of v_{i+1}
        const Real b = -nu_ * (2 / (dr_ * dr_) + 1 / (r * r));        // of v_i
        const Real Lv = a * v_[i - 1] + b * v_[i] + c * v_[i + 1];
        rhs[i] = v_[i] + (1 - theta) * dt * Lv;
        lo[i] = -theta * dt * a;
        di[i] = 1 - theta * dt * b;
        up[i] = -theta * dt * c;
    }
    // Thomas algorithm.
    for (std::size_t i = 1; i < n; ++i) {
        const Real m = lo[i] / di[i - 1];
        di[i] -= m * up[i - 1];
        rhs[i] -= m * rhs[i - 1];
    }
    v_[n - 1] = rhs[n - 1] / di[n - 1];
    for (std::size_t i = n - 1; i-- > 0;) v_[i] = (rhs[i] - up[i] * v_[i + 1]) / di[i];
}

void AnnulusStartup::advanceTo(Real t) {
    const long long target = std::llround(t / dt_);
    while (steps_ < target) {
        step(steps_ < 2);
        ++steps_;
    }
    t_ = static_cast<Real>(steps_) * dt_;
}

Real AnnulusStartup::value(Real r) const {
    const Real u = std::clamp((r - tc_.r1) / dr_, 0.0, static_cast<Real>(v_.size() - 1));
    const auto i = std::min(static_cast<std::size_t>(u), v_.size() - 2);
    const Real f = u - static_cast<Real>(i);
    return (1 - f) * v_[i] + f * v_[i + 1];
}

Profile binAzimuthalVelocity(const ParticleSet& ps, Phase phase, const Box& box, Vec2 centre, Real r1, Real r2,
                             int bins) {
    RBCSPH_CHECK_GT(bins, 0);
    RBCSPH_CHECK_GT(r2, r1);
    Profile p;
    p.y.resize(static_cast<std::size_t>(bins));
    p.vx.assign(static_cast<std::size_t>(bins), 0.0);
    p.count.assign(static_cast<std::size_t>(bins), 0);
    const Real w = (r2 - r1) / bins;
    for (int b = 0; b < bins; ++b) p.y[static_cast<std::size_t>(b)] = r1 + (b + 0.5) * w;
    std::vector<Real> rsum(static_cast<std::size_t>(bins), 0.0);
    for (std::size_t i = 0; i < ps.size(); ++i) {
        if (ps.phaseOf(i) != phase) continue;
        const Vec2 d = box.minimumImage(ps.pos(i) - centre);
        const Real r = norm(d);
        const int b = static_cast<int>(std::floor((r - r1) / w));
        if (b < 0 || b >= bins) continue;
        p.vx[static_cast<std::size_t>(b)] += cross(d, ps.vel(i)) / r;
        rsum[static_cast<std::size_t>(b)] += r;
        ++p.count[static_cast<std::size_t>(b)];
    }
    for (std::size_t b = 0; b < p.vx.size(); ++b)
        if (p.count[b] > 0) {
            p.vx[b] /= p.count[b];
            p.y[b] = rsum[b] / p.count[b];
        }
    return p;
}

}  // namespace rbcsph::analysis
