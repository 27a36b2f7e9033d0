#include "scenario/cells.hpp"

#include <algorithm>
#include <cmath>
#include <filesystem>
#include <limits>
#include <numbers>

#include "core/error.hpp"
#include "core/polygon.hpp"
#include "integrate/timestep.hpp"
#include "membrane/relax.hpp"
#include "membrane/ring_energy.hpp"
#include "membrane/ring_shape.hpp"

namespace rbcsph::scenario {

namespace fs = std::filesystem;

namespace {
/// The density variation the membrane's pressure jump may cause (the sound speed's membrane
/// term, docs/equations.md section 9): half of Morris' 1 %, because the jump is the largest
/// pressure of the field, not its scale, and the thresholds of issue 17 hold the 99th
/// percentile of the deviation to 1 % (measured: at 1 % the cytoplasm's reached 0.95 %).
constexpr Real kMembraneDensityVariation = 0.005;
}  // namespace

void readCellKeys(io::Config& cfg, const ChannelCase& ch, CellsSpec& c) {
    using io::Bounds;
    CellSpec cell;
    cell.cytoplasmDensity = cfg.real("cytoplasm.density", 1050.0, Bounds::positive());
    cell.cytoplasmViscosity = cfg.real("cytoplasm.viscosity", 1e-3, Bounds::positive());
    cell.preset = cfg.string("membrane.preset", "section-2.1", membrane::presetNames());
    cell.particles = static_cast<int>(cfg.integer("membrane.particles", membrane::kPaperParticles, 3, 100000));
    cell.radius = cfg.real("membrane.radius", membrane::kPaperRadius, Bounds::positive());
    cell.areaFraction = cfg.real("membrane.area_fraction", membrane::kPaperAreaFraction, {0.0, 1.0, true, false});
    cell.membraneDensity = cfg.real("membrane.density", 1098.0, Bounds::positive());
    cell.membraneViscosity = cfg.real("membrane.viscosity", 1e-3, Bounds::positive());
    cell.shape = cfg.string("membrane.shape", "relax");
    // The major axis: membrane.orientation ("across" pi/2, "along" 0) or membrane.angle; both
    // only if they agree (a resolved configuration holds both).
    const bool angleGiven = cfg.has("membrane.angle");
    if (!angleGiven || cfg.has("membrane.orientation")) {
        cell.orientation = cfg.string("membrane.orientation", "across", {"across", "along"});
        const Real fromOrientation = cell.orientation == "across" ? std::numbers::pi / 2 : 0.0;
        cell.angle = cfg.real("membrane.angle", fromOrientation);
        if (std::fabs(std::sin(cell.angle - fromOrientation)) > 1e-9)
            cfg.fail("membrane.angle", "contradicts membrane.orientation = \"" + cell.orientation +
                                           "\" (give one of them)");
    } else {
        cell.orientation = "";
        cell.angle = cfg.real("membrane.angle", 0.0);
    }
    cell.centreX = cfg.real("membrane.centre_x", 0.5 * ch.length, Bounds::closed(0.0, ch.length));
    cell.centreY = cfg.real("membrane.centre_y", 0.5 * ch.width, Bounds::closed(0.0, ch.width));
    c.clearanceOverDx = cfg.real("membrane.clearance_over_dx", 0.75, Bounds::closed(0.0, 2.0));
    const auto rep = cfg.realOrAuto("membrane.repulsion", std::nullopt, Bounds::nonNegative());
    c.repulsionAuto = !rep.has_value();
    c.repulsionStrength = rep.value_or(0.0);
    c.repulsionCutoffOverDx = cfg.real("membrane.repulsion_cutoff_over_dx", 0.75, {0.0, 2.0, true, false});
    c.drivenPhases = cfg.stringList("drive.phases", {"plasma"}, {"plasma", "cytoplasm", "membrane"});
    c.cellInterval = cfg.real("output.cell_interval", ch.outputInterval / 10, Bounds::positive());
    c.cells = {cell};
}

void checkCellKeys(const io::Config& cfg, const ChannelCase& ch, CellsSpec& c) {
    for (CellSpec& cell : c.cells) {
        if (cell.shape != "relax" && !fs::exists(cell.shape))
            cfg.fail("membrane.shape", "expected \"relax\" or an existing shape.csv file");
        cell.params = membrane::makeParams(membrane::presetByName(cell.preset), cell.particles, cell.radius,
                                           cell.areaFraction);
        // The cell must fit: its diameter at rest is about 2.7 R0 (7.6 um for R0 = 2.8 um).
        const Real extent = 2.0 * cell.radius * 1.4;
        if (cell.orientation == "across" && extent > ch.width)
            cfg.fail("domain.width", "too narrow for a cell of membrane.radius " + std::to_string(cell.radius) +
                                         " m placed across the channel (needs > " + std::to_string(extent) + " m)");
        if (extent > ch.length)
            cfg.fail("domain.length", "shorter than the cell (needs > " + std::to_string(extent) + " m)");
    }
    const Real ratio = ch.outputInterval / c.cellInterval;
    if (ratio < 1 - 1e-9 || std::fabs(ratio - std::round(ratio)) > 1e-6 * ratio)
        cfg.fail("output.cell_interval", "must divide output.interval a whole number of times");
}

Real maxRingCurvature(const std::vector<Vec2>& ring) {
    const std::size_t n = ring.size();
    Real best = 0;
    for (std::size_t i = 0; i < n; ++i) {
        const Vec2 p = ring[(i + n - 1) % n], q = ring[i], r = ring[(i + 1) % n];
        const Real ax = q.x - p.x, ay = q.y - p.y, bx = r.x - q.x, by = r.y - q.y;
        const Real la = std::hypot(ax, ay), lb = std::hypot(bx, by);
        const Real turn = std::fabs(std::atan2(ax * by - ay * bx, ax * bx + ay * by));
        best = std::max(best, turn / (0.5 * (la + lb)));
    }
    return best;
}

std::vector<CellPart> placeCells(const CellsSpec& c, const ChannelCase& ch, CellSoundSpeed& sound,
                                 ParticleSet& particles, sim::SimulationParams& p, std::size_t& removed) {
    const Real dx = ch.spacing;
    const Box& box = p.box;
    std::vector<CellPart> parts(c.cells.size());
    std::vector<std::vector<Vec2>> rings(c.cells.size());
    ParticleSet ps;
    std::int64_t id = 0;
    // The membranes first, cell by cell, in ring order (ids 0..).
    for (std::size_t k = 0; k < c.cells.size(); ++k) {
        const CellSpec& cs = c.cells[k];
        // Rest shape, then placed (paper section 3.1: major axis vertical; 3.2: horizontal).
        std::vector<Vec2> shape = cs.shape == "relax" ? membrane::makeRestShape(cs.params, cs.particles, cs.radius).ring
                                                      : membrane::loadShape(cs.shape);
        if (static_cast<int>(shape.size()) != cs.particles)
            throw UserError(cs.shape + ": has " + std::to_string(shape.size()) +
                            " points but membrane.particles = " + std::to_string(cs.particles));
        std::vector<Vec2> ring = membrane::alignShape(shape, cs.angle, {cs.centreX, cs.centreY});
        if (membrane::signedArea(ring) < 0) std::reverse(ring.begin() + 1, ring.end());  // counter-clockwise
        const std::string where = ch.source + ": membrane.centre_x, centre_y = " + std::to_string(cs.centreX) + ", " +
                                  std::to_string(cs.centreY) + " m: ";
        if (ch.vessel) {
            if (ch.vessel->signedDistance({cs.centreX, cs.centreY}) < 0)
                throw UserError(where + "the cell's centre lies inside a wall");
            for (const auto& r : ring)
                if (ch.vessel->signedDistance(r) < dx)
                    throw UserError(where + "the cell overlaps a wall (keep its membrane at least one spacing away)");
        } else {
            for (const auto& r : ring)
                if (r.y < dx || r.y > ch.width - dx)
                    throw UserError(where + "the cell would touch a wall (keep it at least one spacing away)");
        }
        CellPart& part = parts[k];
        part.firstId = id;
        part.membraneCount = ring.size();
        part.params = cs.params;
        part.membraneArea = membrane::signedArea(ring);
        const Real mMembrane = cs.membraneDensity * dx * dx;
        part.membraneTimeStep = 0.5 / std::sqrt(coupling::membraneStiffnessMax(cs.params, ring.size()) / mMembrane);
        Real far = 0;
        for (const auto& r : ring)
            for (const auto& q : ring) far = std::max(far, std::hypot(r.x - q.x, r.y - q.y));
        part.halfLength = 0.5 * far;
        part.maxCurvature = maxRingCurvature(ring);
        for (const auto& r : ring) {
            ParticleInit pi;
            pi.r = {box.wrapX(r.x), r.y};
            pi.rho = cs.membraneDensity;
            pi.mass = mMembrane;
            pi.rho0 = cs.membraneDensity;
            pi.mu = cs.membraneViscosity;
            pi.phase = Phase::Membrane;
            pi.cell = static_cast<std::int32_t>(k);
            pi.id = id++;
            ps.add(pi);
        }
        rings[k] = std::move(ring);
    }
    // Then the lattice: sites inside a ring become its cytoplasm, sites too close to a
    // membrane are removed, the others keep what they are.
    const Real clearance = c.clearanceOverDx * dx;
    for (std::size_t i = 0; i < particles.size(); ++i) {
        ParticleInit pi;
        pi.r = particles.pos(i);
        pi.v = particles.vel(i);
        pi.rho = particles.rho[i];
        pi.mass = particles.mass[i];
        pi.rho0 = particles.rho0[i];
        pi.mu = particles.mu[i];
        pi.phase = particles.phaseOf(i);
        bool keep = true;
        if (pi.phase != Phase::Wall)
            for (std::size_t k = 0; k < rings.size() && keep; ++k) {
                const CellSpec& cs = c.cells[k];
                const std::span<const Vec2> poly(rings[k]);
                // Nearest periodic image of the site relative to the cell centre.
                const Vec2 q{cs.centreX + box.wrapDx(pi.r.x - cs.centreX), pi.r.y};
                if (distanceToPolygon(poly, q) < clearance) {
                    keep = false;
                } else if (insidePolygon(poly, q)) {
                    pi.phase = Phase::Cytoplasm;
                    pi.cell = static_cast<std::int32_t>(k);
                    pi.rho = cs.cytoplasmDensity;
                    pi.rho0 = cs.cytoplasmDensity;
                    pi.mu = cs.cytoplasmViscosity;
                    pi.mass = cs.cytoplasmDensity * dx * dx;
                    ++parts[k].cytoplasmCount;
                }
            }
        if (!keep) { ++removed; continue; }
        pi.id = id++;
        ps.add(pi);
    }
    particles = std::move(ps);
    for (auto& part : parts) part.filledArea = static_cast<Real>(part.cytoplasmCount) * dx * dx;

    // Drive: the body force acts on the listed phases (the paper: on the plasma).
    const Vec2 g{ch.bodyForce, 0.0};
    p.bodyForce = {};
    for (const auto& name : c.drivenPhases) {
        const Phase which = name == "plasma" ? Phase::Plasma : name == "cytoplasm" ? Phase::Cytoplasm : Phase::Membrane;
        p.bodyForce[static_cast<std::size_t>(which)] = g;
    }

    // Sound speed "auto": Morris 1997 from the flow (buildChannel), or more where a membrane's
    // pressure jump needs it (docs/equations.md section 9): the cell-free flow's wall shear
    // stress tau (Couette mu dU/W, Poiseuille rho F W/2) over half the cell, a, is the
    // membrane's tension, T = tau a, and T kappa_max its Laplace jump; the largest over the cells.
    {
        sound.flow = sound.value;
        sound.flowStress = std::max(ch.viscosity * std::fabs(ch.topVelocity - ch.bottomVelocity) / ch.width,
                                    ch.density * std::fabs(ch.bodyForce) * ch.width / 2);
        Real rhoMin = ch.density;
        sound.pressureJump = 0;
        for (std::size_t k = 0; k < parts.size(); ++k) {
            sound.pressureJump = std::max(sound.pressureJump, integrate::membranePressureJump(sound.flowStress, parts[k].halfLength,
                                                                                               parts[k].maxCurvature));
            rhoMin = std::min({rhoMin, c.cells[k].cytoplasmDensity, c.cells[k].membraneDensity});
        }
        sound.membrane = integrate::soundSpeedForPressure(sound.pressureJump, rhoMin, kMembraneDensityVariation);
        if (sound.automatic) {
            sound.value = std::max(sound.flow, sound.membrane);
            p.fluid.eos.c = sound.value;
        }
    }
    const Real soundSpeed = sound.value;

    // Repulsion (Monaghan 1994, the paper's Lennard-Jones barrier): fluid <-> membrane on both
    // sides, plasma <-> cytoplasm, and everything <-> walls at the walls' strength. The law is
    // an acceleration; between phases of different masses it is weighted so that each pair
    // force is equal and opposite (per phase pair: the first cell's masses).
    const CellSpec& first = c.cells.front();
    const Real D = c.repulsionAuto ? soundSpeed * soundSpeed : c.repulsionStrength;
    const sph::RepulsionMonaghan1994 rm{D, c.repulsionCutoffOverDx * dx};
    const Real mPlasma = ch.density * dx * dx, mCyto = first.cytoplasmDensity * dx * dx;
    const Real mMembrane = first.membraneDensity * dx * dx;
    p.fluid.setRepulsionConservingMomentum(Phase::Plasma, Phase::Membrane, rm, mPlasma, mMembrane);
    p.fluid.setRepulsionConservingMomentum(Phase::Cytoplasm, Phase::Membrane, rm, mCyto, mMembrane);
    p.fluid.setRepulsionConservingMomentum(Phase::Plasma, Phase::Cytoplasm, rm, mPlasma, mCyto);
    const sph::RepulsionMonaghan1994 rw{ch.wallRepulsion, dx};
    for (Phase f : {Phase::Plasma, Phase::Cytoplasm, Phase::Membrane}) p.fluid.setRepulsion(f, Phase::Wall, rw);
    return parts;
}

std::vector<std::unique_ptr<coupling::MembraneForce>> makeMembraneForces(const std::vector<CellPart>& cells) {
    std::vector<std::unique_ptr<coupling::MembraneForce>> terms;
    for (const CellPart& c : cells)
        terms.push_back(std::make_unique<coupling::MembraneForce>(c.params, c.firstId, c.membraneCount));
    return terms;
}

namespace {

/// Columns of cell.csv.
const std::vector<io::CsvColumn> kCellColumns{{"time", "s"},
                                              {"x", "m"},
                                              {"y", "m"},
                                              {"vx", "m/s"},
                                              {"vy", "m/s"},
                                              {"area", "m^2"},
                                              {"perimeter", "m"},
                                              {"length", "m"},
                                              {"width", "m"},
                                              {"inclination", "rad"},
                                              {"tagged_material_angle", "rad"},
                                              {"tagged_polar_angle", "rad"},
                                              {"deformation_index", "1"},
                                              {"rear_depth", "m"},
                                              {"front_depth", "m"},
                                              {"symmetry_error", "1"},
                                              {"wrong_side", "1"},
                                              {"cytoplasm_rotation", "rad/s"},
                                              {"membrane_rotation", "rad/s"},
                                              {"E_l", "J/m"},
                                              {"E_b", "J/m"},
                                              {"E_s", "J/m"},
                                              {"E", "J/m"},
                                              {"plasma_mean_vx", "m/s"},
                                              {"plasma_max_vx", "m/s"}};
/// Their indices (the order of kCellColumns).
enum CellCol : std::size_t {
    kTime, kX, kY, kVx, kVy, kArea, kPerimeter, kLength, kWidth, kIncl, kPhi, kPolar, kDI, kRear, kFront, kSym,
    kWrong, kCyto, kMem, kEl, kEb, kEs, kE, kPlasmaMean, kPlasmaMax
};
const std::vector<io::CsvColumn> kOutlineColumns{{"time", "s"}, {"index", "1"}, {"x", "m"}, {"y", "m"}};
/// Columns of cell_vessel.csv (a cell among [[wall]] bodies).
const std::vector<io::CsvColumn> kVesselColumns{{"time", "s"},    {"x", "m"},      {"vx", "m/s"},
                                                {"front_x", "m"}, {"rear_x", "m"}, {"gap", "m"},
                                                {"axis_y", "m"},  {"deformation_index", "1"}, {"E", "J/m"}};
enum VesselCol : std::size_t { kVTime, kVX, kVVx, kVFront, kVRear, kVGap, kVAxis, kVDI, kVE };

std::vector<Real> cellRow(Real t, const analysis::CellMetrics& m, const membrane::Energies& e) {
    return {t,
            m.centroid.x,
            m.centroid.y,
            m.velocity.x,
            m.velocity.y,
            m.area,
            m.perimeter,
            m.length,
            m.width,
            m.inclination,
            m.taggedMaterialAngle,
            m.taggedPolarAngle,
            m.deformationIndex,
            m.rearDepth,
            m.frontDepth,
            m.symmetryError,
            static_cast<Real>(m.wrongSide),
            m.cytoplasmRotation,
            m.membraneRotation,
            e.stretch,
            e.bend,
            e.area,
            e.total()};
}

/// Least-squares slope of y(t) (unit of y per s).
Real slope(const std::vector<Real>& t, const std::vector<Real>& y) {
    const auto n = static_cast<Real>(t.size());
    if (t.size() < 2) return 0;
    Real st = 0, sy = 0, stt = 0, sty = 0;
    for (std::size_t k = 0; k < t.size(); ++k) { st += t[k]; sy += y[k]; stt += t[k] * t[k]; sty += t[k] * y[k]; }
    const Real den = n * stt - st * st;
    return den != 0 ? (n * sty - st * sy) / den : 0.0;
}

Real mean(const std::vector<Real>& v) {
    Real s = 0;
    for (Real x : v) s += x;
    return v.empty() ? 0 : s / static_cast<Real>(v.size());
}
Real stddev(const std::vector<Real>& v) {
    const Real m = mean(v);
    Real s = 0;
    for (Real x : v) s += (x - m) * (x - m);
    return v.size() > 1 ? std::sqrt(s / static_cast<Real>(v.size() - 1)) : 0.0;
}

}  // namespace

CellObserver::CellObserver(const CellsSpec& spec, const ChannelCase& ch, const CellPart& cell,
                           coupling::MembraneForce& force, const fs::path& dir, const io::Checkpoint* resume)
    : spec_(spec),
      channel_(ch),
      cell_(cell),
      force_(force),
      cellCsv_(openRunCsv(dir / "cell.csv", kCellColumns, resume)),
      outline_(openRunCsv(dir / "membrane.csv", kOutlineColumns, resume)),
      tracker_(cell.firstId, cell.membraneCount, 0.5 * ch.width) {
    if (ch.vessel) {
        // The axis at the cell: the middle of the fluid across the vertical line through its
        // centroid (the channel's middle for plates at 0 and width).
        const geometry::Walls* walls = ch.vessel.get();
        const Real tol = 1e-6 * ch.spacing;
        tracker_.setAxis([walls, tol](Vec2 c) {
            if (!walls->isFluid(c)) return c.y;
            const auto [a, b] = walls->openInterval(c, tol);
            return 0.5 * (a + b);
        });
        vesselCsv_.emplace(openRunCsv(dir / "cell_vessel.csv", kVesselColumns, resume));
        // The throat: the narrowest section (the first, if several), on a grid of dx/4, then
        // by golden-section search between its neighbours.
        throatGap_ = std::numeric_limits<Real>::infinity();
        const auto along = static_cast<int>(std::lround(ch.length / ch.spacing));
        const Real step = ch.spacing / 4;
        for (int k = 0; k < 4 * along; ++k) {
            const Real x = (k + 0.5) * step;
            const Real g = walls->openHeight(x, tol);
            if (g < throatGap_ - tol) { throatGap_ = g; throatX_ = x; }
        }
        Real a = throatX_ - step, b = throatX_ + step;
        constexpr Real invPhi = 0.6180339887498949;
        for (int it = 0; it < 40; ++it) {
            const Real c = b - invPhi * (b - a), d = a + invPhi * (b - a);
            if (walls->openHeight(c, tol) < walls->openHeight(d, tol)) b = d;
            else a = c;
        }
        const Real x = 0.5 * (a + b), g = walls->openHeight(x, tol);
        if (g <= throatGap_) { throatGap_ = g; throatX_ = x; }
    }
    if (!resume) return;
    if (ch.vessel) {
        const auto& flat = checkpointArray(*resume, "cell.vessel_rows");
        const std::size_t w = kVesselColumns.size();
        for (std::size_t k = 0; k + w <= flat.size(); k += w) vesselRows_.emplace_back(flat.begin() + k, flat.begin() + k + w);
    }
    const auto& flat = checkpointArray(*resume, "cell.rows");
    const std::size_t w = kCellColumns.size();
    for (std::size_t k = 0; k + w <= flat.size(); k += w) rows_.emplace_back(flat.begin() + k, flat.begin() + k + w);
    const auto& axis = checkpointArray(*resume, "cell.axis");
    tracker_.setAxisDirection({axis.at(0), axis.at(1)});
    force_.setClampedAnglesTotal(static_cast<long long>(checkpointArray(*resume, "cell.clamped").at(0)));
}

void CellObserver::sample(const sim::Simulation& s) {
    const auto m = tracker_.measure(s.particles(), s.params().box, s.indexOfId());
    const auto& ps = s.particles();
    Real sum = 0, vmax = -std::numeric_limits<Real>::infinity();
    std::size_t np = 0;
    for (std::size_t i = 0; i < ps.size(); ++i)
        if (ps.phaseOf(i) == Phase::Plasma) { sum += ps.vx[i]; vmax = std::max(vmax, ps.vx[i]); ++np; }
    auto row = cellRow(s.time(), m, force_.energies());
    row.push_back(np ? sum / static_cast<Real>(np) : 0.0);
    row.push_back(vmax);
    cellCsv_.row(row);
    cellCsv_.flush();
    if (vesselCsv_) {
        Real front = -std::numeric_limits<Real>::infinity(), rear = -front;
        for (const Vec2& p : tracker_.ring()) { front = std::max(front, p.x); rear = std::min(rear, p.x); }
        const Real gap = channel_.vessel->openHeight(m.centroid.x, 1e-6 * channel_.spacing);
        std::vector<Real> v{s.time(), m.centroid.x, m.velocity.x, front, rear, gap, tracker_.lastAxisY(),
                            m.deformationIndex, row[kE]};
        vesselCsv_->row(v);
        vesselCsv_->flush();
        vesselRows_.push_back(std::move(v));
    }
    rows_.push_back(std::move(row));
    // Guards of the cell (issue 6): no fluid on the wrong side, no self-crossing membrane.
    if (m.wrongSide > 0)
        throw InstabilityError("guard 'fluid crossed the membrane' at step " + std::to_string(s.stepCount()) +
                               ", t = " + std::to_string(s.time()) + " s: " + std::to_string(m.wrongSide) +
                               " fluid particles on the wrong side; reduce time.dt or raise membrane.repulsion");
    if (const auto crossing = membrane::firstSelfIntersection(tracker_.ring()))
        throw InstabilityError("guard 'membrane self-intersection' at step " + std::to_string(s.stepCount()) +
                               ", t = " + std::to_string(s.time()) + " s: springs " + std::to_string(crossing->first) +
                               " and " + std::to_string(crossing->second) + " (membrane particle ids) cross");
}

void CellObserver::frame(const sim::Simulation& s) {
    std::vector<Vec2> ring;
    gatherRing(s.particles(), s.params().box, s.indexOfId(), cell_.firstId, cell_.membraneCount, ring);
    for (std::size_t k = 0; k < ring.size(); ++k) outline_.row({s.time(), static_cast<Real>(k), ring[k].x, ring[k].y});
    outline_.flush();
}

void CellObserver::save(io::Checkpoint& state) const {
    std::vector<Real> flat;
    for (const auto& r : rows_) flat.insert(flat.end(), r.begin(), r.end());
    state.extra["cell.rows"] = std::move(flat);
    const Vec2 axis = tracker_.axisDirection();
    state.extra["cell.axis"] = {axis.x, axis.y};
    state.extra["cell.clamped"] = {static_cast<Real>(force_.clampedAnglesTotal())};
    if (vesselCsv_) {
        std::vector<Real> vflat;
        for (const auto& r : vesselRows_) vflat.insert(vflat.end(), r.begin(), r.end());
        state.extra["cell.vessel_rows"] = std::move(vflat);
    }
}

/// Headline metrics from the rows of cell.csv; time averages over the second half of the run
/// (the settled part).
void CellObserver::summarise(const sim::Simulation&, io::Json& j) const {
    const auto& rows = rows_;
    const std::size_t half = rows.size() / 2;
    auto col = [&](CellCol k, std::size_t from) {
        std::vector<Real> v;
        for (std::size_t r = from; r < rows.size(); ++r) v.push_back(rows[r][k]);
        return v;
    };
    Real phiUnwrapped = 0, areaDev = 0, maxWrong = 0;
    std::vector<Real> phi, tt;
    for (std::size_t k = 0; k < rows.size(); ++k) {
        areaDev = std::max(areaDev, std::fabs(rows[k][kArea] / rows.front()[kArea] - 1.0));
        maxWrong = std::max(maxWrong, rows[k][kWrong]);
        if (k > 0) {  // unwrap the material angle
            Real d = rows[k][kPhi] - rows[k - 1][kPhi];
            d -= 2 * std::numbers::pi * std::round(d / (2 * std::numbers::pi));
            phiUnwrapped += d;
        }
        if (k >= half) { tt.push_back(rows[k][kTime]); phi.push_back(phiUnwrapped); }
    }
    const auto& last = rows.back();
    const Real nu = channel_.viscosity / channel_.density;
    const Real W = channel_.width;
    const Real shearRate = (channel_.topVelocity - channel_.bottomVelocity) / W;
    const Real a1 = 0.5 * last[kLength], a2 = 0.5 * last[kWidth];
    const Real ttRate = slope(tt, phi);                              // rad/s, material angle
    const Real ksRate = -shearRate * a1 * a2 / (a1 * a1 + a2 * a2);  // Keller-Skalak; clockwise < 0
    j.set("membrane_particles", static_cast<long long>(cell_.membraneCount))
        .set("cytoplasm_particles", static_cast<long long>(cell_.cytoplasmCount))
        .set("cytoplasm_filled_area_m2", cell_.filledArea)
        .set("membrane_enclosed_area_m2", cell_.membraneArea)
        .set("membrane_time_step_limit_s", cell_.membraneTimeStep)
        .set("max_wrong_side", static_cast<long long>(maxWrong))
        .set("max_area_change", areaDev)
        .set("final_length_m", last[kLength])
        .set("final_width_m", last[kWidth])
        .set("final_deformation_index", last[kDI])
        .set("final_inclination_rad", last[kIncl])
        .set("final_rear_depth_m", last[kRear])
        .set("final_front_depth_m", last[kFront])
        .set("initial_rear_depth_m", rows.front()[kRear])
        .set("final_symmetry_error", last[kSym])
        .set("final_centroid_y_offset_m", last[kY] - 0.5 * W)
        .set("cell_velocity_x_m_per_s", mean(col(kVx, half)))
        .set("plasma_mean_vx_m_per_s", mean(col(kPlasmaMean, half)))
        .set("plasma_max_vx_m_per_s", mean(col(kPlasmaMax, half)))
        .set("plasma_max_speed_no_cell_m_per_s", channel_.bodyForce * W * W / (8 * nu))
        .set("plasma_mean_speed_no_cell_m_per_s", channel_.bodyForce * W * W / (12 * nu))
        .set("inclination_mean_rad", mean(col(kIncl, half)))
        .set("inclination_std_rad", stddev(col(kIncl, half)))
        .set("shear_rate_per_s", shearRate)
        .set("tank_treading_rate_rad_per_s", ttRate)
        .set("keller_skalak_rate_rad_per_s", ksRate)
        .set("tank_treading_ratio", ksRate != 0 ? ttRate / ksRate : 0.0)
        .set("tagged_angle_advance_rad", phiUnwrapped)
        .set("cytoplasm_rotation_mean_rad_per_s", mean(col(kCyto, half)))
        .set("membrane_rotation_mean_rad_per_s", mean(col(kMem, half)))
        .set("clamped_bend_angles", force_.clampedAnglesTotal())
        .set("final_energy_J_per_m", force_.energies().total());
    if (!vesselCsv_ || vesselRows_.empty()) return;
    // The cell and the throat: the first image of the throat ahead of the cell's start (x is
    // unwrapped along a periodic vessel), when its front reaches it and its rear leaves it.
    constexpr Real nan = std::numeric_limits<Real>::quiet_NaN();
    const Real L = channel_.length;
    const auto& v0 = vesselRows_.front();
    Real throat = throatX_;
    if (channel_.periodic) throat += L * std::ceil((v0[kVX] - throatX_) / L);
    Real arrival = nan, exit = nan, crossing = nan, diMax = -1, diMaxX = nan, diMaxT = nan;
    for (const auto& r : vesselRows_) {
        if (std::isnan(arrival) && r[kVFront] >= throat) arrival = r[kVTime];
        if (std::isnan(crossing) && r[kVX] >= throat) crossing = r[kVTime];
        if (std::isnan(exit) && r[kVRear] >= throat) exit = r[kVTime];
        if (r[kVDI] > diMax) { diMax = r[kVDI]; diMaxX = r[kVX]; diMaxT = r[kVTime]; }
    }
    j.set("throat_x_m", throat)
        .set("throat_gap_m", throatGap_)
        .set("throat_front_arrival_s", arrival)
        .set("throat_centroid_crossing_s", crossing)
        .set("throat_rear_exit_s", exit)
        .set("throat_transit_time_s", exit - arrival)
        .set("initial_deformation_index", v0[kVDI])
        .set("max_deformation_index", diMax)
        .set("max_deformation_index_time_s", diMaxT)
        .set("max_deformation_index_x_m", diMaxX)
        .set("max_deformation_index_from_throat_m", diMaxX - throat);
}

}  // namespace rbcsph::scenario
