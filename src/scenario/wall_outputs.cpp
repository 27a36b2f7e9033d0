#include "scenario/wall_outputs.hpp"

#include <algorithm>
#include <cmath>
#include <cstdio>
#include <limits>

#include "analysis/section_flux.hpp"
#include "core/error.hpp"

namespace rbcsph::scenario {

namespace {
const std::vector<io::CsvColumn> kWallColumns{{"x", "m"}, {"y", "m"}, {"vx", "m/s"}, {"vy", "m/s"}, {"mass", "kg/m"},
                                              {"body", "1"}};
const std::vector<io::CsvColumn> kAnnulusColumns{{"time", "s"},          {"r", "m"},
                                                 {"vtheta", "m/s"},      {"vtheta_startup", "m/s"},
                                                 {"vtheta_steady", "m/s"}, {"count", "1"}};
const std::vector<io::CsvColumn> kFluxColumns{{"time", "s"}, {"x", "m"}, {"flux", "m^2/s"}, {"area", "m"}, {"gap", "m"}};
}  // namespace

// --- walls ---------------------------------------------------------------------------------

WallsObserver::WallsObserver(const ChannelCase& c, Real gap, const std::filesystem::path& dir,
                             const io::Checkpoint* resume)
    : c_(c), gap_(gap), dir_(dir), written_(resume != nullptr) {
    if (resume) deepest_ = checkpointArray(*resume, "walls.deepest").at(0);
}

void WallsObserver::sample(const sim::Simulation& s) {
    const auto& ps = s.particles();
    const geometry::Walls& walls = *c_.vessel;
    Real worst = 0;
    std::size_t at = 0;
    for (std::size_t i = 0; i < ps.size(); ++i) {
        if (ps.phaseOf(i) == Phase::Wall) continue;
        const Real depth = -walls.signedDistance(ps.pos(i));
        if (depth > worst) { worst = depth; at = i; }
    }
    deepest_ = std::max(deepest_, worst);
    if (worst > 0.5 * c_.spacing) {
        char b[512];
        std::snprintf(b, sizeof b,
                      "guard 'fluid inside a wall' at step %lld, t = %.6g s: particle id %lld (%s) at (%.6g, %.6g) m is "
                      "%.3g spacings inside a wall; reduce time.dt or raise walls.repulsion",
                      s.stepCount(), s.time(), static_cast<long long>(ps.id[at]),
                      std::string(phaseName(ps.phaseOf(at))).c_str(), ps.x[at], ps.y[at], worst / c_.spacing);
        throw InstabilityError(b);
    }
}

void WallsObserver::frame(const sim::Simulation& s) {
    if (written_) return;
    written_ = true;
    const auto& ps = s.particles();
    const geometry::Walls& walls = *c_.vessel;
    io::CsvWriter out(dir_ / "walls.csv", kWallColumns);
    for (std::size_t k = 0; k < ps.size(); ++k) {
        const std::size_t i = s.indexOfId()[k];  // in id order
        if (ps.phaseOf(i) != Phase::Wall) continue;
        out.row({ps.x[i], ps.y[i], ps.vx[i], ps.vy[i], ps.mass[i], static_cast<Real>(walls.nearest(ps.pos(i)).first)});
    }
}

void WallsObserver::save(io::Checkpoint& c) const { c.extra["walls.deepest"] = {deepest_}; }

void WallsObserver::summarise(const sim::Simulation& s, io::Json& j) const {
    const auto& ps = s.particles();
    std::size_t wall = 0;
    for (std::size_t i = 0; i < ps.size(); ++i) wall += ps.phaseOf(i) == Phase::Wall;
    j.set("wall_bodies", static_cast<long long>(c_.bodies->bodies.size()))
        .set("wall_layout", geometry::wallLayoutName(c_.bodies->layout))
        .set("domain_periodic", c_.periodic)
        .set("fluid_particles", static_cast<long long>(ps.size() - wall))
        .set("wall_particles", static_cast<long long>(wall))
        .set("fluid_gap_m", gap_)
        .set("max_fluid_depth_in_walls_m", deepest_);
}

// --- Taylor-Couette ------------------------------------------------------------------------

AnnulusProfiles::AnnulusProfiles(const ChannelCase& c, const Annulus& a, const std::filesystem::path& dir,
                                 const io::Checkpoint* resume)
    : c_(c),
      a_(a),
      tc_{a.r1, a.r2, a.omega1, a.omega2},
      startup_(tc_, c.viscosity / c.density, c.outputInterval),
      bins_(std::max(4, static_cast<int>(std::lround((a.r2 - a.r1) / c.spacing)))),
      dir_(dir),
      profiles_(openRunCsv(dir / "annulus_profiles.csv", kAnnulusColumns, resume)) {
    if (!resume) return;
    times_ = checkpointArray(*resume, "annulus.times");
    startL2_ = checkpointArray(*resume, "annulus.startup_l2");
    startLinf_ = checkpointArray(*resume, "annulus.startup_linf");
    steadyL2_ = checkpointArray(*resume, "annulus.steady_l2");
    steadyLinf_ = checkpointArray(*resume, "annulus.steady_linf");
}

void AnnulusProfiles::frame(const sim::Simulation& s) {
    const Real t = s.time();
    const auto p = analysis::binAzimuthalVelocity(s.particles(), Phase::Plasma, s.params().box, a_.centre, a_.r1, a_.r2, bins_);
    startup_.advanceTo(t);
    for (std::size_t b = 0; b < p.y.size(); ++b)
        profiles_.row({t, p.y[b], p.vx[b], startup_.value(p.y[b]), tc_.steady(p.y[b]), static_cast<Real>(p.count[b])});
    profiles_.flush();
    const Real peak = tc_.peak();
    const auto e = analysis::profileError(p, [&](Real r) { return startup_.value(r); }, peak);
    const auto es = analysis::profileError(p, [&](Real r) { return tc_.steady(r); }, peak);
    times_.push_back(t);
    startL2_.push_back(e.l2);
    startLinf_.push_back(e.linf);
    steadyL2_.push_back(es.l2);
    steadyLinf_.push_back(es.linf);
}

void AnnulusProfiles::finish(const sim::Simulation& s) {
    const auto p = analysis::binAzimuthalVelocity(s.particles(), Phase::Plasma, s.params().box, a_.centre, a_.r1, a_.r2, bins_);
    io::CsvWriter last(dir_ / "annulus_profile.csv",
                       {{"r", "m"}, {"vtheta", "m/s"}, {"vtheta_steady", "m/s"}, {"count", "1"}});
    for (std::size_t b = 0; b < p.y.size(); ++b)
        last.row({p.y[b], p.vx[b], tc_.steady(p.y[b]), static_cast<Real>(p.count[b])});
}

void AnnulusProfiles::save(io::Checkpoint& c) const {
    c.extra["annulus.times"] = times_;
    c.extra["annulus.startup_l2"] = startL2_;
    c.extra["annulus.startup_linf"] = startLinf_;
    c.extra["annulus.steady_l2"] = steadyL2_;
    c.extra["annulus.steady_linf"] = steadyLinf_;
}

void AnnulusProfiles::summarise(const sim::Simulation&, io::Json& j) const {
    // The first frame from which the profile stays within 1 % of the peak of A r + B / r.
    Real settled = std::numeric_limits<Real>::quiet_NaN();
    for (std::size_t k = steadyLinf_.size(); k-- > 0;) {
        if (steadyLinf_[k] > 0.01) break;
        settled = times_[k];
    }
    j.set("taylor_couette_r1_m", a_.r1)
        .set("taylor_couette_r2_m", a_.r2)
        .set("taylor_couette_omega1_rad_per_s", a_.omega1)
        .set("taylor_couette_omega2_rad_per_s", a_.omega2)
        .set("taylor_couette_A_per_s", tc_.A())
        .set("taylor_couette_B_m2_per_s", tc_.B())
        .set("analytic_peak_speed_m_per_s", tc_.peak())
        .set("radial_bins", bins_)
        .set("profile_times_s", times_)
        .set("startup_error_l2", startL2_)
        .set("startup_error_linf", startLinf_)
        .set("steady_error_l2", steadyL2_)
        .set("steady_error_linf", steadyLinf_)
        .set("final_steady_error_l2", steadyL2_.back())
        .set("final_steady_error_linf", steadyLinf_.back())
        .set("max_startup_error_linf", *std::max_element(startLinf_.begin(), startLinf_.end()))
        .set("time_within_1pct_of_steady_s", settled);
}

std::string AnnulusProfiles::headline() const {
    char b[200];
    std::snprintf(b, sizeof b, "Taylor-Couette: final error against A r + B/r Linf %.3g, L2 %.3g (of peak %.3g m/s)",
                  steadyLinf_.back(), steadyL2_.back(), tc_.peak());
    return b;
}

// --- flux ----------------------------------------------------------------------------------

SectionFlux::SectionFlux(const ChannelCase& c, const std::filesystem::path& dir, const io::Checkpoint* resume)
    : c_(c), csv_(openRunCsv(dir / "flux.csv", kFluxColumns, resume)) {
    const geometry::Walls& walls = *c.vessel;
    const auto along = static_cast<int>(std::lround(c.length / c.spacing));
    const Real tol = 1e-6 * c.spacing;
    for (int k = 0; k < along; ++k) {
        x_.push_back((k + 0.5) * c.spacing);
        gap_.push_back(walls.openHeight(x_.back(), tol));
    }
    // The midpoint rule on the sections (the middles of the lattice's columns): the gap is
    // smooth, the rule's error ~ (dx / L)^2 of the integral.
    lubrication_ = analysis::lubricationFlux([&](Real x) { return walls.openHeight(x, tol); }, 0.0, c.length, c.bodyForce,
                                             c.viscosity / c.density, along);
    if (!resume) return;
    times_ = checkpointArray(*resume, "flux.times");
    history_ = checkpointArray(*resume, "flux.history");
}

void SectionFlux::frame(const sim::Simulation& s) {
    const Real t = s.time();
    const auto f = analysis::sectionFlux(s.particles(), s.params().box, x_, c_.spacing);
    for (std::size_t k = 0; k < x_.size(); ++k) csv_.row({t, x_[k], f.flux[k], f.area[k], gap_[k]});
    csv_.flush();
    times_.push_back(t);
    history_.insert(history_.end(), f.flux.begin(), f.flux.end());
}

void SectionFlux::save(io::Checkpoint& c) const {
    c.extra["flux.times"] = times_;
    c.extra["flux.history"] = history_;
}

SectionFlux::Averages SectionFlux::averages() const {
    // The second half of the run: the flow has settled (time.end is chosen for that).
    Averages a;
    a.mean.assign(x_.size(), 0.0);
    const std::size_t n = x_.size();
    const Real from = times_.empty() ? 0.0 : 0.5 * times_.back() * (1 - 1e-9);
    for (std::size_t f = 0; f < times_.size(); ++f) {
        if (times_[f] < from) continue;
        for (std::size_t k = 0; k < n; ++k) a.mean[k] += history_[f * n + k];
        ++a.frames;
    }
    const auto frames = static_cast<Real>(std::max<std::size_t>(a.frames, 1));
    for (Real& q : a.mean) a.all += (q /= frames) / static_cast<Real>(n);
    for (Real q : a.mean) a.spread = std::max(a.spread, std::fabs(q / a.all - 1));
    if (!times_.empty()) {
        Real lastMean = 0;
        for (std::size_t k = 0; k < n; ++k) lastMean += history_[(times_.size() - 1) * n + k] / static_cast<Real>(n);
        for (std::size_t k = 0; k < n; ++k)
            a.spreadLast = std::max(a.spreadLast, std::fabs(history_[(times_.size() - 1) * n + k] / lastMean - 1));
    }
    return a;
}

void SectionFlux::summarise(const sim::Simulation&, io::Json& j) const {
    const Averages a = averages();
    const Real all = a.all, dev = a.spread, devLast = a.spreadLast;
    const std::vector<Real>& mean = a.mean;
    const auto [gmin, gmax] = std::minmax_element(gap_.begin(), gap_.end());
    j.set("flux_sections", static_cast<long long>(x_.size()))
        .set("flux_frames_averaged", static_cast<long long>(a.frames))
        .set("flux_mean_m2_per_s", all)
        .set("flux_section_deviation", dev)
        .set("flux_section_deviation_last_frame", devLast)
        .set("flux_lubrication_m2_per_s", lubrication_)
        .set("flux_lubrication_error", all / lubrication_ - 1)
        .set("gap_min_m", *gmin)
        .set("gap_max_m", *gmax)
        .set("flux_section_mean_m2_per_s", mean);
}

std::string SectionFlux::headline() const {
    const Real all = averages().all;
    char b[200];
    std::snprintf(b, sizeof b, "mean flux %.4g m^2/s, lubrication theory %.4g m^2/s (%+.2f %%)", all, lubrication_,
                  100 * (all / lubrication_ - 1));
    return b;
}

}  // namespace rbcsph::scenario
