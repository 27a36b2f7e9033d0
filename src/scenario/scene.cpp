#include "scenario/scene.hpp"

#include <algorithm>
#include <cmath>
#include <cstdio>
#include <limits>

#include "analysis/analytic.hpp"
#include "core/error.hpp"
#include "scenario/suspension.hpp"
#include "scenario/wall_outputs.hpp"

namespace rbcsph::scenario {

Real Scene::stableTimeStep() const noexcept {
    Real limit = limits.smallest();
    for (const CellPart& c : cells) limit = std::min(limit, c.membraneTimeStep);
    return limit;
}

std::string Scene::limiting() const {
    for (const CellPart& c : cells)
        if (c.membraneTimeStep < limits.smallest() && c.membraneTimeStep == stableTimeStep()) return "membrane";
    return limits.limiting();
}

namespace {
void countPhases(Scene& s) {
    for (int ph = 0; ph < kPhaseCount; ++ph) s.counts[static_cast<std::size_t>(ph)] = s.particles.count(static_cast<Phase>(ph));
}
}  // namespace

Scene buildScene(const CaseSpec& spec) {
    BuiltChannel b = buildChannel(spec.channel);
    Scene s;
    s.spec = spec;
    s.params = b.params;
    s.particles = std::move(b.particles);
    s.across = b.across;
    s.along = b.along;
    s.wallLayers = b.wallLayers;
    s.gap = b.gap;
    s.walls = spec.channel.vessel;
    s.soundSpeed = b.soundSpeed;
    s.soundSpeedAuto = b.soundSpeedAuto;
    s.limits = b.limits;
    s.dtChoice = b.dtChoice;
    const ChannelCase& ch = spec.channel;
    // The fluids (issue 14): regions of other fluids on the lattice, the viscous step. With
    // regions, "auto" sound speed takes the most viscous fluid's nu and the least viscous one's
    // peak speed (Morris 1997's criterion, bounded from above).
    applyFluids(spec.fluids, ch, s.particles, s.params);
    if (!spec.fluids.regions.empty() && s.soundSpeedAuto) {
        const auto [nuLo, nuHi] = kinematicViscosityRange(spec.fluids, ch);
        const Real peak = analysis::channelPeakSpeed(ch.bodyForce, ch.bottomVelocity, ch.topVelocity, nuLo, ch.width);
        s.soundSpeed = integrate::soundSpeedMorris1997(peak, ch.width, nuHi, std::fabs(ch.bodyForce));
        s.params.fluid.eos.c = s.soundSpeed;
    }
    if (spec.cells) {
        s.cellSound.value = s.soundSpeed;
        s.cellSound.automatic = s.soundSpeedAuto;
        if (spec.cells->population) {
            // The fluid's area: its lattice sites before the cells (dx^2 each).
            std::size_t sites = 0;
            for (std::size_t i = 0; i < s.particles.size(); ++i) sites += s.particles.phaseOf(i) != Phase::Wall;
            s.fluidArea = static_cast<Real>(sites) * ch.spacing * ch.spacing;
            s.spec.cells->cells = populateCells(*spec.cells, ch, s.params.box, s.fluidArea, s.hematocrit);
        }
        s.cells = placeCells(*s.spec.cells, ch, s.cellSound, s.particles, s.params, s.removed);
        s.soundSpeed = s.cellSound.value;
        const CellsSpec& cs = *s.spec.cells;
        s.contact = {cs.contactAuto ? s.soundSpeed * s.soundSpeed : cs.contactStrength, cs.contactCutoffOverDx * ch.spacing};
    }
    // Time step: the viscous limit of the most diffusive material (not binding when the viscous
    // step is implicit), and the membrane springs'.
    Real nuMax = 0;
    for (std::size_t i = 0; i < s.particles.size(); ++i)
        if (s.particles.phaseOf(i) != Phase::Wall) nuMax = std::max(nuMax, s.particles.mu[i] / s.particles.rho0[i]);
    s.limits = integrate::timeStepLimits(s.params.fluid.h, s.soundSpeed, nuMax, std::fabs(ch.bodyForce));
    s.limits.viscousImplicit = spec.fluids.implicit();
    auto& p = s.params;
    if (ch.dt) {
        p.dt = *ch.dt;
        s.dtChoice = "given";
    } else {
        const Real target = ch.dtSafety * s.stableTimeStep();
        // The largest step within the limits that divides the sampling interval exactly.
        const Real interval = spec.sampleInterval();
        p.dt = interval / std::ceil(interval / target - 1e-9);
        s.dtChoice = "auto (" + s.limiting() + " limit)";
    }
    countPhases(s);
    return s;
}

std::unique_ptr<sim::Simulation> makeSimulation(const Scene& scene, ParticleSet particles,
                                                coupling::MembraneForces** membranes) {
    auto sim = std::make_unique<sim::Simulation>(scene.params, std::move(particles));
    auto forces = makeMembraneForces(scene.cells);
    if (membranes) *membranes = forces.get();
    if (forces) sim->addForceTerm(std::move(forces));
    if (auto contact = makeContact(scene.cells, scene.contact)) sim->addForceTerm(std::move(contact));
    return sim;
}

std::vector<std::unique_ptr<RunObserver>> makeObservers(const Scene& scene,
                                                        coupling::MembraneForces* membranes,
                                                        const std::filesystem::path& dir, const io::Checkpoint* resume) {
    std::vector<std::unique_ptr<RunObserver>> obs;
    const ChannelCase& ch = scene.spec.channel;
    if (!scene.walls) {
        if (!scene.spec.cells) {
            if (scene.spec.fluids.regions.empty()) {
                obs.push_back(std::make_unique<ChannelProfiles>(ch, plateChannel(ch), scene.across, dir, resume));
            } else if (const auto layers = layeredChannel(scene.spec.fluids, ch)) {
                // Layers of fluids: their steady profile is the reference at every frame.
                const analysis::LayeredChannel lc = *layers;
                obs.push_back(std::make_unique<ChannelProfiles>(
                    ch, plateChannel(ch), scene.across, dir, resume, analysis::BinAt::Centre,
                    [lc](Real y, Real) { return lc.velocity(y); }, lc.peakSpeed()));
            }
            return obs;
        }
    } else {
        obs.push_back(std::make_unique<WallsObserver>(ch, scene.gap, dir, resume));
        if (!scene.spec.cells) {
            if (const auto f = flatChannel(*scene.walls, ch.spacing))
                obs.push_back(std::make_unique<ChannelProfiles>(
                    ch, *f, std::max(1, static_cast<int>(std::lround(f->width / ch.spacing))), dir, resume,
                    analysis::BinAt::Mean));
            if (const auto a = annulus(*ch.bodies)) obs.push_back(std::make_unique<AnnulusProfiles>(ch, *a, dir, resume));
            if (ch.periodic && ch.bodyForce != 0) obs.push_back(std::make_unique<SectionFlux>(ch, dir, resume));
            return obs;
        }
    }
    RBCSPH_CHECK(membranes != nullptr);
    obs.push_back(std::make_unique<CellObserver>(*scene.spec.cells, ch, scene.cells, *membranes, dir, resume));
    // A suspension in a periodic flat channel under a body force: its rheology.
    if (ch.periodic && ch.bodyForce != 0 && scene.cells.size() > 1) {
        const std::optional<FlatChannel> f = scene.walls ? flatChannel(*scene.walls, ch.spacing) : plateChannel(ch);
        if (f) obs.push_back(std::make_unique<SuspensionObserver>(ch, *f, scene.cells, dir, resume));
    }
    return obs;
}

std::string describeScene(const Scene& s) {
    char b[768];
    const char* speed = s.soundSpeedAuto ? "auto, Morris 1997" : "given";
    const char* implicitNote = s.limits.viscousImplicit ? " (implicit viscous step: not binding)" : "";
    if (s.cells.empty() && s.walls) {
        std::snprintf(b, sizeof b,
                      "rbcsph: vessel: %zu fluid particles (%d x %d lattice, %s box), %zu wall particles (%s layout, %d "
                      "layers, %zu bodies); widest passage %.4g m, h = %.4g m, c = %.4g m/s (%s)\n"
                      "rbcsph: dt = %.4g s, %s; limits: cfl %.3g s, viscous %.3g s%s, force %.3g s\n",
                      s.count(Phase::Plasma), s.along, s.across, s.params.box.periodic ? "periodic" : "closed",
                      s.count(Phase::Wall), geometry::wallLayoutName(s.spec.channel.bodies->layout), s.wallLayers,
                      s.walls->size(), s.gap, s.params.fluid.h, s.soundSpeed, speed, s.params.dt, s.dtChoice.c_str(),
                      s.limits.cfl, s.limits.viscous, implicitNote, s.limits.force);
        return b;
    }
    if (s.cells.empty()) {
        std::snprintf(b, sizeof b,
                      "rbcsph: channel %d x %d fluid particles + %d wall layers per side (%zu particles), "
                      "h = %.4g m, c = %.4g m/s (%s)\n"
                      "rbcsph: dt = %.4g s, %s; limits: cfl %.3g s, viscous %.3g s%s, force %.3g s\n",
                      s.along, s.across, s.wallLayers, s.count(Phase::Plasma) + s.count(Phase::Wall), s.params.fluid.h, s.soundSpeed, speed,
                      s.params.dt, s.dtChoice.c_str(), s.limits.cfl, s.limits.viscous, implicitNote, s.limits.force);
        return b;
    }
    std::size_t cyto = 0;
    Real filled = 0, enclosed = 0, membraneLimit = std::numeric_limits<Real>::infinity();
    for (const CellPart& c : s.cells) {
        cyto += c.cytoplasmCount;
        filled += c.filledArea;
        enclosed += c.membraneArea;
        membraneLimit = std::min(membraneLimit, c.membraneTimeStep);
    }
    std::snprintf(b, sizeof b,
                  "rbcsph: cell: %zu membrane, %zu cytoplasm, %zu plasma, %zu wall particles (%zu lattice sites "
                  "cleared); cytoplasm fills %.4g um^2 of the %.4g um^2 enclosed\n"
                  "rbcsph: c = %.4g m/s (%s; flow %.3g, membrane %.3g m/s for its jump tau a kappa = %.3g Pa); "
                  "regularisation %s\n"
                  "rbcsph: dt = %.4g s, %s; limits: cfl %.3g, viscous %.3g%s, force %.3g, membrane %.3g s\n",
                  s.count(Phase::Membrane), cyto, s.count(Phase::Plasma), s.count(Phase::Wall), s.removed,
                  filled * 1e12, enclosed * 1e12, s.soundSpeed, s.soundSpeedAuto ? "auto" : "given", s.cellSound.flow,
                  s.cellSound.membrane, s.cellSound.pressureJump, s.spec.channel.regularisation.c_str(), s.params.dt,
                  s.dtChoice.c_str(), s.limits.cfl, s.limits.viscous, implicitNote, s.limits.force, membraneLimit);
    return b;
}

}  // namespace rbcsph::scenario
