#pragma once
/// \file The walls of a vessel: its solid bodies (body.hpp, shapes.hpp) in one domain, and the
/// questions others ask of them: is this point fluid, how far is the nearest wall and where, how
/// fast does the wall move there, where is the fluid along a vertical line. Sign convention:
/// body.hpp (negative in the solid).
///
///   geometry::Walls walls(domain, std::move(bodies));
///   if (walls.signedDistance(p) > clearance) ...        // p is fluid, clear of every wall
///   const auto [body, s] = walls.nearest(p);            // s.point, s.normal, s.distance
#include <memory>
#include <utility>
#include <vector>

#include "core/box.hpp"
#include "geometry/body.hpp"

namespace rbcsph::geometry {

class Walls {
public:
    /// `domain`: where the fluid may be, [xlo, xhi) x [ylo, yhi], periodic along x or closed
    /// (its periodic flag); the bodies were built with its period. No bodies: everything is fluid.
    Walls(Box domain, std::vector<std::unique_ptr<Body>> bodies);

    const Box& domain() const noexcept { return domain_; }
    std::size_t size() const noexcept { return bodies_.size(); }
    const Body& body(std::size_t k) const { return *bodies_.at(k); }

    /// Signed distance to the nearest wall (m): the smallest over the bodies, < 0 inside a solid.
    /// Exact outside the solids (the distance to their union); inside, a lower bound of the depth
    /// where solids overlap. +infinity without bodies.
    Real signedDistance(Vec2 p) const;
    /// The body with the smallest signed distance at p and its nearest surface point.
    std::pair<std::size_t, SurfacePoint> nearest(Vec2 p) const;
    bool isFluid(Vec2 p) const { return signedDistance(p) > 0; }
    /// Velocity and acceleration of the nearest body's material at p.
    Vec2 velocity(Vec2 p) const;
    Vec2 acceleration(Vec2 p) const;
    /// Velocity and acceleration of the nearest body's surface at the surface point nearest p:
    /// what a wall particle at p carries (Adami 2012's extrapolation mirrors the fluid about the
    /// surface: a spinning circle's particles inside it move as its surface, at omega R, not as
    /// its material at their own radius, which would leave the fluid slipping by 2 omega depth).
    Vec2 surfaceVelocity(Vec2 p) const;
    Vec2 surfaceAcceleration(Vec2 p) const;

    /// The fluid interval [y0, y1] of the vertical line through p that holds p (p in the fluid):
    /// where the line meets a wall, or the domain's y bounds. `tol`: the accuracy (m).
    std::pair<Real, Real> openInterval(Vec2 p, Real tol) const;
    /// The length of fluid along the vertical line at x within the domain's y bounds (m): the
    /// gap of a channel, the sum of the gaps beside an obstacle.
    Real openHeight(Real x, Real tol) const;
    /// The fluid intervals [y0, y1] of the vertical line at x within the domain's y bounds,
    /// bottom to top.
    std::vector<std::pair<Real, Real>> openIntervals(Real x, Real tol) const;

private:
    /// From p along +y (dir = 1) or -y (-1), the first y where the sign of the signed distance
    /// changes, or `limit` if none before it (sphere tracing: each step is |signed distance|, a
    /// lower bound of the distance to the surface, at least tol).
    Real traceVertical(Vec2 p, Real dir, Real limit, Real tol) const;

    Box domain_;
    std::vector<std::unique_ptr<Body>> bodies_;
};

}  // namespace rbcsph::geometry
