#pragma once
/// \file Plane geometry of a closed polygon (the membrane ring): inside test, distance, area
/// centroid, principal axis of the area moments. Pure functions; points in m.
#include <algorithm>
#include <cmath>
#include <limits>
#include <span>

#include "core/types.hpp"

namespace rbcsph {

/// Even-odd rule (ray casting along +x). Points exactly on an edge may go either way.
inline bool insidePolygon(std::span<const Vec2> poly, Vec2 p) noexcept {
    bool in = false;
    const std::size_t n = poly.size();
    for (std::size_t i = 0, j = n - 1; i < n; j = i++) {
        const Vec2 a = poly[i], b = poly[j];
        if ((a.y > p.y) != (b.y > p.y)) {
            const Real xc = a.x + (p.y - a.y) * (b.x - a.x) / (b.y - a.y);
            if (p.x < xc) in = !in;
        }
    }
    return in;
}

/// Distance from p to segment ab.
inline Real distanceToSegment(Vec2 p, Vec2 a, Vec2 b) noexcept {
    const Vec2 ab = b - a;
    const Real l2 = norm2(ab);
    const Real t = l2 > 0 ? std::clamp(dot(p - a, ab) / l2, 0.0, 1.0) : 0.0;
    return norm(p - (a + t * ab));
}

/// Distance from p to the closed polygon's boundary.
inline Real distanceToPolygon(std::span<const Vec2> poly, Vec2 p) noexcept {
    Real d = std::numeric_limits<Real>::infinity();
    const std::size_t n = poly.size();
    for (std::size_t i = 0; i < n; ++i) d = std::min(d, distanceToSegment(p, poly[i], poly[(i + 1) % n]));
    return d;
}

/// Area centroid of a simple polygon (m); falls back to the vertex mean for zero area.
inline Vec2 polygonCentroid(std::span<const Vec2> poly) noexcept {
    Real a = 0, cx = 0, cy = 0;
    const std::size_t n = poly.size();
    for (std::size_t i = 0; i < n; ++i) {
        const Vec2 p = poly[i], q = poly[(i + 1) % n];
        const Real c = cross(p, q);
        a += c;
        cx += (p.x + q.x) * c;
        cy += (p.y + q.y) * c;
    }
    if (a == 0) {
        Vec2 m{};
        for (const auto& p : poly) m += p;
        return m / static_cast<Real>(n);
    }
    return {cx / (3 * a), cy / (3 * a)};
}

/// Angle in (-pi/2, pi/2] of the major principal axis of the polygon's second moments of
/// area about `centroid` (its area centroid): a property of the shape alone, whatever the
/// spacing of its vertices along the boundary (moments of the vertices themselves would lean
/// towards where they are denser). For either orientation of the ring.
inline Real polygonMajorAxisAngle(std::span<const Vec2> poly, Vec2 centroid) noexcept {
    Real twiceA = 0, ixx = 0, iyy = 0, ixy = 0;
    const std::size_t n = poly.size();
    for (std::size_t i = 0; i < n; ++i) {
        twiceA += cross(poly[i], poly[(i + 1) % n]);
        const Vec2 a = poly[i] - centroid, b = poly[(i + 1) % n] - centroid;
        const Real w = cross(a, b);
        ixx += (a.x * a.x + a.x * b.x + b.x * b.x) * w;
        iyy += (a.y * a.y + a.y * b.y + b.y * b.y) * w;
        ixy += (a.x * b.y + 2 * a.x * a.y + 2 * b.x * b.y + b.x * a.y) * w;
    }
    // Divided by the signed area, so that the tensor is positive for either orientation.
    const Real area = twiceA / 2;
    ixx /= 12 * area;
    iyy /= 12 * area;
    ixy /= 24 * area;
    return Real(0.5) * std::atan2(2 * ixy, ixx - iyy);
}

}  // namespace rbcsph
