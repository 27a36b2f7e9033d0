#include "integrate/timestep.hpp"

#include <algorithm>
#include <cmath>
#include <limits>

namespace rbcsph::integrate {

Real TimeStepLimits::smallest() const noexcept {
    return viscousImplicit ? std::min(cfl, force) : std::min({cfl, viscous, force});
}

std::string TimeStepLimits::limiting() const {
    const Real s = smallest();
    if (s == cfl) return "cfl";
    if (s == viscous && !viscousImplicit) return "viscous";
    return "force";
}

TimeStepLimits timeStepLimits(Real h, Real c, Real nuMax, Real accelMax) {
    constexpr Real inf = std::numeric_limits<Real>::infinity();
    TimeStepLimits l;
    l.cfl = c > 0 ? 0.25 * h / c : inf;
    l.viscous = nuMax > 0 ? 0.125 * h * h / nuMax : inf;
    l.force = accelMax > 0 ? 0.25 * std::sqrt(h / accelMax) : inf;
    return l;
}

Real soundSpeedMorris1997(Real velocity, Real length, Real nu, Real bodyForce, Real delta) {
    const Real c2 = std::max({velocity * velocity / delta, nu * velocity / (length * delta),
                              bodyForce * length / delta});
    return std::sqrt(c2);
}

Real membranePressureJump(Real stress, Real halfLength, Real curvature) {
    return std::fabs(stress) * halfLength * curvature;
}

Real soundSpeedForPressure(Real pressure, Real density, Real delta) {
    return std::sqrt(std::fabs(pressure) / (density * delta));
}

}  // namespace rbcsph::integrate
