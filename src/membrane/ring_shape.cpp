#include "membrane/ring_shape.hpp"

#include <algorithm>
#include <cmath>
#include <fstream>
#include <limits>
#include <numbers>
#include <random>
#include <sstream>
#include <string>

#include "core/error.hpp"
#include "core/point_file.hpp"
#include "core/polygon.hpp"
#include "membrane/ring_energy.hpp"

namespace rbcsph::membrane {

std::vector<Vec2> makeCircle(int n, Real radius, Vec2 centre) {
    RBCSPH_CHECK_GE(n, 3);
    RBCSPH_CHECK_GT(radius, 0.0);
    std::vector<Vec2> ring(static_cast<std::size_t>(n));
    const Real dphi = 2 * std::numbers::pi / static_cast<Real>(n);
    for (int i = 0; i < n; ++i) {
        const Real phi = dphi * static_cast<Real>(i);
        ring[static_cast<std::size_t>(i)] = centre + radius * Vec2{std::cos(phi), std::sin(phi)};
    }
    return ring;
}

void perturbMode(std::span<Vec2> ring, int mode, Real amplitude, Vec2 centre) {
    for (Vec2& r : ring) {
        const Vec2 d = r - centre;
        const Real phi = std::atan2(d.y, d.x);
        r = centre + (1 + amplitude * std::cos(static_cast<Real>(mode) * phi)) * d;
    }
}

void perturbRandom(std::span<Vec2> ring, Real amplitude, std::uint64_t seed) {
    std::mt19937_64 gen(seed);
    std::uniform_real_distribution<Real> u(-amplitude, amplitude);
    for (Vec2& r : ring) {
        r.x += u(gen);
        r.y += u(gen);
    }
}

std::vector<Vec2> makeEvansFungSection(int n) {
    RBCSPH_CHECK_GE(n, 3);
    using EF = EvansFung;
    std::vector<Vec2> ring(static_cast<std::size_t>(n));
    const Real dphi = 2 * std::numbers::pi / static_cast<Real>(n);
    for (int i = 0; i < n; ++i) {
        const Real phi = dphi * static_cast<Real>(i);
        const Real c = std::cos(phi);
        const Real c2 = c * c;
        ring[static_cast<std::size_t>(i)] = {
            EF::diameter / 2 * c,
            EF::diameter / 4 * std::sin(phi) * (EF::c0 + EF::c2 * c2 + EF::c4 * c2 * c2)};
    }
    return ring;
}

namespace {

struct Moments {
    Real area;     ///< signed (m^2)
    Vec2 centroid; ///< (m)
};

Moments areaMoments(std::span<const Vec2> ring) {
    const std::size_t n = ring.size();
    Real twiceA = 0;
    Vec2 c6;
    for (std::size_t i = 0; i < n; ++i) {
        const Vec2 a = ring[i];
        const Vec2 b = ring[(i + 1) % n];
        const Real w = cross(a, b);
        twiceA += w;
        c6 += w * (a + b);
    }
    return {twiceA / 2, c6 / (3 * twiceA)};
}

/// Extent along y of the intersection of the polygon with the vertical line x = u.
Real thicknessAt(std::span<const Vec2> p, Real u) {
    Real lo = std::numeric_limits<Real>::infinity();
    Real hi = -lo;
    const std::size_t n = p.size();
    for (std::size_t i = 0; i < n; ++i) {
        const Vec2 a = p[i];
        const Vec2 b = p[(i + 1) % n];
        const Real xmin = std::min(a.x, b.x);
        const Real xmax = std::max(a.x, b.x);
        if (u < xmin || u > xmax) continue;
        Real y;
        if (xmax == xmin) {
            lo = std::min({lo, a.y, b.y});
            hi = std::max({hi, a.y, b.y});
            continue;
        }
        y = a.y + (b.y - a.y) * (u - a.x) / (b.x - a.x);
        lo = std::min(lo, y);
        hi = std::max(hi, y);
    }
    return hi >= lo ? hi - lo : Real(0);
}

}  // namespace

std::vector<Vec2> alignShape(std::span<const Vec2> ring, bool majorAxisVertical, Vec2 centre) {
    return alignShape(ring, majorAxisVertical ? std::numbers::pi / 2 : Real(0), centre);
}

std::vector<Vec2> alignShape(std::span<const Vec2> ring, Real majorAxisAngle, Vec2 centre) {
    const ShapeMetrics m = measureShape(ring);
    const Real rot = majorAxisAngle - m.majorAxisAngle;
    const Real c = std::cos(rot);
    const Real s = std::sin(rot);
    std::vector<Vec2> out(ring.size());
    for (std::size_t i = 0; i < ring.size(); ++i) {
        const Vec2 d = ring[i] - m.centroid;
        out[i] = centre + Vec2{c * d.x - s * d.y, s * d.x + c * d.y};
    }
    return out;
}

ShapeMetrics measureShape(std::span<const Vec2> ring) {
    RBCSPH_CHECK_GE(ring.size(), std::size_t{3});
    const std::size_t n = ring.size();
    const Moments mom = areaMoments(ring);
    ShapeMetrics m;
    m.centroid = mom.centroid;
    m.majorAxisAngle = polygonMajorAxisAngle(ring, mom.centroid);
    const Real c = std::cos(m.majorAxisAngle);
    const Real s = std::sin(m.majorAxisAngle);
    std::vector<Vec2> q(n);  // (u, v): u along the major axis, v across it
    Real umin = std::numeric_limits<Real>::infinity();
    Real umax = -umin;
    for (std::size_t i = 0; i < n; ++i) {
        const Vec2 d = ring[i] - mom.centroid;
        q[i] = {c * d.x + s * d.y, -s * d.x + c * d.y};
        umin = std::min(umin, q[i].x);
        umax = std::max(umax, q[i].x);
    }
    m.length = umax - umin;
    for (const Vec2& v : q) {
        const Real t = thicknessAt(q, v.x);
        if (v.x < 0) m.rimThicknessA = std::max(m.rimThicknessA, t);
        if (v.x > 0) m.rimThicknessB = std::max(m.rimThicknessB, t);
    }
    m.rimThickness = std::max(m.rimThicknessA, m.rimThicknessB);
    m.centreThickness = thicknessAt(q, 0);
    m.area = std::abs(mom.area);
    m.perimeter = perimeter(ring);
    m.reducedArea = 4 * std::numbers::pi * m.area / (m.perimeter * m.perimeter);
    return m;
}

std::vector<Vec2> loadShape(const std::filesystem::path& file) {
    std::vector<Vec2> ring = readPointFile(file, HeaderLine::Always, "shape file");
    if (ring.size() < 3)
        throw UserError(file.string() + ": a ring needs at least 3 points, found " +
                        std::to_string(ring.size()));
    // Springs of zero length (bending angles undefined) and rings around no area (the area
    // penalty's A0, the fill of the inside) would only fail later, as NaN in the first step.
    for (std::size_t k = 0; k < ring.size(); ++k) {
        const std::size_t next = (k + 1) % ring.size();
        if (ring[k] == ring[next])
            throw UserError(file.string() + ": points " + std::to_string(k + 1) + " and " + std::to_string(next + 1) +
                            " (data lines) coincide: expected distinct neighbours around the ring");
    }
    const Real area = std::abs(signedArea(ring)), len = perimeter(ring);
    if (!(area > 1e-6 * len * len)) {
        std::ostringstream msg;
        msg.precision(4);
        msg << file.string() << ": the ring encloses no area (" << area << " m^2 for a perimeter of " << len
            << " m): expected the points of a closed membrane in ring order";
        throw UserError(msg.str());
    }
    return ring;
}

}  // namespace rbcsph::membrane

namespace rbcsph::membrane {

std::optional<std::pair<std::size_t, std::size_t>> firstSelfIntersection(std::span<const Vec2> ring) {
    return firstCrossingEdges(ring);
}

}  // namespace rbcsph::membrane
