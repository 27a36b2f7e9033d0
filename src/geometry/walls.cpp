#include "geometry/walls.hpp"

#include <algorithm>
#include <cmath>
#include <limits>

namespace rbcsph::geometry {

Walls::Walls(Box domain, std::vector<std::unique_ptr<Body>> bodies) : domain_(domain), bodies_(std::move(bodies)) {}

Real Walls::signedDistance(Vec2 p) const {
    Real d = std::numeric_limits<Real>::infinity();
    for (const auto& b : bodies_) d = std::min(d, b->signedDistance(p));
    return d;
}

std::pair<std::size_t, SurfacePoint> Walls::nearest(Vec2 p) const {
    std::pair<std::size_t, SurfacePoint> best{0, {p, {0.0, 1.0}, std::numeric_limits<Real>::infinity()}};
    for (std::size_t k = 0; k < bodies_.size(); ++k) {
        const SurfacePoint s = bodies_[k]->nearest(p);
        if (s.distance < best.second.distance) best = {k, s};
    }
    return best;
}

Vec2 Walls::velocity(Vec2 p) const { return bodies_.empty() ? Vec2{} : bodies_[nearest(p).first]->velocity(p); }

Vec2 Walls::acceleration(Vec2 p) const {
    return bodies_.empty() ? Vec2{} : bodies_[nearest(p).first]->acceleration(p);
}

Vec2 Walls::surfaceVelocity(Vec2 p) const {
    if (bodies_.empty()) return {};
    const auto [k, s] = nearest(p);
    return bodies_[k]->velocity(s.point);
}

Vec2 Walls::surfaceAcceleration(Vec2 p) const {
    if (bodies_.empty()) return {};
    const auto [k, s] = nearest(p);
    return bodies_[k]->acceleration(s.point);
}

Real Walls::traceVertical(Vec2 p, Real dir, Real limit, Real tol) const {
    const bool fluid = signedDistance(p) > 0;
    Vec2 q = p;
    for (int it = 0; it < 100000; ++it) {
        const Real d = signedDistance(q);
        if ((d > 0) != fluid) return q.y;
        const Real step = std::max(std::fabs(d), tol);
        q.y += dir * step;
        if (dir * (q.y - limit) >= 0) return limit;
    }
    return q.y;
}

std::pair<Real, Real> Walls::openInterval(Vec2 p, Real tol) const {
    return {traceVertical(p, -1.0, domain_.ylo, tol), traceVertical(p, 1.0, domain_.yhi, tol)};
}

std::vector<std::pair<Real, Real>> Walls::openIntervals(Real x, Real tol) const {
    std::vector<std::pair<Real, Real>> out;
    Real y = domain_.ylo;
    while (y < domain_.yhi) {
        const bool fluid = signedDistance({x, y}) > 0;
        const Real next = traceVertical({x, y}, 1.0, domain_.yhi, tol);
        if (fluid && next > y) out.emplace_back(y, next);
        y = next > y ? next : y + tol;
    }
    return out;
}

Real Walls::openHeight(Real x, Real tol) const {
    Real total = 0;
    for (const auto& [a, b] : openIntervals(x, tol)) total += b - a;
    return total;
}

}  // namespace rbcsph::geometry
