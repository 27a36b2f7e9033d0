#include "analysis/profile.hpp"

#include <algorithm>
#include <cmath>

#include "analysis/analytic.hpp"
#include "core/error.hpp"

namespace rbcsph::analysis {

Real channelPeakSpeed(Real F, Real vb, Real vt, Real nu, Real L) {
    // Steady profile v(y) = F/(2nu) y(L-y) + vb (1 - y/L) + vt y/L is a parabola: sample finely.
    Real peak = 0;
    constexpr int samples = 2001;
    for (int k = 0; k < samples; ++k) {
        const Real y = L * k / (samples - 1);
        peak = std::max(peak, std::fabs(F / (2.0 * nu) * y * (L - y) + vb * (1.0 - y / L) + vt * y / L));
    }
    return peak;
}

Profile binVelocityX(const ParticleSet& ps, Phase phase, Real y0, Real y1, int bins, BinAt at) {
    RBCSPH_CHECK_GT(bins, 0);
    RBCSPH_CHECK_GT(y1, y0);
    Profile p;
    p.y.resize(static_cast<std::size_t>(bins));
    p.vx.assign(static_cast<std::size_t>(bins), 0.0);
    p.count.assign(static_cast<std::size_t>(bins), 0);
    const Real w = (y1 - y0) / bins;
    for (int b = 0; b < bins; ++b) p.y[static_cast<std::size_t>(b)] = y0 + (b + 0.5) * w;
    std::vector<Real> ysum(static_cast<std::size_t>(bins), 0.0);
    for (std::size_t i = 0; i < ps.size(); ++i) {
        if (ps.phaseOf(i) != phase) continue;
        const int b = static_cast<int>(std::floor((ps.y[i] - y0) / w));
        if (b < 0 || b >= bins) continue;
        p.vx[static_cast<std::size_t>(b)] += ps.vx[i];
        ysum[static_cast<std::size_t>(b)] += ps.y[i];
        ++p.count[static_cast<std::size_t>(b)];
    }
    for (std::size_t b = 0; b < p.vx.size(); ++b)
        if (p.count[b] > 0) {
            p.vx[b] /= p.count[b];
            if (at == BinAt::Mean) p.y[b] = ysum[b] / p.count[b];
        }
    return p;
}

ProfileError profileError(const Profile& p, const std::function<Real(Real)>& reference, Real scale) {
    ProfileError e;
    Real sum2 = 0;
    int used = 0;
    for (std::size_t b = 0; b < p.y.size(); ++b) {
        if (p.count[b] == 0) continue;
        const Real d = std::fabs(p.vx[b] - reference(p.y[b]));
        sum2 += d * d;
        e.linf = std::max(e.linf, d);
        ++used;
    }
    e.l2 = used > 0 ? std::sqrt(sum2 / used) : 0.0;
    e.l2 /= scale;
    e.linf /= scale;
    return e;
}

}  // namespace rbcsph::analysis
