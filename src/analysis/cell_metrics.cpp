#include "analysis/cell_metrics.hpp"

#include <algorithm>
#include <cmath>
#include <limits>

#include "core/force_term.hpp"
#include "core/polygon.hpp"

namespace rbcsph::analysis {

namespace {
/// x-coordinates where the closed polyline crosses the line y = a.
std::vector<Real> crossingsAt(const std::vector<Vec2>& ring, Real a) {
    std::vector<Real> xs;
    const std::size_t n = ring.size();
    for (std::size_t i = 0; i < n; ++i) {
        const Vec2 p = ring[i], q = ring[(i + 1) % n];
        if ((p.y > a) != (q.y > a)) xs.push_back(p.x + (a - p.y) * (q.x - p.x) / (q.y - p.y));
    }
    return xs;
}
}  // namespace

CellMetrics CellTracker::measure(const ParticleSet& ps, const Box& box, const std::vector<std::uint32_t>& indexOfId) {
    CellMetrics m;
    gatherRing(ps, box, indexOfId, firstId_, n_, ring_);
    const std::span<const Vec2> ring(ring_);
    m.centroid = polygonCentroid(ring);
    Real area2 = 0;
    for (std::size_t i = 0; i < n_; ++i) {
        area2 += cross(ring_[i], ring_[(i + 1) % n_]);
        m.perimeter += norm(ring_[(i + 1) % n_] - ring_[i]);
    }
    m.area = 0.5 * std::fabs(area2);

    // Principal axes of the enclosed area about its centroid (the shape's, not the membrane
    // particles': those crowd where the membrane is compressed).
    Vec2 vmean{};
    for (std::size_t k = 0; k < n_; ++k) vmean += ps.vel(indexOfId[static_cast<std::size_t>(firstId_) + k]);
    m.velocity = vmean / static_cast<Real>(n_);
    const Real theta = polygonMajorAxisAngle(ring, m.centroid);
    Vec2 e{std::cos(theta), std::sin(theta)};
    if (dot(e, axisDir_) < 0) e = -e;  // keep the sign continuous in time
    axisDir_ = e;
    const Vec2 f = perp(e);
    Real umin = std::numeric_limits<Real>::infinity(), umax = -umin, smin = umin, smax = -umin;
    for (const auto& p : ring_) {
        const Vec2 d = p - m.centroid;
        umin = std::min(umin, dot(d, e));
        umax = std::max(umax, dot(d, e));
        smin = std::min(smin, dot(d, f));
        smax = std::max(smax, dot(d, f));
    }
    m.length = umax - umin;
    m.width = smax - smin;
    // Angle of the (unsigned) axis in (-pi/2, pi/2].
    m.inclination = std::atan2(e.y, e.x);
    if (m.inclination <= -std::numbers::pi / 2) m.inclination += std::numbers::pi;
    if (m.inclination > std::numbers::pi / 2) m.inclination -= std::numbers::pi;
    m.deformationIndex = (m.length - m.width) / (m.length + m.width);
    const Vec2 d0 = ring_[0] - m.centroid;
    const Real a1 = 0.5 * m.length, a2 = 0.5 * m.width;
    m.taggedMaterialAngle = std::atan2(dot(d0, f) / a2, dot(d0, e) / a1);
    m.taggedPolarAngle = std::atan2(d0.y, d0.x);

    // Parachute measures along the flow direction +x, on the axis.
    const Real axisY = axisAt_ ? axisAt_(m.centroid) : axisY_;
    lastAxis_ = axisY;
    const auto xs = crossingsAt(ring_, axisY);
    Real xmin = std::numeric_limits<Real>::infinity(), xmax = -xmin;
    for (const auto& p : ring_) { xmin = std::min(xmin, p.x); xmax = std::max(xmax, p.x); }
    if (!xs.empty()) {
        m.rearDepth = *std::min_element(xs.begin(), xs.end()) - xmin;
        m.frontDepth = xmax - *std::max_element(xs.begin(), xs.end());
    }
    Real sym = 0;
    for (const auto& p : ring_) sym += distanceToPolygon(ring, {p.x, 2 * axisY - p.y});
    m.symmetryError = sym / static_cast<Real>(n_) / m.length;

    // Fluid on the wrong side, rotation rates of cytoplasm and membrane about the centroid.
    Real rmax2 = 0;  // no point farther from the centroid than this can be inside
    for (const auto& p : ring_) rmax2 = std::max(rmax2, norm2(p - m.centroid));
    Real lc = 0, ic = 0, lm = 0, im = 0;
    for (std::size_t i = 0; i < ps.size(); ++i) {
        const Phase ph = ps.phaseOf(i);
        if (ph == Phase::Wall) continue;
        const Vec2 r{box.wrapDx(ps.x[i] - m.centroid.x), ps.y[i] - m.centroid.y};
        if (ph == Phase::Plasma || ph == Phase::Cytoplasm) {
            if (ph == Phase::Plasma && norm2(r) > rmax2) continue;
            const bool in = insidePolygon(ring, m.centroid + r);
            if ((ph == Phase::Plasma && in) || (ph == Phase::Cytoplasm && !in)) ++m.wrongSide;
        }
        const Vec2 v = ps.vel(i) - m.velocity;
        if (ph == Phase::Cytoplasm) { lc += ps.mass[i] * cross(r, v); ic += ps.mass[i] * norm2(r); }
        if (ph == Phase::Membrane) { lm += ps.mass[i] * cross(r, v); im += ps.mass[i] * norm2(r); }
    }
    m.cytoplasmRotation = ic > 0 ? lc / ic : 0.0;
    m.membraneRotation = im > 0 ? lm / im : 0.0;
    return m;
}

}  // namespace rbcsph::analysis
