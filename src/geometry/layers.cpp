#include "geometry/layers.hpp"

#include <algorithm>
#include <array>
#include <cmath>
#include <cstdint>
#include <functional>
#include <unordered_map>

#include "core/error.hpp"

namespace rbcsph::geometry {

WallLayout wallLayoutFromName(const std::string& name) {
    if (name == "fitted") return WallLayout::Fitted;
    if (name == "lattice") return WallLayout::Lattice;
    throw InternalError("unknown wall layout '" + name + "'");
}

const char* wallLayoutName(WallLayout layout) noexcept {
    return layout == WallLayout::Fitted ? "fitted" : "lattice";
}

namespace {

/// Nodes (x0 + i g, y0 + j g), i < nx, j < ny; periodic along x with nx g = period.
struct Grid {
    Real x0 = 0, y0 = 0, g = 0;
    int nx = 0, ny = 0;
    Real period = 0;  ///< 0: not periodic
    Vec2 node(int i, int j) const noexcept { return {x0 + i * g, y0 + j * g}; }
    std::size_t index(int i, int j) const noexcept {
        return static_cast<std::size_t>(j) * static_cast<std::size_t>(nx) + static_cast<std::size_t>(i % nx);
    }
};

/// A level-set curve as traced: its points in order (unwrapped along x), and whether it closes.
struct Chain {
    std::vector<Vec2> points;
    bool closed = false;
};

/// The curves {sd = level} by marching squares over the grid's signed distances `sd`. Crossings
/// are numbered by grid edge: 2 (j nx + i) for the edge from node (i, j) to (i+1, j), + 1 for
/// the edge to (i, j+1); each cell joins its crossings in pairs (saddles by the centre value),
/// and the curves are walked from those joins.
std::vector<Chain> traceLevel(const Grid& G, const std::vector<Real>& sd, Real level) {
    const auto nEdges = static_cast<std::size_t>(2) * static_cast<std::size_t>(G.nx) * static_cast<std::size_t>(G.ny);
    std::vector<std::array<std::int64_t, 2>> adj(nEdges, {-1, -1});
    auto v = [&](int i, int j) { return sd[G.index(i, j)] - level; };
    auto H = [&](int i, int j) { return static_cast<std::int64_t>(2 * G.index(i, j)); };
    auto V = [&](int i, int j) { return static_cast<std::int64_t>(2 * G.index(i, j) + 1); };
    auto link = [&](std::int64_t a, std::int64_t b) {
        auto put = [&](std::int64_t from, std::int64_t to) {
            auto& s = adj[static_cast<std::size_t>(from)];
            (s[0] < 0 ? s[0] : s[1]) = to;
        };
        put(a, b);
        put(b, a);
    };
    const int cellsX = G.period > 0 ? G.nx : G.nx - 1;
    for (int j = 0; j + 1 < G.ny; ++j)
        for (int i = 0; i < cellsX; ++i) {
            const Real a = v(i, j), b = v(i + 1, j), c = v(i + 1, j + 1), d = v(i, j + 1);
            const bool ia = a < 0, ib = b < 0, ic = c < 0, id = d < 0;
            const std::int64_t bottom = H(i, j), right = V(i + 1, j), top = H(i, j + 1), left = V(i, j);
            std::int64_t e[4];
            int n = 0;
            if (ia != ib) e[n++] = bottom;
            if (ib != ic) e[n++] = right;
            if (ic != id) e[n++] = top;
            if (id != ia) e[n++] = left;
            if (n == 2) {
                link(e[0], e[1]);
            } else if (n == 4) {
                const bool centre = (a + b + c + d) / 4 < 0;
                if (centre == ia) {  // a and c joined through the centre: cut off b and d
                    link(bottom, right);
                    link(top, left);
                } else {  // cut off a and c
                    link(left, bottom);
                    link(right, top);
                }
            }
        }
    // The crossing on an edge, by linear interpolation.
    auto point = [&](std::int64_t id) {
        const auto k = static_cast<std::size_t>(id / 2);
        const int i = static_cast<int>(k % static_cast<std::size_t>(G.nx)), j = static_cast<int>(k / static_cast<std::size_t>(G.nx));
        const bool vertical = id % 2 == 1;
        const Real va = v(i, j), vb = vertical ? v(i, j + 1) : v(i + 1, j);
        const Real t = va / (va - vb);
        const Vec2 p = G.node(i, j);
        return vertical ? Vec2{p.x, p.y + t * G.g} : Vec2{p.x + t * G.g, p.y};
    };
    std::vector<char> visited(nEdges, 0);
    std::vector<Chain> chains;
    auto walk = [&](std::int64_t start) {
        Chain ch;
        std::int64_t prev = -1, cur = start;
        for (;;) {
            visited[static_cast<std::size_t>(cur)] = 1;
            ch.points.push_back(point(cur));
            const auto& s = adj[static_cast<std::size_t>(cur)];
            const std::int64_t next = s[0] != prev ? s[0] : s[1];
            if (next < 0) break;
            if (visited[static_cast<std::size_t>(next)]) {
                ch.closed = next == start && ch.points.size() > 2;
                break;
            }
            prev = cur;
            cur = next;
        }
        chains.push_back(std::move(ch));
    };
    // Open curves (ending at the grid's edge) first, from an end; then the closed ones.
    for (std::size_t k = 0; k < nEdges; ++k)
        if (!visited[k] && adj[k][0] >= 0 && adj[k][1] < 0) walk(static_cast<std::int64_t>(k));
    for (std::size_t k = 0; k < nEdges; ++k)
        if (!visited[k] && adj[k][0] >= 0) walk(static_cast<std::int64_t>(k));
    // Unwrap along x (periodic): consecutive points are less than half a period apart.
    if (G.period > 0)
        for (auto& ch : chains)
            for (std::size_t k = 1; k < ch.points.size(); ++k) {
                const Real dxk = ch.points[k].x - ch.points[k - 1].x;
                ch.points[k].x -= G.period * std::nearbyint(dxk / G.period);
            }
    return chains;
}

/// Points every ~dx along a chain (closed: n = round(length / dx) at equal spacing; a chain that
/// wraps around the periodic x starts where x = xlo + dx/2, as the lattice's columns do; open:
/// the middles of n equal pieces). Returns the points and the spacing.
std::pair<std::vector<Vec2>, Real> resample(const Chain& ch, Real dx, Real period, Real xlo) {
    const auto& p = ch.points;
    std::vector<Vec2> pts = p;
    if (ch.closed) {  // the closing point, continued from the last one
        Vec2 close = p.front();
        if (period > 0) {
            const Real d = p.front().x - p.back().x;
            close.x = p.back().x + d - period * std::nearbyint(d / period);
        }
        pts.push_back(close);
    }
    std::vector<Real> s(pts.size(), 0.0);
    for (std::size_t k = 1; k < pts.size(); ++k) s[k] = s[k - 1] + norm(pts[k] - pts[k - 1]);
    const Real total = s.back();
    std::vector<Vec2> out;
    if (!(total > 0)) return {out, 0.0};
    auto at = [&](Real t) {
        const auto it = std::upper_bound(s.begin(), s.end(), t);
        const std::size_t k = std::clamp<std::size_t>(static_cast<std::size_t>(it - s.begin()), 1, s.size() - 1);
        const Real seg = s[k] - s[k - 1];
        const Real f = seg > 0 ? (t - s[k - 1]) / seg : 0.0;
        return pts[k - 1] + f * (pts[k] - pts[k - 1]);
    };
    const long n = std::max(1L, std::lround(total / dx));
    const Real step = total / static_cast<Real>(n);
    Real start = ch.closed ? 0.0 : 0.5 * step;
    if (ch.closed && period > 0 && std::fabs(pts.back().x - pts.front().x) > 0.5 * period) {
        // Wraps around x: start on the lattice's first column.
        const Real target = xlo + 0.5 * dx;
        for (std::size_t k = 1; k < pts.size(); ++k) {
            const Real a = pts[k - 1].x, b = pts[k].x, lo = std::min(a, b), hi = std::max(a, b);
            const Real img = target + period * std::ceil((lo - target) / period);  // first image >= lo
            if (a != b && img <= hi) {
                start = s[k - 1] + (img - a) / (b - a) * (s[k] - s[k - 1]);
                break;
            }
        }
    }
    for (long k = 0; k < n; ++k) out.push_back(at(std::fmod(start + static_cast<Real>(k) * step, total)));
    return {out, step};
}

}  // namespace

namespace {
/// The fitted layers: the level sets sd = levels[k] of the walls, traced on a grid of dx/2 over
/// `region` (the nodes offset from the lattice so that a plate on a lattice line falls between
/// them), sampled every ~dx and projected onto the exact level set; those inside `keep`.
struct SdGrid {
    Grid G;
    std::vector<Real> sd;
};

/// A distance field: the nearest surface point of the walls, or of one body.
using Field = std::function<SurfacePoint(Vec2)>;

SdGrid sdGrid(const Field& field, const Box& dom, const Box& region, Real dx) {
    Grid G;
    G.g = 0.5 * dx;
    if (dom.periodic) {
        G.period = dom.lx();
        G.nx = static_cast<int>(std::lround(G.period / G.g));
        G.g = G.period / G.nx;
        G.x0 = dom.xlo + 0.31 * G.g;
    } else {
        G.x0 = region.xlo + 0.31 * G.g;
        G.nx = static_cast<int>(std::ceil((region.xhi - G.x0) / G.g)) + 1;
    }
    G.y0 = region.ylo + 0.29 * G.g;
    G.ny = static_cast<int>(std::ceil((region.yhi - G.y0) / G.g)) + 1;
    std::vector<Real> sd(static_cast<std::size_t>(G.nx) * static_cast<std::size_t>(G.ny));
    for (int j = 0; j < G.ny; ++j)
        for (int i = 0; i < G.nx; ++i) sd[G.index(i, j)] = field(G.node(i, j)).distance;
    return {G, std::move(sd)};
}

/// The level sets field = levels[k] on the grid, sampled, projected; those inside `keep` for
/// which `accept` holds.
std::vector<Site> levelSetLayers(const Field& field, const Box& dom, const SdGrid& grid, Real dx,
                                 const std::vector<Real>& levels, const Box& keep,
                                 const std::function<bool(Vec2)>& accept = {}) {
    const Grid& G = grid.G;
    const std::vector<Real>& sd = grid.sd;
    std::vector<Site> out;
    for (const Real level : levels)
        for (const Chain& ch : traceLevel(G, sd, level)) {
            auto [pts, step] = resample(ch, dx, G.period, dom.xlo);
            for (Vec2 r : pts) {
                // Onto the exact level set (the normal is the signed distance's gradient).
                for (int it = 0; it < 3; ++it) {
                    const SurfacePoint s = field(r);
                    r = r - (s.distance - level) * s.normal;
                }
                if (dom.periodic) r.x = dom.wrapX(r.x);
                if (r.y < keep.ylo || r.y > keep.yhi || (!dom.periodic && (r.x < keep.xlo || r.x > keep.xhi))) continue;
                if (accept && !accept(r)) continue;
                out.push_back({r, step * dx});
            }
        }
    return out;
}
}  // namespace

namespace {
/// Particle packing (as SPHinXsys and PySPH relax particles laid in a body), where the fluid's
/// layers meet its lattice: the particles' concentration C_i = sum_j V_j W(r_ij) (V_j: the area
/// each stands for; walls count) is surveyed, and the fluid particles more than one spacing from
/// every wall and within a support of one whose C is more than 1 % off a square lattice's are
/// moved, `iterations` times, by -0.25 h^2 grad C_i (at most dx / 10 a time); then each fluid
/// particle's area is set so that the particles tile the fluid, V_i <- V_i C_lattice / C_i (two
/// passes). Rows and rings laid at the spacing stay as they are. Cubic spline of length h.
void relaxFluid(std::vector<Site>& fluid, const std::vector<Site>& walls, const Walls& geometry, Real dx, Real h,
                int iterations) {
    const Box& dom = geometry.domain();
    const Real support = 2 * h;
    const Real sigma = 10.0 / (7.0 * 3.141592653589793 * h * h);
    // dW/dr / r of the cubic spline (1/m^4).
    auto gradFactor = [&](Real r) {
        const Real q = r / h;
        if (q >= 2 || r <= 0) return 0.0;
        const Real dWdq = q < 1 ? sigma * (-3 * q + 2.25 * q * q) : -0.75 * sigma * (2 - q) * (2 - q);
        return dWdq / (h * r);
    };
    auto kernel = [&](Real r) {
        const Real q = r / h;
        return q >= 2 ? 0.0 : q < 1 ? sigma * (1 - 1.5 * q * q + 0.75 * q * q * q) : sigma * 0.25 * (2 - q) * (2 - q) * (2 - q);
    };
    // The concentration of a square lattice of spacing dx.
    Real latticeConc = 0;
    const int reach = static_cast<int>(std::ceil(support / dx));
    for (int a = -reach; a <= reach; ++a)
        for (int b = -reach; b <= reach; ++b) latticeConc += dx * dx * kernel(dx * std::hypot(Real(a), Real(b)));
    std::vector<char> movable(fluid.size());
    std::vector<Real> clear(fluid.size());  ///< a lower bound of each particle's distance to the walls
    for (std::size_t i = 0; i < fluid.size(); ++i) {
        clear[i] = geometry.signedDistance(fluid[i].r);
        movable[i] = clear[i] >= dx;
    }
    std::vector<Vec2> all(fluid.size() + walls.size());
    std::vector<Real> area(all.size());
    for (std::size_t k = 0; k < walls.size(); ++k) {
        all[fluid.size() + k] = walls[k].r;
        area[fluid.size() + k] = walls[k].area;
    }
    for (std::size_t i = 0; i < fluid.size(); ++i) area[i] = fluid[i].area;
    const long ncx = dom.periodic ? std::max(1L, static_cast<long>(std::floor(dom.lx() / support))) : 0;
    const Real csx = dom.periodic ? dom.lx() / static_cast<Real>(ncx) : support;
    std::vector<Vec2> shift(fluid.size());
    std::vector<Real> conc(fluid.size());
    // Passes of -0.25 h^2 grad C (iterations), then passes that set each fluid particle's area
    // to tile the fluid: V_i <- V_i C_lattice / C_i, C_lattice = C of a square lattice of
    // spacing dx (dx^2 exactly there; a particle where the packing spread a deficit stands
    // for more area).
    const int areaPasses = 2;
    std::vector<char> nearWall(fluid.size());
    for (std::size_t i = 0; i < fluid.size(); ++i) nearWall[i] = !movable[i];
    for (int it = -1; it < iterations + areaPasses; ++it) {
        // it = -1: survey the concentration; only particles within a support of one where it is
        // off the lattice's by more than 1 % move (rows and rings laid at the spacing stay).
        const bool areaPass = it >= iterations || it < 0;
        for (std::size_t i = 0; i < fluid.size(); ++i) all[i] = fluid[i].r;
        std::unordered_map<std::int64_t, std::vector<std::uint32_t>> bins;
        auto key = [&](long cx, long cy) {
            if (dom.periodic) cx = ((cx % ncx) + ncx) % ncx;
            return (static_cast<std::int64_t>(cx) << 32) ^ static_cast<std::int64_t>(static_cast<std::uint32_t>(cy));
        };
        auto cellX = [&](Real x) { return static_cast<long>(std::floor((x - dom.xlo) / csx)); };
        auto cellY = [&](Real y) { return static_cast<long>(std::floor(y / support)); };
        for (std::size_t k = 0; k < all.size(); ++k) bins[key(cellX(all[k].x), cellY(all[k].y))].push_back(static_cast<std::uint32_t>(k));
        for (std::size_t i = 0; i < fluid.size(); ++i) {
            shift[i] = {};
            if (!movable[i] && !areaPass) continue;
            Vec2 g{};
            Real c = area[i] * kernel(0.0);
            const long cx = cellX(all[i].x), cy = cellY(all[i].y);
            std::vector<std::int64_t> seen;
            for (long a = -1; a <= 1; ++a)
                for (long b = -1; b <= 1; ++b) {
                    const std::int64_t k = key(cx + a, cy + b);
                    if (std::find(seen.begin(), seen.end(), k) != seen.end()) continue;
                    seen.push_back(k);
                    const auto found = bins.find(k);
                    if (found == bins.end()) continue;
                    for (std::uint32_t j : found->second) {
                        if (j == i) continue;
                        const Vec2 d = dom.minimumImage(all[i] - all[j]);
                        const Real r = norm(d);
                        g += area[j] * gradFactor(r) * d;
                        c += area[j] * kernel(r);
                    }
                }
            conc[i] = c;
            Vec2 step = -0.25 * h * h * g;
            const Real len = norm(step);
            if (len > 0.1 * dx) step = (0.1 * dx / len) * step;
            shift[i] = step;
        }
        if (it < 0) {
            std::vector<Vec2> defects;
            for (std::size_t i = 0; i < fluid.size(); ++i)
                if (std::fabs(conc[i] / latticeConc - 1) > 0.01) defects.push_back(fluid[i].r);
            std::vector<Vec2> at(fluid.size());
            for (std::size_t i = 0; i < fluid.size(); ++i) at[i] = fluid[i].r;
            const auto close = withinReach(at, defects, support, dom);
            for (std::size_t i = 0; i < fluid.size(); ++i) movable[i] = !nearWall[i] && close[i];
            continue;
        }
        if (areaPass) {
            for (std::size_t i = 0; i < fluid.size(); ++i) area[i] *= latticeConc / conc[i];
            continue;
        }
        for (std::size_t i = 0; i < fluid.size(); ++i) {
            if (!movable[i]) continue;
            Vec2 r = fluid[i].r + shift[i];
            if (dom.periodic) r.x = dom.wrapX(r.x);
            if (r.y < dom.ylo || r.y > dom.yhi || (!dom.periodic && (r.x < dom.xlo || r.x > dom.xhi))) continue;
            // Never closer to a wall than the first layer's half spacing beyond it (the distance
            // is evaluated only when the bound from the moves so far does not settle it).
            Real bound = clear[i] - norm(shift[i]);
            if (bound < 0.75 * dx) {
                bound = geometry.signedDistance(r);
                if (bound < 0.75 * dx) continue;
            }
            clear[i] = bound;
            fluid[i].r = r;
        }
    }
    for (std::size_t i = 0; i < fluid.size(); ++i) fluid[i].area = area[i];
}
}  // namespace

LaidParticles layParticles(const Walls& walls, const Box& region, Real dx, int wallLayers, int fluidLayers,
                           WallLayout layout, Real h, int relaxIterations) {
    RBCSPH_CHECK_GT(dx, 0.0);
    RBCSPH_CHECK_GE(wallLayers, 1);
    const Box& dom = walls.domain();
    LaidParticles out;
    const long along = std::lround(dom.lx() / dx), across = std::lround(dom.ly() / dx);
    auto latticeSite = [&](long i, long j) {
        return Vec2{dom.xlo + (static_cast<Real>(i) + 0.5) * dx, dom.ylo + (static_cast<Real>(j) + 0.5) * dx};
    };
    if (layout == WallLayout::Lattice) {
        for (long j = 0; j < across; ++j)
            for (long i = 0; i < along; ++i) {
                const Vec2 r = latticeSite(i, j);
                if (walls.signedDistance(r) >= 0) out.fluid.push_back({r, dx * dx});
            }
        if (walls.size() == 0) return out;
        // The same lattice continued into the walls, over the region.
        const auto i0 = static_cast<long>(dom.periodic ? 0 : std::floor((region.xlo - dom.xlo) / dx));
        const auto i1 = dom.periodic ? along : static_cast<long>(std::ceil((region.xhi - dom.xlo) / dx));
        const auto j0 = static_cast<long>(std::floor((region.ylo - dom.ylo) / dx));
        const auto j1 = static_cast<long>(std::ceil((region.yhi - dom.ylo) / dx));
        for (long j = j0; j < j1; ++j)
            for (long i = i0; i < i1; ++i) {
                const Vec2 r = latticeSite(i, j);
                if (r.x < region.xlo || r.x > region.xhi || r.y < region.ylo || r.y > region.yhi) continue;
                const Real d = walls.signedDistance(r);
                if (d < 0 && d >= -wallLayers * dx) out.walls.push_back({r, dx * dx});
            }
        return out;
    }
    if (walls.size() == 0) {
        for (long j = 0; j < across; ++j)
            for (long i = 0; i < along; ++i) out.fluid.push_back({latticeSite(i, j), dx * dx});
        return out;
    }
    const Field all = [&walls](Vec2 p) { return walls.nearest(p).second; };
    const SdGrid grid = sdGrid(all, dom, region, dx);
    std::vector<Real> wallLevels;
    for (int k = 0; k < wallLayers; ++k) wallLevels.push_back(-(k + 0.5) * dx);
    out.walls = levelSetLayers(all, dom, grid, dx, wallLevels, region);
    // The fluid's first layers along the walls, then the lattice clear of them, then the
    // packing of what is left uneven where the two meet.
    std::vector<Real> fluidLevels;
    for (int k = 0; k < fluidLayers; ++k) fluidLevels.push_back((k + 0.5) * dx);
    out.fluid = levelSetLayers(all, dom, grid, dx, fluidLevels, dom);
    for (long j = 0; j < across; ++j)
        for (long i = 0; i < along; ++i) {
            const Vec2 r = latticeSite(i, j);
            if (walls.signedDistance(r) >= fluidLayers * dx - 1e-6 * dx) out.fluid.push_back({r, dx * dx});
        }
    relaxFluid(out.fluid, out.walls, walls, dx, h, relaxIterations);
    return out;
}

std::vector<Vec2> fluidSites(const Walls& walls, Real dx, Real clearance) {
    const Box& dom = walls.domain();
    const long along = std::lround(dom.lx() / dx), across = std::lround(dom.ly() / dx);
    std::vector<Vec2> sites;
    for (long j = 0; j < across; ++j)
        for (long i = 0; i < along; ++i) {
            const Vec2 r{dom.xlo + (static_cast<Real>(i) + 0.5) * dx, dom.ylo + (static_cast<Real>(j) + 0.5) * dx};
            if (walls.signedDistance(r) >= clearance - 1e-6 * dx) sites.push_back(r);
        }
    return sites;
}

std::vector<char> withinReach(std::span<const Vec2> points, std::span<const Vec2> targets, Real radius, const Box& box) {
    RBCSPH_CHECK_GT(radius, 0.0);
    std::vector<char> hit(points.size(), 0);
    // Targets binned in cells of at least `radius` (periodic: a whole number of them per period).
    const long ncx = box.periodic ? std::max(1L, static_cast<long>(std::floor(box.lx() / radius))) : 0;
    const Real cs = box.periodic ? box.lx() / static_cast<Real>(ncx) : radius;
    auto cellX = [&](Real x) {
        const long c = static_cast<long>(std::floor((x - box.xlo) / cs));
        return box.periodic ? ((c % ncx) + ncx) % ncx : c;
    };
    auto cellY = [&](Real y) { return static_cast<long>(std::floor((y - box.ylo) / radius)); };
    auto key = [](long cx, long cy) { return (static_cast<std::int64_t>(cx) << 32) ^ static_cast<std::int64_t>(static_cast<std::uint32_t>(cy)); };
    std::unordered_map<std::int64_t, std::vector<std::uint32_t>> bins;
    for (std::size_t k = 0; k < targets.size(); ++k) bins[key(cellX(targets[k].x), cellY(targets[k].y))].push_back(static_cast<std::uint32_t>(k));
    const Real r2 = radius * radius;
    for (std::size_t p = 0; p < points.size(); ++p) {
        const long cx = cellX(points[p].x), cy = cellY(points[p].y);
        std::vector<long> xs;
        for (long d = -1; d <= 1; ++d) {
            long c = cx + d;
            if (box.periodic) c = ((c % ncx) + ncx) % ncx;
            if (std::find(xs.begin(), xs.end(), c) == xs.end()) xs.push_back(c);
        }
        for (long c : xs) {
            for (long dy = -1; dy <= 1 && !hit[p]; ++dy) {
                const auto it = bins.find(key(c, cy + dy));
                if (it == bins.end()) continue;
                for (std::uint32_t t : it->second) {
                    const Vec2 d = box.minimumImage(points[p] - targets[t]);
                    if (norm2(d) <= r2) { hit[p] = 1; break; }
                }
            }
            if (hit[p]) break;
        }
    }
    return hit;
}

}  // namespace rbcsph::geometry
