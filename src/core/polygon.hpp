#pragma once
/// \file Plane geometry of a closed polygon (the membrane ring, a wall's outline): inside test,
/// nearest point and distance, area centroid, principal axis of the area moments, and the checks
/// that a vertex list is a simple polygon (no repeated vertex, no crossing edges). Pure
/// functions; points in m.
#include <algorithm>
#include <cmath>
#include <limits>
#include <optional>
#include <span>
#include <utility>
#include <vector>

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

/// The point of segment ab nearest to p.
inline Vec2 nearestOnSegment(Vec2 p, Vec2 a, Vec2 b) noexcept {
    const Vec2 ab = b - a;
    const Real l2 = norm2(ab);
    const Real t = l2 > 0 ? std::clamp(dot(p - a, ab) / l2, 0.0, 1.0) : 0.0;
    return a + t * ab;
}

/// Distance from p to segment ab.
inline Real distanceToSegment(Vec2 p, Vec2 a, Vec2 b) noexcept { return norm(p - nearestOnSegment(p, a, b)); }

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

/// Proper crossing of segments ab and cd (each strictly on both sides of the other's line;
/// touching at an end point does not count).
inline bool segmentsCross(Vec2 a, Vec2 b, Vec2 c, Vec2 d) noexcept {
    const Real d1 = cross(b - a, c - a), d2 = cross(b - a, d - a);
    const Real d3 = cross(d - c, a - c), d4 = cross(d - c, b - c);
    return ((d1 > 0) != (d2 > 0)) && ((d3 > 0) != (d4 > 0)) && d1 != 0 && d2 != 0 && d3 != 0 && d4 != 0;
}

/// First pair (i, j), i < j, of non-adjacent edges of the closed polygon (edge k joins vertices
/// k and k+1 mod n) that cross, or nullopt. O(n^2): for outlines and the membrane's guard.
inline std::optional<std::pair<std::size_t, std::size_t>> firstCrossingEdges(std::span<const Vec2> poly) noexcept {
    const std::size_t n = poly.size();
    for (std::size_t i = 0; i < n; ++i)
        for (std::size_t j = i + 2; j < n; ++j) {
            if (i == 0 && j == n - 1) continue;  // adjacent through the closing edge
            if (segmentsCross(poly[i], poly[(i + 1) % n], poly[j], poly[(j + 1) % n])) return std::pair{i, j};
        }
    return std::nullopt;
}

/// First pair (i, j), i < j (smallest j, then i), of vertices at the same point, or nullopt.
inline std::optional<std::pair<std::size_t, std::size_t>> firstRepeatedVertex(std::span<const Vec2> poly) {
    std::vector<std::size_t> order(poly.size());
    for (std::size_t k = 0; k < order.size(); ++k) order[k] = k;
    std::sort(order.begin(), order.end(), [&](std::size_t a, std::size_t b) {
        return poly[a].x != poly[b].x ? poly[a].x < poly[b].x : (poly[a].y != poly[b].y ? poly[a].y < poly[b].y : a < b);
    });
    std::optional<std::pair<std::size_t, std::size_t>> best;
    for (std::size_t k = 1; k < order.size(); ++k) {
        if (!(poly[order[k]] == poly[order[k - 1]])) continue;
        const std::pair<std::size_t, std::size_t> p{order[k - 1], order[k]};
        if (!best || p.second < best->second || (p.second == best->second && p.first < best->first)) best = p;
    }
    return best;
}

}  // namespace rbcsph
