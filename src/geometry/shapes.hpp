#pragma once
/// \file The bodies of a vessel ([[wall]] tables, docs/cases.md): a plate, a circle, the
/// stenosis (both plates of a channel narrowed by a cosine bump) and a polygon (a user's
/// outline). Each takes the period of the domain along x (0: not periodic) and answers for the
/// periodic image of a query point nearest to it. Sign convention: body.hpp.
#include <optional>
#include <span>
#include <string>
#include <vector>

#include "geometry/body.hpp"

namespace rbcsph::geometry {

/// The line y = y0, solid below or above it, sliding along x at `speed` (m/s).
class Plate final : public Body {
public:
    Plate(Real y0, bool solidBelow, Real speed) noexcept : y0_(y0), below_(solidBelow), speed_(speed) {}
    std::string_view shape() const noexcept override { return "plate"; }
    SurfacePoint nearest(Vec2 p) const override;
    Real signedDistance(Vec2 p) const override { return below_ ? p.y - y0_ : y0_ - p.y; }
    Vec2 velocity(Vec2) const override { return {speed_, 0.0}; }
    Extent extent() const override;
    Real y() const noexcept { return y0_; }
    bool solidBelow() const noexcept { return below_; }
    Real speed() const noexcept { return speed_; }

private:
    Real y0_;
    bool below_;
    Real speed_;
};

/// The circle |p - centre| = radius, solid inside or outside it, spinning counter-clockwise
/// about its centre at `angularVelocity` (rad/s).
class Circle final : public Body {
public:
    Circle(Vec2 centre, Real radius, bool solidInside, Real angularVelocity, Real period) noexcept
        : c_(centre), r_(radius), inside_(solidInside), omega_(angularVelocity), period_(period) {}
    std::string_view shape() const noexcept override { return "circle"; }
    SurfacePoint nearest(Vec2 p) const override;
    Real signedDistance(Vec2 p) const override;
    /// omega x (p - centre).
    Vec2 velocity(Vec2 p) const override;
    /// -omega^2 (p - centre).
    Vec2 acceleration(Vec2 p) const override;
    Extent extent() const override;
    Vec2 centre() const noexcept { return c_; }
    Real radius() const noexcept { return r_; }
    bool solidInside() const noexcept { return inside_; }
    Real angularVelocity() const noexcept { return omega_; }

private:
    Vec2 offset(Vec2 p) const noexcept;  ///< p - centre, minimum image along x
    Vec2 c_;
    Real r_;
    bool inside_;
    Real omega_;
    Real period_;
};

/// Both plates of a channel 0 <= y <= width, each moved inward by the cosine bump
///   b(x) = severity * width / 2 * (1 + cos(2 pi u / length)) / 2  for |u| < length / 2, else 0,
/// u = x - centreX (minimum image when periodic): the lower wall is y = b(x) (solid below), the
/// upper y = width - b(x) (solid above); the gap at the throat is width (1 - severity).
class Stenosis final : public Body {
public:
    Stenosis(Real width, Real centreX, Real length, Real severity, Real period) noexcept
        : w_(width), cx_(centreX), len_(length), s_(severity), period_(period) {}
    std::string_view shape() const noexcept override { return "stenosis"; }
    SurfacePoint nearest(Vec2 p) const override;
    Real signedDistance(Vec2 p) const override;
    Extent extent() const override;
    /// b(x), db/dx and d2b/dx2.
    Real bump(Real x) const noexcept;
    Real bumpSlope(Real x) const noexcept;
    Real bumpCurvature(Real x) const noexcept;
    /// The gap between the walls at x: width - 2 b(x) (m).
    Real gap(Real x) const noexcept { return w_ - 2 * bump(x); }
    Real centreX() const noexcept { return cx_; }
    Real length() const noexcept { return len_; }
    Real severity() const noexcept { return s_; }

private:
    /// The nearest point of the lower wall's curve y = b(x) to p (upper: mirror).
    SurfacePoint nearestLower(Vec2 p) const;
    Real w_, cx_, len_, s_, period_;
};

/// A closed polygon (the vertices in order, the last joined to the first), solid inside or
/// outside it. In a periodic domain [xlo, xhi) the vertices must lie in xlo <= x <= xhi; edges
/// that lie on the seams x = xlo and x = xhi are open (the outline continues in the next
/// period), so a vessel can be given over one period.
class Polygon final : public Body {
public:
    /// `vertices`: a simple polygon (polygonProblem() is empty). period > 0: periodic domain
    /// [xlo, xlo + period).
    Polygon(std::vector<Vec2> vertices, bool solidInside, Real period, Real xlo);
    std::string_view shape() const noexcept override { return "polygon"; }
    SurfacePoint nearest(Vec2 p) const override;
    Extent extent() const override;
    const std::vector<Vec2>& vertices() const noexcept { return v_; }
    bool solidInside() const noexcept { return inside_; }

private:
    std::vector<Vec2> v_;      ///< counter-clockwise
    std::vector<char> open_;   ///< edge k (v_k -> v_k+1) lies on a periodic seam
    bool inside_;
    Real period_, xlo_;
};

/// What makes `vertices` unusable as an outline, or nullopt: fewer than 3 vertices, a repeated
/// vertex, crossing edges, no area.
std::optional<std::string> polygonProblem(std::span<const Vec2> vertices);

/// For a periodic domain [xlo, xlo + period): what is wrong with how the outline meets the
/// seams, or nullopt: a vertex outside [xlo, xhi], or edges on x = xlo that do not match those
/// on x = xhi (the outline would not continue into the next period).
std::optional<std::string> polygonSeamProblem(std::span<const Vec2> vertices, Real xlo, Real period);

}  // namespace rbcsph::geometry
