#include "scenario/walls.hpp"

#include <algorithm>
#include <cmath>
#include <cstdio>

#include "core/error.hpp"
#include "core/point_file.hpp"
#include "geometry/shapes.hpp"

namespace rbcsph::scenario {

namespace {
std::string num(Real v) {
    char b[32];
    std::snprintf(b, sizeof b, "%.6g", v);
    return b;
}

/// A required name among `allowed`.
std::string requiredName(io::Config& cfg, const std::string& key, const std::vector<std::string>& allowed) {
    if (!cfg.has(key)) {
        std::string list;
        for (const auto& a : allowed) list += (list.empty() ? "\"" : ", \"") + a + "\"";
        cfg.fail(key, "missing; expected one of " + list);
    }
    return cfg.string(key, "", allowed);
}
}  // namespace

WallsSpec readWallKeys(io::Config& cfg, Real length, Real width, bool periodic) {
    using io::Bounds;
    WallsSpec w;
    const std::size_t n = cfg.tableCount("wall");
    for (std::size_t k = 0; k < n; ++k) {
        WallSpec b;
        b.key = "wall[" + std::to_string(k) + "]";
        const auto key = [&](const char* name) { return b.key + "." + name; };
        b.shape = requiredName(cfg, key("shape"), {"plate", "circle", "stenosis", "polygon"});
        if (b.shape == "plate") {
            b.y = cfg.requiredReal(key("y"));
            b.solid = requiredName(cfg, key("solid"), {"below", "above"});
            b.velocity = cfg.real(key("velocity"), 0.0);
        } else if (b.shape == "circle") {
            b.centre = cfg.requiredVec2(key("centre"));
            b.radius = cfg.requiredReal(key("radius"), Bounds::positive());
            b.solid = requiredName(cfg, key("solid"), {"inside", "outside"});
            b.angularVelocity = cfg.real(key("angular_velocity"), 0.0);
        } else if (b.shape == "stenosis") {
            b.centreX = cfg.real(key("centre_x"), 0.5 * length, Bounds::closed(0.0, length));
            b.length = cfg.requiredReal(key("length"), Bounds::positive());
            b.severity = cfg.requiredReal(key("severity"), Bounds::closed(0.0, 0.9));
        } else {
            b.file = cfg.requiredPath(key("file"));
            b.solid = requiredName(cfg, key("solid"), {"inside", "outside"});
            try {
                b.outline = readPointFile(b.file, HeaderLine::Allowed, "outline file");
            } catch (const UserError& e) {
                cfg.fail(key("file"), e.what());
            }
            if (const auto problem = geometry::polygonProblem(b.outline)) cfg.fail(key("file"), "the outline " + *problem);
            if (periodic)
                if (const auto problem = geometry::polygonSeamProblem(b.outline, 0.0, length))
                    cfg.fail(key("file"), "the outline: " + *problem);
        }
        w.bodies.push_back(std::move(b));
    }
    (void)width;
    w.layout = geometry::wallLayoutFromName(cfg.string("walls.layout", "fitted", {"fitted", "lattice"}));
    w.relaxIterations = static_cast<int>(cfg.integer("walls.relax_iterations", w.relaxIterations, 0, 100000));
    return w;
}

std::shared_ptr<const geometry::Walls> makeWalls(const WallsSpec& w, Real length, Real width, bool periodic) {
    const Real period = periodic ? length : 0.0;
    std::vector<std::unique_ptr<geometry::Body>> bodies;
    for (const WallSpec& b : w.bodies) {
        if (b.shape == "plate") bodies.push_back(std::make_unique<geometry::Plate>(b.y, b.solid == "below", b.velocity));
        else if (b.shape == "circle")
            bodies.push_back(
                std::make_unique<geometry::Circle>(b.centre, b.radius, b.solid == "inside", b.angularVelocity, period));
        else if (b.shape == "stenosis")
            bodies.push_back(std::make_unique<geometry::Stenosis>(width, b.centreX, b.length, b.severity, period));
        else bodies.push_back(std::make_unique<geometry::Polygon>(b.outline, b.solid == "inside", period, 0.0));
    }
    return std::make_shared<const geometry::Walls>(Box{0.0, length, 0.0, width, periodic}, std::move(bodies));
}

void checkWalls(const io::Config& cfg, const WallsSpec& w, const geometry::Walls& walls, Real dx, Real support) {
    const Box& dom = walls.domain();
    const Real L = dom.lx(), W = dom.ly();
    const std::string box = "[0, " + num(L) + "] x [0, " + num(W) + "] m";
    for (const WallSpec& b : w.bodies) {
        const auto key = [&](const char* name) { return b.key + "." + name; };
        if (b.shape == "plate" && (b.y < 0 || b.y > W))
            cfg.fail(key("y"), "expected a plate inside the box, 0 <= y <= domain.width = " + num(W) + " m");
        if (b.shape == "circle") {
            const bool outY = b.centre.y - b.radius < 0 || b.centre.y + b.radius > W;
            const bool outX = b.centre.x - b.radius < 0 || b.centre.x + b.radius > L;
            if (outY || (!dom.periodic && outX))
                cfg.fail(key("radius"), "the circle of centre (" + num(b.centre.x) + ", " + num(b.centre.y) +
                                            ") m leaves the box " + box);
            if (dom.periodic && 2 * b.radius + 2 * support > L)
                cfg.fail(key("radius"), "the circle nearly meets its own periodic image: expected 2 radius + 2 kernel "
                                        "supports <= domain.length = " + num(L) + " m");
        }
        if (b.shape == "polygon")
            for (std::size_t k = 0; k < b.outline.size(); ++k) {
                const Vec2 v = b.outline[k];
                if (v.y < 0 || v.y > W || (!dom.periodic && (v.x < 0 || v.x > L)))
                    cfg.fail(key("file"), "vertex " + std::to_string(k + 1) + " at (" + num(v.x) + ", " + num(v.y) +
                                              ") m lies outside the box " + box);
            }
        if (b.shape == "stenosis" && dom.periodic && b.length > L)
            cfg.fail(key("length"), "expected at most the periodic domain.length = " + num(L) + " m");
    }
    // The fluid as the lattice will hold it.
    const auto sites = geometry::fluidSites(walls, dx, 0.0);
    if (sites.empty())
        cfg.fail("wall", "the walls leave no fluid in the box " + box + " (no site of the fluid's lattice outside them)");
    // Fluid next to an edge of the box must have a wall between it and the edge.
    const Real tol = 1e-6 * dx;
    for (const Vec2& s : sites) {
        const Vec2 edges[4] = {{s.x, 0.0}, {s.x, W}, {0.0, s.y}, {L, s.y}};
        const bool near[4] = {s.y < dx, s.y > W - dx, !dom.periodic && s.x < dx, !dom.periodic && s.x > L - dx};
        for (int e = 0; e < 4; ++e) {
            if (!near[e] || !(walls.signedDistance(edges[e]) > tol)) continue;
            const std::string where = "(" + num(edges[e].x) + ", " + num(edges[e].y) + ") m";
            if (e < 2)
                cfg.fail("wall", "fluid would reach the box edge y = " + num(edges[e].y) + " at " + where +
                                     " with no wall in between: bound the fluid along y with [[wall]] bodies");
            cfg.fail("domain.periodic", "a closed box, but fluid would reach its edge x = " + num(edges[e].x) + " at " +
                                            where + " with no wall in between: close it with [[wall]] bodies "
                                            "or make the domain periodic");
        }
    }
}

Real largestWallSpeed(const WallsSpec& w) {
    Real v = 0;
    for (const WallSpec& b : w.bodies) {
        if (b.shape == "plate") v = std::max(v, std::fabs(b.velocity));
        if (b.shape == "circle") v = std::max(v, std::fabs(b.angularVelocity) * b.radius);
    }
    return v;
}

std::optional<FlatChannel> flatChannel(const geometry::Walls& walls, Real dx) {
    const Box& dom = walls.domain();
    if (!dom.periodic || walls.size() == 0) return std::nullopt;
    const Real tol = 1e-6 * dx;
    // A point of the fluid to probe from: the first lattice site clearly in the fluid.
    const auto sites = geometry::fluidSites(walls, dx, 0.25 * dx);
    if (sites.empty()) return std::nullopt;
    const Real y = sites.front().y;
    std::optional<FlatChannel> f;
    constexpr int kProbes = 16;
    for (int k = 0; k < kProbes; ++k) {
        const Real x = dom.xlo + (k + 0.5) * dom.lx() / kProbes;
        if (!walls.isFluid({x, y})) return std::nullopt;
        const auto [a, b] = walls.openInterval({x, y}, 1e-3 * tol);
        if (!(a > dom.ylo - tol && b < dom.yhi + tol)) return std::nullopt;
        if (std::fabs(walls.openHeight(x, 1e-3 * tol) - (b - a)) > tol) return std::nullopt;  // fluid elsewhere too
        const Vec2 vb = walls.velocity({x, a - 0.5 * dx}), vt = walls.velocity({x, b + 0.5 * dx});
        if (vb.y != 0 || vt.y != 0) return std::nullopt;
        const FlatChannel here{a, b - a, vb.x, vt.x};
        if (!f) f = here;
        else if (std::fabs(here.y0 - f->y0) > tol || std::fabs(here.width - f->width) > tol ||
                 here.bottomVelocity != f->bottomVelocity || here.topVelocity != f->topVelocity)
            return std::nullopt;
    }
    // Snap to the lattice when the walls lie on its lines (the probe's accuracy is tol).
    const Real y0 = std::round(f->y0 / dx) * dx, y1 = std::round((f->y0 + f->width) / dx) * dx;
    if (std::fabs(y0 - f->y0) < tol && std::fabs(y1 - f->y0 - f->width) < tol) {
        f->y0 = y0;
        f->width = y1 - y0;
    }
    return f;
}

std::optional<Annulus> annulus(const WallsSpec& w) {
    if (w.bodies.size() != 2 || w.bodies[0].shape != "circle" || w.bodies[1].shape != "circle") return std::nullopt;
    const WallSpec* in = &w.bodies[0];
    const WallSpec* out = &w.bodies[1];
    if (in->solid != "inside") std::swap(in, out);
    if (in->solid != "inside" || out->solid != "outside" || !(in->centre == out->centre) || !(in->radius < out->radius))
        return std::nullopt;
    return Annulus{in->centre, in->radius, out->radius, in->angularVelocity, out->angularVelocity};
}

}  // namespace rbcsph::scenario
