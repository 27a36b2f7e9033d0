#pragma once
/// \file A solid body bounding the fluid: its surface as a signed distance, the nearest surface
/// point and normal, and the rigid motion of its material (docs/geometry.md).
///
/// Sign convention, everywhere in this module: the signed distance is NEGATIVE INSIDE THE SOLID
/// and positive in the fluid (m); the normal points from the solid into the fluid (it is the
/// gradient of the signed distance). The interface is what a 3D body would also offer (a
/// distance, a nearest point and normal, a surface velocity); only the vector type is 2D.
#include <string_view>

#include "core/types.hpp"

namespace rbcsph::geometry {

/// The surface point nearest to a query point.
struct SurfacePoint {
    Vec2 point;          ///< nearest point of the surface (m), in the query point's periodic image
    Vec2 normal;         ///< unit normal there, from the solid into the fluid
    Real distance = 0;   ///< signed distance of the query point: < 0 in the solid, > 0 in the fluid (m)
};

/// Axis-aligned extent of a body's surface (m); +-infinity along a direction it spans.
struct Extent {
    Vec2 lo, hi;
};

class Body {
public:
    virtual ~Body() = default;
    /// "plate", "circle", "stenosis", "polygon".
    virtual std::string_view shape() const noexcept = 0;
    /// The nearest surface point to p, its normal and p's signed distance.
    virtual SurfacePoint nearest(Vec2 p) const = 0;
    /// p's signed distance (m): < 0 in the solid.
    virtual Real signedDistance(Vec2 p) const { return nearest(p).distance; }
    /// Velocity of the body's material at p (m/s): its rigid motion (a plate sliding along
    /// itself, a circle spinning about its centre); a wall particle at p carries it.
    virtual Vec2 velocity(Vec2 p) const {
        (void)p;
        return {};
    }
    /// Acceleration of the body's material at p (m/s^2): 0 for a sliding plate, the centripetal
    /// -omega^2 (p - c) for a spinning circle (a_w of Adami 2012's wall pressure).
    virtual Vec2 acceleration(Vec2 p) const {
        (void)p;
        return {};
    }
    /// Where the surface lies.
    virtual Extent extent() const = 0;
};

}  // namespace rbcsph::geometry
