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
    c.length = cfg.requiredReal("domain.length", Bounds::positive());
    c.width = cfg.requiredReal("domain.width", Bounds::positive());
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
    c.bottomVelocity = cfg.real("walls.bottom_velocity", 0.0);
    c.topVelocity = cfg.real("walls.top_velocity", 0.0);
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
    const double count = static_cast<double>(along) * (across + 2.0 * layers);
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
    if (!c.soundSpeed && c.bodyForce == 0 && c.bottomVelocity == 0 && c.topVelocity == 0)
        cfg.fail("fluid.sound_speed", "\"auto\" needs a flow scale (drive.body_force or a wall velocity); give a "
                                      "number in m/s");
    if (c.outputInterval > c.endTime) cfg.fail("output.interval", "must not exceed time.end");
    if (c.dt && *c.dt > c.endTime) cfg.fail("time.dt", "must not exceed time.end");
    if (c.endTime / c.outputInterval > static_cast<double>(c.maxFrames))
        cfg.fail("output.interval", "would write " + shortNumber(c.endTime / c.outputInterval) +
                                        " frames, more than limits.max_frames = " + std::to_string(c.maxFrames));
    if (c.dt) checkStepCount(cfg, c, *c.dt);
    return c;
}

void checkStepCount(const io::Config& cfg, const ChannelCase& c, Real dt) {
    const double steps = c.endTime / dt;
    if (!(steps <= static_cast<double>(c.maxSteps)))
        cfg.fail(c.dt ? "time.dt" : "time.end",
                 "would need " + shortNumber(steps) + " time steps" + (c.dt ? "" : " (dt = auto)") +
                     ", more than limits.max_steps = " + std::to_string(c.maxSteps));
}

BuiltChannel buildChannel(const ChannelCase& c) {
    BuiltChannel b;
    const Real dx = c.spacing;
    b.across = static_cast<int>(std::round(c.width / dx));
    b.along = static_cast<int>(std::round(c.length / dx));
    const Real h = c.hOverDx * dx;
    b.wallLayers = static_cast<int>(std::ceil(2.0 * h / dx - 1e-9));
    b.nu = c.viscosity / c.density;

    // Sound speed: given, or Morris 1997 from the flow's own scales.
    const Real peak = analysis::channelPeakSpeed(c.bodyForce, c.bottomVelocity, c.topVelocity, b.nu, c.width);
    b.velocityScale = peak;
    b.soundSpeedAuto = !c.soundSpeed.has_value();
    b.soundSpeed = c.soundSpeed ? *c.soundSpeed
                                : integrate::soundSpeedMorris1997(peak, c.width, b.nu, std::fabs(c.bodyForce));

    auto& p = b.params;
    p.box = Box{0.0, c.length, -b.wallLayers * dx, c.width + b.wallLayers * dx};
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

namespace {
const std::vector<io::CsvColumn> kProfileColumns{
    {"time", "s"}, {"y", "m"}, {"vx", "m/s"}, {"vx_analytic", "m/s"}, {"count", "1"}};
}  // namespace

ChannelProfiles::ChannelProfiles(const ChannelCase& c, int bins, const std::filesystem::path& dir,
                                 const io::Checkpoint* resume)
    : ChannelProfiles(c, bins, dir, resume, [&c](Real y, Real t) { return channelAnalytic(c, y, t); },
                      analysis::channelPeakSpeed(c.bodyForce, c.bottomVelocity, c.topVelocity,
                                                 c.viscosity / c.density, c.width)) {}

ChannelProfiles::ChannelProfiles(const ChannelCase& c, int bins, const std::filesystem::path& dir,
                                 const io::Checkpoint* resume, Reference reference, Real peak)
    : c_(c),
      reference_(std::move(reference)),
      bins_(bins),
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
    const auto p = analysis::binVelocityX(s.particles(), Phase::Plasma, 0.0, c_.width, bins_);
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
    const auto pf = analysis::binVelocityX(s.particles(), Phase::Plasma, 0.0, c_.width, bins_);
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
