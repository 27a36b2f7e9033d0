#include "scenario/channel.hpp"

#include <cmath>
#include <cstdint>
#include <algorithm>
#include <cstdio>
#include <limits>
#include <string>

#include "analysis/analytic.hpp"
#include "analysis/profile.hpp"
#include "core/error.hpp"

namespace rbcsph::scenario {

namespace {
/// Peak resident memory per particle of a channel run, bytes: measured 145 B (no frames) and
/// 215 B (with frames: the ASCII VTU text is built in memory) as the slope of peak RSS against
/// particle count from 4e4 to 6.4e5 particles; rounded up for the neighbour cells' growth.
constexpr double kBytesPerParticle = 256.0;

/// The cap on one shift (sph::ShiftingParams::maxShift), in dx: about ten times the shift of a
/// particle next to a hole at the cell cases' D tau (docs/equations.md section 15), and a third
/// of the half skin after which the neighbour ranges are rebuilt.
constexpr Real kMaxShiftOverDx = 0.02;

/// A count or size for a message: "%.4g" (std::to_string(1e300) would print 301 digits).
std::string shortNumber(double v) {
    char b[32];
    std::snprintf(b, sizeof b, "%.4g", v);
    return b;
}

/// n such that n * spacing == extent (to 1e-6 relative), else UserError on `key`. A count
/// beyond `maxCount` is refused before it is converted to int (it could overflow).
int latticeCount(const io::Config& cfg, const char* key, Real extent, Real spacing, long long maxCount) {
    const Real n = extent / spacing;
    if (!(n <= static_cast<Real>(maxCount)))
        cfg.fail(key, "would need " + shortNumber(n) + " particles along it at fluid.spacing, more than "
                      "limits.max_particles = " + std::to_string(maxCount));
    const Real r = std::round(n);
    if (r < 1 || std::fabs(n - r) > 1e-6 * r)
        cfg.fail(key, "must be a whole multiple of fluid.spacing (" + std::to_string(spacing) + " m)");
    return static_cast<int>(r);
}
}  // namespace

const std::vector<std::string>& regularisationNames() {
    static const std::vector<std::string> names{"none", "shifting"};
    return names;
}

ChannelCase parseChannelCase(io::Config& cfg, const std::function<void(const ChannelCase&)>& readMoreKeys,
                             const std::string& defaultRegularisation) {
    using io::Bounds;
    ChannelCase c;
    c.source = cfg.source();
    c.length = cfg.requiredReal("domain.length", Bounds::positive());
    c.width = cfg.requiredReal("domain.width", Bounds::positive());
    c.periodic = cfg.boolean("domain.periodic", true);
    c.spacing = cfg.requiredReal("fluid.spacing", Bounds::positive());
    c.density = cfg.real("fluid.density", 1025.0, Bounds::positive());
    c.viscosity = cfg.real("fluid.viscosity", 1e-3, Bounds::positive());
    c.soundSpeed = cfg.realOrAuto("fluid.sound_speed", std::nullopt, Bounds::positive());
    c.eos = cfg.string("fluid.eos", "linear", sph::eosNames());
    c.backgroundPressure = cfg.real("fluid.background_pressure", 0.0, Bounds::nonNegative());
    c.hOverDx = cfg.real("sph.h_over_dx", 1.3, Bounds::closed(1.0, 2.0));
    c.regularisation = cfg.string("sph.regularisation", defaultRegularisation, regularisationNames());
    c.shiftingInterval = static_cast<int>(cfg.integer("sph.shifting_interval", 20, 1, 1000));
    c.shiftingCoefficient = cfg.real("sph.shifting_coefficient", sph::kShiftingA, {0.0, 100.0, true, false});
    c.bodyForce = cfg.real("drive.body_force", 0.0);
    if (cfg.tableCount("wall") > 0) {
        // Walls as bodies: each plate carries its own velocity.
        for (const char* key : {"walls.bottom_velocity", "walls.top_velocity"})
            if (cfg.has(key))
                cfg.fail(key, "not used with [[wall]] tables: give each plate's velocity in its table "
                              "(wall[k].velocity)");
        c.bodies = readWallKeys(cfg, c.length, c.width, c.periodic);
    } else {
        c.bottomVelocity = cfg.real("walls.bottom_velocity", 0.0);
        c.topVelocity = cfg.real("walls.top_velocity", 0.0);
    }
    c.wallRepulsion = cfg.real("walls.repulsion", 0.0, Bounds::nonNegative());
    c.endTime = cfg.requiredReal("time.end", Bounds::positive());
    c.dt = cfg.realOrAuto("time.dt", std::nullopt, Bounds::positive());
    c.dtSafety = cfg.real("time.safety", 1.0, {0.0, 1.0, true, false});
    c.checkStability = cfg.boolean("time.check_stability", true);
    c.outputInterval = cfg.real("output.interval", c.endTime / 10, Bounds::positive());
    c.writeFrames = cfg.boolean("output.frames", true);
    c.checkpointInterval = cfg.real("output.checkpoint_interval", c.outputInterval, Bounds::nonNegative());
    c.maxParticles = cfg.integer("limits.max_particles", 20'000'000, 1, 2'000'000'000);
    c.maxMemoryBytes = cfg.integer("limits.max_memory_bytes", c.maxMemoryBytes, 1, std::int64_t{1} << 50);
    c.maxSteps = cfg.integer("limits.max_steps", c.maxSteps, 1, 1'000'000'000'000'000);
    c.maxFrames = cfg.integer("limits.max_frames", c.maxFrames, 1, 1'000'000'000);

    if (readMoreKeys) readMoreKeys(c);

    // Unknown keys before the cross-key checks: a misspelt key (its default taken instead) is the
    // likelier cause of a failed check, so it is the one to report.
    cfg.finish();

    // Cross-key checks (each names the key at fault).
    if (c.spacing >= c.width) cfg.fail("fluid.spacing", "must be smaller than domain.width");
    const int across = latticeCount(cfg, "domain.width", c.width, c.spacing, c.maxParticles);
    const int along = latticeCount(cfg, "domain.length", c.length, c.spacing, c.maxParticles);
    const Real support = 2.0 * c.hOverDx * c.spacing;
    if (c.length < 3.0 * support)
        cfg.fail("domain.length", "must be at least 3 kernel supports (3 * 2 * h = " + std::to_string(3 * support) +
                                      " m) for the periodic cell list");
    const int layers = static_cast<int>(std::ceil(support / c.spacing - 1e-9));
    // The lattice and the walls' layers around it (an estimate for walls of other shapes).
    const double count = static_cast<double>(along + (c.periodic ? 0.0 : 2.0 * layers)) * (across + 2.0 * layers);
    if (count > static_cast<double>(c.maxParticles))
        cfg.fail("fluid.spacing", "would need " + std::to_string(static_cast<long long>(count)) +
                                      " particles, more than limits.max_particles = " +
                                      std::to_string(c.maxParticles));
    // Memory is estimated before anything is allocated.
    const double bytes = count * kBytesPerParticle;
    if (bytes > static_cast<double>(c.maxMemoryBytes))
        cfg.fail("fluid.spacing", "would need " + std::to_string(static_cast<long long>(count)) + " particles, about " +
                                      std::to_string(static_cast<long long>(std::ceil(bytes / (1 << 20)))) +
                                      " MiB of memory, more than limits.max_memory_bytes = " +
                                      std::to_string(c.maxMemoryBytes));
    const Real wallSpeed = c.bodies ? largestWallSpeed(*c.bodies) : std::max(std::fabs(c.bottomVelocity), std::fabs(c.topVelocity));
    if (!c.soundSpeed && c.bodyForce == 0 && wallSpeed == 0)
        cfg.fail("fluid.sound_speed", "\"auto\" needs a flow scale (drive.body_force or a wall velocity); give a "
                                      "number in m/s");
    if (c.outputInterval > c.endTime) cfg.fail("output.interval", "must not exceed time.end");
    if (c.dt && *c.dt > c.endTime) cfg.fail("time.dt", "must not exceed time.end");
    if (c.endTime / c.outputInterval > static_cast<double>(c.maxFrames))
        cfg.fail("output.interval", "would write " + shortNumber(c.endTime / c.outputInterval) +
                                        " frames, more than limits.max_frames = " + std::to_string(c.maxFrames));
    if (c.dt) checkStepCount(cfg, c, *c.dt);
    if (c.bodies) {
        c.vessel = makeWalls(*c.bodies, c.length, c.width, c.periodic);
        checkWalls(cfg, *c.bodies, *c.vessel, c.spacing, support);
    } else if (!c.periodic) {
        cfg.fail("domain.periodic", "a closed box, but the [walls] plates bound it along y only: fluid would reach "
                                    "its edges x = 0 and x = domain.length with no wall in between (give [[wall]] "
                                    "bodies that close it, or make it periodic)");
    }
    return c;
}

void checkStepCount(const io::Config& cfg, const ChannelCase& c, Real dt) {
    const double steps = c.endTime / dt;
    if (!(steps <= static_cast<double>(c.maxSteps)))
        cfg.fail(c.dt ? "time.dt" : "time.end",
                 "would need " + shortNumber(steps) + " time steps" + (c.dt ? "" : " (dt = auto)") +
                     ", more than limits.max_steps = " + std::to_string(c.maxSteps));
}

namespace {
/// What a channel and a vessel share: sound speed (given, or Morris 1997 from the flow's peak
/// speed and length scale; for a vessel `vesselSpeed`, the auto speed it needs beyond that),
/// the fluid's parameters, its time-step limits and dt.
void setFluidParams(const ChannelCase& c, BuiltChannel& b, Real peak, Real lengthScale, Real vesselSpeed = 0) {
    const Real dx = c.spacing;
    const Real h = c.hOverDx * dx;
    b.velocityScale = peak;
    b.soundSpeedAuto = !c.soundSpeed.has_value();
    b.soundSpeed = c.soundSpeed ? *c.soundSpeed
                                : std::max(integrate::soundSpeedMorris1997(peak, lengthScale, b.nu, std::fabs(c.bodyForce)),
                                           vesselSpeed);
    auto& p = b.params;
    p.fluid.h = h;
    p.fluid.eos = sph::Eos{sph::eosFromName(c.eos), b.soundSpeed, c.backgroundPressure};
    p.fluid.setRepulsion(Phase::Plasma, Phase::Wall, sph::RepulsionMonaghan1994{c.wallRepulsion, dx});
    p.bodyForce[static_cast<std::size_t>(Phase::Plasma)] = Vec2{c.bodyForce, 0.0};
    if (c.regularisation == "shifting") {
        // Sun et al. 2017: dr = -CFL Ma (2h)^2 (...) per step of dt, i.e. D = A h U with A = 4 and U
        // the flow's velocity scale; applied every `interval` steps with tau = interval dt.
        sph::ShiftingParams sp;
        sp.diffusivity = c.shiftingCoefficient * h * peak;
        sp.interval = c.shiftingInterval;
        sp.spacing = dx;
        sp.maxShift = kMaxShiftOverDx * dx;
        p.shifting = sp;
    }

    b.limits = integrate::timeStepLimits(h, b.soundSpeed, b.nu, std::fabs(c.bodyForce));
    if (c.dt) {
        p.dt = *c.dt;
        b.dtChoice = "given";
    } else {
        // The largest step within the limits that divides the output interval exactly, so
        // frames fall on the requested times.
        const Real target = c.dtSafety * b.limits.smallest();
        const Real steps = std::ceil(c.outputInterval / target - 1e-9);
        p.dt = c.outputInterval / steps;
        b.dtChoice = "auto (" + b.limits.limiting() + " limit)";
    }
}

/// The fluid lattice clear of the [[wall]] bodies, and their wall particles within reach.
BuiltChannel buildVessel(const ChannelCase& c) {
    BuiltChannel b;
    const Real dx = c.spacing;
    b.across = static_cast<int>(std::round(c.width / dx));
    b.along = static_cast<int>(std::round(c.length / dx));
    const Real h = c.hOverDx * dx;
    b.wallLayers = static_cast<int>(std::ceil(2.0 * h / dx - 1e-9));
    b.nu = c.viscosity / c.density;
    const geometry::Walls& walls = *c.vessel;

    // The box holds the walls' layers beyond the domain's edges (all four when closed).
    const Real pad = b.wallLayers * dx;
    auto& p = b.params;
    p.box = c.periodic ? Box{0.0, c.length, -pad, c.width + pad, true} : Box{-pad, c.length + pad, -pad, c.width + pad, false};
    p.wallsMove = false;  // walls of any shape stay in place and carry their surface velocity
    const int fluidLayers = std::max(1, b.wallLayers - 1);
    const geometry::LaidParticles laid = geometry::layParticles(walls, p.box, dx, b.wallLayers, fluidLayers, c.bodies->layout, h, c.bodies->relaxIterations);
    Real deepest = 0;
    for (const auto& f : laid.fluid) deepest = std::max(deepest, walls.signedDistance(f.r));
    b.gap = 2 * deepest;
    // Only wall particles within reach of the fluid: its support, and half a spacing for the
    // fluid's own motion towards the wall.
    std::vector<Vec2> fluidAt(laid.fluid.size()), wallAt(laid.walls.size());
    for (std::size_t k = 0; k < laid.fluid.size(); ++k) fluidAt[k] = laid.fluid[k].r;
    for (std::size_t k = 0; k < laid.walls.size(); ++k) wallAt[k] = laid.walls[k].r;
    const auto reach = geometry::withinReach(wallAt, fluidAt, 2.0 * h + 0.5 * dx, p.box);

    const Real peak = std::max(largestWallSpeed(*c.bodies), std::fabs(c.bodyForce) * b.gap * b.gap / (8.0 * b.nu));
    // Where the passage narrows, the body force is balanced by a pressure that varies along the
    // vessel, not only across it. The sound speed must hold it within delta = 1 % of density
    // (Morris 1997's F L / delta with L the vessel's length, or the closed box's extent), and
    // let it settle: in a slowly varying channel the density obeys a diffusion equation of
    // diffusivity D = c^2 h^2 / (12 nu) (lubrication: the flux -h^3/(12 mu) dp/dx, p = c^2 rho'),
    // whose slowest mode along the period L decays in L^2 / (pi^2 D); that is 0.3 of the viscous
    // time h_min^2 / nu for c = sqrt(12 / (0.3 pi^2)) L nu / h_min^2 = 2.0 L nu / h_min^2
    // (measured on the gentle stenosis of docs/geometry.md: c = 0.9 m/s from Morris alone left
    // the flux through its sections 36 % apart after 3 viscous times; 3 m/s, 1 %).
    Real vesselSpeed = 0;
    if (c.bodyForce != 0) {
        const Real forceLength = std::max({b.gap, c.length, c.periodic ? 0.0 : c.width});
        vesselSpeed = integrate::soundSpeedMorris1997(0.0, forceLength, b.nu, std::fabs(c.bodyForce));
        Real narrowest = std::numeric_limits<Real>::infinity();
        for (int k = 0; k < b.along; ++k) {
            const Real g = walls.openHeight((k + 0.5) * dx, 1e-6 * dx);
            if (g > 0) narrowest = std::min(narrowest, g);
        }
        if (c.periodic && std::isfinite(narrowest))
            vesselSpeed = std::max(vesselSpeed, 2.0 * c.length * b.nu / (narrowest * narrowest));
    }
    setFluidParams(c, b, peak, b.gap, vesselSpeed);

    std::int64_t id = 0;
    b.particles.reserve(laid.fluid.size() + laid.walls.size());
    auto add = [&](Vec2 r, Vec2 v, Real area, Phase ph) {
        ParticleInit pi;
        pi.r = r;
        pi.v = v;
        pi.rho = c.density;
        pi.mass = c.density * area;  // per unit depth (kg/m)
        pi.rho0 = c.density;         // walls too: their EOS inverse (Adami 2012)
        pi.mu = c.viscosity;         // walls: the fluid's, in the viscous term of wall pairs
        pi.phase = ph;
        pi.id = id++;
        b.particles.add(pi);
    };
    for (const auto& f : laid.fluid) add(f.r, {}, f.area, Phase::Plasma);
    for (std::size_t k = 0; k < laid.walls.size(); ++k)
        if (reach[k]) add(laid.walls[k].r, walls.surfaceVelocity(laid.walls[k].r), laid.walls[k].area, Phase::Wall);
    return b;
}
}  // namespace

BuiltChannel buildChannel(const ChannelCase& c) {
    if (c.vessel) return buildVessel(c);
    BuiltChannel b;
    const Real dx = c.spacing;
    b.across = static_cast<int>(std::round(c.width / dx));
    b.along = static_cast<int>(std::round(c.length / dx));
    const Real h = c.hOverDx * dx;
    b.wallLayers = static_cast<int>(std::ceil(2.0 * h / dx - 1e-9));
    b.nu = c.viscosity / c.density;
    b.gap = c.width;

    // Sound speed: given, or Morris 1997 from the flow's own scales.
    const Real peak = analysis::channelPeakSpeed(c.bodyForce, c.bottomVelocity, c.topVelocity, b.nu, c.width);
    b.params.box = Box{0.0, c.length, -b.wallLayers * dx, c.width + b.wallLayers * dx};
    setFluidParams(c, b, peak, c.width);

    const Real m = c.density * dx * dx;  // mass per unit depth (kg/m)
    std::int64_t id = 0;
    b.particles.reserve(static_cast<std::size_t>(b.along) * (b.across + 2 * b.wallLayers));
    for (int j = -b.wallLayers; j < b.across + b.wallLayers; ++j) {
        const bool wall = j < 0 || j >= b.across;
        const Real vw = j < 0 ? c.bottomVelocity : c.topVelocity;
        for (int i = 0; i < b.along; ++i) {
            ParticleInit pi;
            pi.r = {(i + 0.5) * dx, (j + 0.5) * dx};
            pi.v = wall ? Vec2{vw, 0.0} : Vec2{};
            pi.rho = c.density;
            pi.mass = m;
            pi.rho0 = c.density;  // walls too: their EOS inverse (Adami 2012)
            pi.mu = c.viscosity;  // walls: the fluid's, in the viscous term of wall pairs
            pi.phase = wall ? Phase::Wall : Phase::Plasma;
            pi.id = id++;
            b.particles.add(pi);
        }
    }
    return b;
}

Real channelAnalytic(const ChannelCase& c, Real y, Real t) {
    return analysis::channelStartup(y, t, c.bodyForce, c.bottomVelocity, c.topVelocity, c.viscosity / c.density,
                                    c.width);
}

Real channelAnalytic(const ChannelCase& c, const FlatChannel& f, Real y, Real t) {
    return analysis::channelStartup(y - f.y0, t, c.bodyForce, f.bottomVelocity, f.topVelocity, c.viscosity / c.density,
                                    f.width);
}

FlatChannel plateChannel(const ChannelCase& c) { return {0.0, c.width, c.bottomVelocity, c.topVelocity}; }

namespace {
const std::vector<io::CsvColumn> kProfileColumns{
    {"time", "s"}, {"y", "m"}, {"vx", "m/s"}, {"vx_analytic", "m/s"}, {"count", "1"}};
}  // namespace

ChannelProfiles::ChannelProfiles(const ChannelCase& c, const FlatChannel& f, int bins, const std::filesystem::path& dir,
                                 const io::Checkpoint* resume, analysis::BinAt at)
    : ChannelProfiles(c, f, bins, dir, resume, at, [&c, f](Real y, Real t) { return channelAnalytic(c, f, y, t); },
                      analysis::channelPeakSpeed(c.bodyForce, f.bottomVelocity, f.topVelocity, c.viscosity / c.density,
                                                 f.width)) {}

ChannelProfiles::ChannelProfiles(const ChannelCase& c, const FlatChannel& f, int bins, const std::filesystem::path& dir,
                                 const io::Checkpoint* resume, analysis::BinAt at, Reference reference, Real peak)
    : c_(c),
      f_(f),
      reference_(std::move(reference)),
      bins_(bins),
      at_(at),
      dir_(dir),
      peak_(peak),
      profiles_(openRunCsv(dir / "profiles.csv", kProfileColumns, resume)) {
    if (!resume) return;
    times_ = checkpointArray(*resume, "channel.times");
    l2_ = checkpointArray(*resume, "channel.l2");
    linf_ = checkpointArray(*resume, "channel.linf");
}

void ChannelProfiles::frame(const sim::Simulation& s) {
    const Real t = s.time();
    const auto p = analysis::binVelocityX(s.particles(), Phase::Plasma, f_.y0, f_.y0 + f_.width, bins_, at_);
    for (std::size_t b = 0; b < p.y.size(); ++b)
        profiles_.row({t, p.y[b], p.vx[b], reference_(p.y[b], t), static_cast<Real>(p.count[b])});
    profiles_.flush();
    const auto e = analysis::profileError(p, [&](Real y) { return reference_(y, t); }, peak_);
    times_.push_back(t);
    l2_.push_back(e.l2);
    linf_.push_back(e.linf);
}

void ChannelProfiles::finish(const sim::Simulation& s) {
    // The final profile alone (profile.csv) with the analytic value at the final time.
    const auto pf = analysis::binVelocityX(s.particles(), Phase::Plasma, f_.y0, f_.y0 + f_.width, bins_, at_);
    io::CsvWriter last(dir_ / "profile.csv",
                       {{"y", "m"}, {"vx", "m/s"}, {"vx_analytic", "m/s"}, {"vx_steady", "m/s"}, {"count", "1"}});
    constexpr Real inf = std::numeric_limits<Real>::infinity();
    for (std::size_t k = 0; k < pf.y.size(); ++k)
        last.row({pf.y[k], pf.vx[k], reference_(pf.y[k], s.time()), reference_(pf.y[k], inf),
                  static_cast<Real>(pf.count[k])});
    const auto steady = analysis::profileError(pf, [&](Real y) { return reference_(y, inf); }, peak_);
    steadyL2_ = steady.l2;
    steadyLinf_ = steady.linf;
    sphPeak_ = *std::max_element(pf.vx.begin(), pf.vx.end());
}

void ChannelProfiles::save(io::Checkpoint& ckpt) const {
    ckpt.extra["channel.times"] = times_;
    ckpt.extra["channel.l2"] = l2_;
    ckpt.extra["channel.linf"] = linf_;
}

void ChannelProfiles::summarise(const sim::Simulation&, io::Json& j) const {
    j.set("analytic_peak_speed_m_per_s", peak_)
        .set("sph_peak_speed_m_per_s", sphPeak_)
        .set("profile_times_s", times_)
        .set("profile_error_l2", l2_)
        .set("profile_error_linf", linf_)
        .set("final_error_l2", l2_.back())
        .set("final_error_linf", linf_.back())
        .set("steady_error_l2", steadyL2_)
        .set("steady_error_linf", steadyLinf_);
}

std::string ChannelProfiles::headline() const {
    char b[160];
    std::snprintf(b, sizeof b, "final profile error L2 %.3g, Linf %.3g (of peak %.3g m/s)", l2_.back(), linf_.back(),
                  peak_);
    return b;
}

}  // namespace rbcsph::scenario
