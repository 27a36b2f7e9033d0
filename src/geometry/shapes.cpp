#include "geometry/shapes.hpp"

#include <algorithm>
#include <cmath>
#include <cstdio>
#include <limits>
#include <numbers>

#include "core/error.hpp"
#include "core/polygon.hpp"

namespace rbcsph::geometry {

namespace {
constexpr Real kInf = std::numeric_limits<Real>::infinity();
constexpr Real kPi = std::numbers::pi;

/// dx taken to its minimum image for a period P (0: not periodic).
Real minimumImage(Real dx, Real period) noexcept {
    return period > 0 ? dx - period * std::nearbyint(dx / period) : dx;
}

std::string formatLength(Real v) {
    char b[32];
    std::snprintf(b, sizeof b, "%.6g", v);
    return b;
}
}  // namespace

// --- plate ---------------------------------------------------------------------------------

SurfacePoint Plate::nearest(Vec2 p) const {
    return {{p.x, y0_}, {0.0, below_ ? 1.0 : -1.0}, signedDistance(p)};
}

Extent Plate::extent() const { return {{-kInf, y0_}, {kInf, y0_}}; }

// --- circle --------------------------------------------------------------------------------

Vec2 Circle::offset(Vec2 p) const noexcept { return {minimumImage(p.x - c_.x, period_), p.y - c_.y}; }

SurfacePoint Circle::nearest(Vec2 p) const {
    const Vec2 d = offset(p);
    const Real r = norm(d);
    const Vec2 u = r > 0 ? d / r : Vec2{1.0, 0.0};  // the centre: any direction is nearest
    const Vec2 centre = p - d;                      // the image of the centre nearest p
    return {centre + r_ * u, inside_ ? u : -u, inside_ ? r - r_ : r_ - r};
}

Real Circle::signedDistance(Vec2 p) const {
    const Real r = norm(offset(p));
    return inside_ ? r - r_ : r_ - r;
}

Vec2 Circle::velocity(Vec2 p) const { return omega_ * perp(offset(p)); }

Vec2 Circle::acceleration(Vec2 p) const { return -(omega_ * omega_) * offset(p); }

Extent Circle::extent() const { return {{c_.x - r_, c_.y - r_}, {c_.x + r_, c_.y + r_}}; }

// --- stenosis ------------------------------------------------------------------------------

Real Stenosis::bump(Real x) const noexcept {
    const Real u = minimumImage(x - cx_, period_);
    if (!(std::fabs(u) < 0.5 * len_)) return 0.0;
    return s_ * w_ / 2 * (1 + std::cos(2 * kPi * u / len_)) / 2;
}

Real Stenosis::bumpCurvature(Real x) const noexcept {
    const Real u = minimumImage(x - cx_, period_);
    if (!(std::fabs(u) < 0.5 * len_)) return 0.0;
    const Real k = 2 * kPi / len_;
    return -s_ * w_ / 4 * std::cos(k * u) * k * k;
}

Real Stenosis::bumpSlope(Real x) const noexcept {
    const Real u = minimumImage(x - cx_, period_);
    if (!(std::fabs(u) < 0.5 * len_)) return 0.0;
    return -s_ * w_ / 2 * std::sin(2 * kPi * u / len_) * kPi / len_;
}

SurfacePoint Stenosis::nearestLower(Vec2 p) const {
    // The foot t of the curve y = b(t) nearest p minimises D(t) = (t - x)^2 + (b(t) - y)^2; the
    // vertical distance |y - b(x)| bounds the distance, so |t - x| <= |y - b(x)|: sample that
    // window, then refine the best sample by golden-section search (b is smooth, C1 at the
    // bump's ends).
    const Real vertical = p.y - bump(p.x);
    const Real w = std::fabs(vertical);
    Real t = p.x;
    const Real uLo = minimumImage(p.x - cx_, period_) - w, uHi = uLo + 2 * w;
    // Flat (b = 0) over the whole window: the foot is straight below.
    bool flat = s_ == 0;
    if (!flat) {
        flat = true;
        const int images = period_ > 0 ? static_cast<int>(std::ceil(w / period_)) + 1 : 0;
        for (int k = -images; k <= images; ++k)
            if (uHi > -0.5 * len_ + k * period_ && uLo < 0.5 * len_ + k * period_) flat = false;
    }
    if (w > 0 && !flat) {
        auto D = [&](Real u) {
            const Real dy = bump(u) - p.y;
            return (u - p.x) * (u - p.x) + dy * dy;
        };
        // D(t) need not be convex (a point near the walls' centre of curvature), so the two
        // best samples' neighbourhoods are both refined.
        constexpr int kSamples = 32;
        const Real step = 2 * w / kSamples;
        Real d[kSamples + 1];
        for (int k = 0; k <= kSamples; ++k) d[k] = D(p.x - w + k * step);
        int first = 0;
        for (int k = 1; k <= kSamples; ++k)
            if (d[k] < d[first]) first = k;
        int second = first == 0 ? 1 : 0;
        for (int k = 0; k <= kSamples; ++k)
            if (k != first && std::abs(k - first) > 1 && d[k] < d[second]) second = k;
        // Newton on D'(t) = 2 (t - x) + 2 (b - y) b' = 0 from each candidate, kept inside its
        // bracket (a step leaving it, or D'' <= 0, bisects instead).
        Real bestD = kInf;
        for (const int c0 : {first, second}) {
            Real a = p.x - w + std::max(0, c0 - 1) * step, b = p.x - w + std::min(kSamples, c0 + 1) * step;
            Real u = p.x - w + c0 * step;
            for (int it = 0; it < 40; ++it) {
                const Real bu = bump(u), b1 = bumpSlope(u), b2 = bumpCurvature(u);
                const Real g = (u - p.x) + (bu - p.y) * b1;        // D'/2
                const Real h2 = 1 + b1 * b1 + (bu - p.y) * b2;     // D''/2
                if (g > 0) b = u; else a = u;
                Real next = h2 > 0 ? u - g / h2 : 0.5 * (a + b);
                if (!(next > a && next < b)) next = 0.5 * (a + b);
                const bool done = std::fabs(next - u) <= 1e-13 * (std::fabs(p.x) + w);
                u = next;
                if (done) break;
            }
            Real cand = u, dc = D(u);
            if (d[c0] < dc) { cand = p.x - w + c0 * step; dc = d[c0]; }
            if (dc < bestD) { bestD = dc; t = cand; }
        }
    }
    const Vec2 foot{t, bump(t)};
    const Real slope = bumpSlope(t);
    const Vec2 n = Vec2{-slope, 1.0} / std::sqrt(1 + slope * slope);
    const Real dist = norm(p - foot);
    return {foot, n, vertical >= 0 ? dist : -dist};
}

SurfacePoint Stenosis::nearest(Vec2 p) const {
    const SurfacePoint lo = nearestLower(p);
    // The upper wall y = width - b(x), solid above, is the lower one mirrored about y = width/2.
    SurfacePoint up = nearestLower({p.x, w_ - p.y});
    up.point.y = w_ - up.point.y;
    up.normal.y = -up.normal.y;
    return lo.distance <= up.distance ? lo : up;
}

Real Stenosis::signedDistance(Vec2 p) const { return nearest(p).distance; }

Extent Stenosis::extent() const { return {{-kInf, 0.0}, {kInf, w_}}; }

// --- polygon -------------------------------------------------------------------------------

Polygon::Polygon(std::vector<Vec2> vertices, bool solidInside, Real period, Real xlo)
    : v_(std::move(vertices)), inside_(solidInside), period_(period), xlo_(xlo) {
    RBCSPH_CHECK_GE(v_.size(), std::size_t{3});
    Real twiceA = 0;
    for (std::size_t k = 0; k < v_.size(); ++k) twiceA += cross(v_[k], v_[(k + 1) % v_.size()]);
    if (twiceA < 0) std::reverse(v_.begin(), v_.end());
    open_.assign(v_.size(), 0);
    if (period_ > 0)
        for (std::size_t k = 0; k < v_.size(); ++k) {
            const Vec2 a = v_[k], b = v_[(k + 1) % v_.size()];
            for (const Real seam : {xlo_, xlo_ + period_})
                if (a.x == seam && b.x == seam) open_[k] = 1;
        }
}

SurfacePoint Polygon::nearest(Vec2 p) const {
    const std::size_t n = v_.size();
    Real best = kInf;
    Vec2 foot = p;
    std::size_t edge = 0;
    const int images = period_ > 0 ? 1 : 0;
    for (int k = -images; k <= images; ++k) {
        const Vec2 q{p.x - k * period_, p.y};  // p against the image shifted by k periods
        for (std::size_t e = 0; e < n; ++e) {
            if (open_[e]) continue;
            const Vec2 f = nearestOnSegment(q, v_[e], v_[(e + 1) % n]);
            const Real d = norm(q - f);
            if (d < best) {
                best = d;
                foot = {f.x + k * period_, f.y};
                edge = e;
            }
        }
    }
    const Vec2 pw{period_ > 0 ? p.x - period_ * std::floor((p.x - xlo_) / period_) : p.x, p.y};
    const bool solid = insidePolygon(v_, pw) == inside_;
    const Real sd = solid ? -best : best;
    Vec2 normal;
    if (best > 1e-12 * (std::fabs(p.x) + std::fabs(p.y) + 1e-300)) {
        normal = (p - foot) / best;
        if (solid) normal = -normal;
    } else {
        const Vec2 t = v_[(edge + 1) % n] - v_[edge];
        const Vec2 left = perp(t) / norm(t);  // into the polygon (counter-clockwise)
        normal = inside_ ? -left : left;
    }
    return {foot, normal, sd};
}

Extent Polygon::extent() const {
    Extent e{{kInf, kInf}, {-kInf, -kInf}};
    for (const Vec2& v : v_) {
        e.lo = {std::min(e.lo.x, v.x), std::min(e.lo.y, v.y)};
        e.hi = {std::max(e.hi.x, v.x), std::max(e.hi.y, v.y)};
    }
    return e;
}

std::optional<std::string> polygonProblem(std::span<const Vec2> v) {
    if (v.size() < 3) return "has " + std::to_string(v.size()) + " vertices: a polygon needs at least 3";
    if (const auto rep = firstRepeatedVertex(v))
        return "vertices " + std::to_string(rep->first + 1) + " and " + std::to_string(rep->second + 1) +
               " (data lines) are the same point: expected distinct vertices";
    if (const auto c = firstCrossingEdges(v)) {
        const std::size_t n = v.size();
        return "edge " + std::to_string(c->first + 1) + "-" + std::to_string((c->first + 1) % n + 1) + " crosses edge " +
               std::to_string(c->second + 1) + "-" + std::to_string((c->second + 1) % n + 1) +
               " (vertex numbers): the outline crosses itself";
    }
    Real twiceA = 0, len = 0;
    for (std::size_t k = 0; k < v.size(); ++k) {
        twiceA += cross(v[k], v[(k + 1) % v.size()]);
        len += norm(v[(k + 1) % v.size()] - v[k]);
    }
    if (!(std::fabs(twiceA) / 2 > 1e-6 * len * len)) return "encloses no area: expected the vertices of a closed outline in order";
    return std::nullopt;
}

std::optional<std::string> polygonSeamProblem(std::span<const Vec2> v, Real xlo, Real period) {
    const Real xhi = xlo + period;
    for (std::size_t k = 0; k < v.size(); ++k)
        if (v[k].x < xlo || v[k].x > xhi)
            return "vertex " + std::to_string(k + 1) + " at x = " + formatLength(v[k].x) +
                   " m lies outside the periodic domain [" + formatLength(xlo) + ", " + formatLength(xhi) + "] m";
    // The y-intervals covered by edges on each seam, merged.
    auto seam = [&](Real x) {
        std::vector<std::pair<Real, Real>> iv;
        for (std::size_t k = 0; k < v.size(); ++k) {
            const Vec2 a = v[k], b = v[(k + 1) % v.size()];
            if (a.x == x && b.x == x) iv.emplace_back(std::min(a.y, b.y), std::max(a.y, b.y));
        }
        std::sort(iv.begin(), iv.end());
        std::vector<std::pair<Real, Real>> merged;
        for (const auto& i : iv)
            if (!merged.empty() && i.first <= merged.back().second) merged.back().second = std::max(merged.back().second, i.second);
            else merged.push_back(i);
        return merged;
    };
    const auto lo = seam(xlo), hi = seam(xhi);
    auto describe = [](const std::vector<std::pair<Real, Real>>& iv) {
        if (iv.empty()) return std::string("none");
        std::string s;
        for (const auto& i : iv) s += (s.empty() ? "" : ", ") + std::string("[") + formatLength(i.first) + ", " + formatLength(i.second) + "]";
        return s;
    };
    bool same = lo.size() == hi.size();
    for (std::size_t k = 0; same && k < lo.size(); ++k) same = lo[k] == hi[k];
    if (!same)
        return "its edges on the seam x = " + formatLength(xlo) + " (y in " + describe(lo) + ") do not match those on x = " +
               formatLength(xhi) + " (y in " + describe(hi) + "): a periodic outline must continue into the next period";
    return std::nullopt;
}

}  // namespace rbcsph::geometry
