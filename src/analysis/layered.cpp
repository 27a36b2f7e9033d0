#include "analysis/layered.hpp"

#include <algorithm>
#include <cmath>

#include "core/error.hpp"

namespace rbcsph::analysis {

LayeredChannel::LayeredChannel(std::vector<Layer> layers, Real bottomVelocity, Real topVelocity)
    : layers_(std::move(layers)), vb_(bottomVelocity) {
    RBCSPH_CHECK(!layers_.empty());
    Real y = 0, g = 0, P = 0, Q = 0;
    for (const Layer& l : layers_) {
        RBCSPH_CHECK_GT(l.top, y);
        RBCSPH_CHECK_GT(l.viscosity, 0.0);
        bottom_.push_back(y);
        g0_.push_back(g);
        p0_.push_back(P);
        q0_.push_back(Q);
        const Real d = l.top - y;
        P += d / l.viscosity;
        Q += (g * d - 0.5 * l.forceDensity * d * d) / l.viscosity;
        g -= l.forceDensity * d;
        y = l.top;
    }
    tau0_ = (topVelocity - bottomVelocity - Q) / P;
}

std::size_t LayeredChannel::layerAt(Real y) const {
    std::size_t k = 0;
    while (k + 1 < layers_.size() && y > layers_[k].top) ++k;
    return k;
}

Real LayeredChannel::velocity(Real y) const {
    const std::size_t k = layerAt(y);
    const Layer& l = layers_[k];
    const Real d = y - bottom_[k];
    const Real P = p0_[k] + d / l.viscosity;
    const Real Q = q0_[k] + (g0_[k] * d - 0.5 * l.forceDensity * d * d) / l.viscosity;
    return vb_ + tau0_ * P + Q;
}

Real LayeredChannel::shearStress(Real y) const {
    const std::size_t k = layerAt(y);
    return tau0_ + g0_[k] - layers_[k].forceDensity * (y - bottom_[k]);
}

Real LayeredChannel::peakSpeed() const {
    Real peak = 0;
    const Real W = width();
    for (int s = 0; s <= 2000; ++s) peak = std::max(peak, std::fabs(velocity(W * s / 2000.0)));
    for (const Layer& l : layers_) peak = std::max(peak, std::fabs(velocity(l.top)));
    return peak;
}

}  // namespace rbcsph::analysis
