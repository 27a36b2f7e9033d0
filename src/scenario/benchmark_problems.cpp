#include "scenario/benchmark_problems.hpp"

#include "core/error.hpp"
#include "scenario/case.hpp"
#include "scenario/scene.hpp"

namespace rbcsph::scenario {

BuiltChannel buildLammpsPoiseuille(int nx, int ny) {
    constexpr Real dx = 0.2e-6, rho0 = 1025.0, mu = 1.2e-3, c0 = 10.0, umax = 1.0e-3, dt = 1.0e-9;
    ChannelCase c;
    c.length = nx * dx;
    c.width = ny * dx;
    c.spacing = dx;
    c.density = rho0;
    c.viscosity = mu;
    c.soundSpeed = c0;
    c.eos = "tait";
    c.hOverDx = 1.5;
    c.bodyForce = 8.0 * (mu / rho0) * umax / (c.width * c.width);
    c.endTime = 1.0;
    c.dt = dt;
    BuiltChannel b = buildChannel(c);
    RBCSPH_CHECK_EQ(b.wallLayers, 3);
    auto& ps = b.particles;
    for (std::size_t i = 0; i < ps.size(); ++i)
        if (ps.phaseOf(i) != Phase::Wall) ps.vx[i] = 4.0 * umax * ps.y[i] * (c.width - ps.y[i]) / (c.width * c.width);
    return b;
}

std::unique_ptr<sim::Simulation> makeCellSimulation(const std::filesystem::path& caseFile,
                                                    const std::vector<std::string>& overrides) {
    // The benchmarks' cell problems keep the explicit viscous step that their history was
    // measured with (docs/performance.md); the implicit step is timed by whole runs
    // (docs/validation.md, issue 14).
    std::vector<std::string> all{"time.viscosity=explicit"};
    all.insert(all.end(), overrides.begin(), overrides.end());
    Scene scene = buildScene(Case::fromFile(caseFile, all).spec());
    ParticleSet particles = std::move(scene.particles);
    return makeSimulation(scene, std::move(particles));
}

std::unique_ptr<sim::Simulation> makeVesselProblem(const std::string& name, const std::filesystem::path& casesDir) {
    if (name == "stenosis") return makeCellSimulation(casesDir / "stenosis.toml");
    if (name == "stenosis-flat") return makeCellSimulation(casesDir / "stenosis.toml", {"wall[0].severity=0"});
    // Many cells (issue 13): the suspension (15 cells, Ht 0.25) and two cells in shear.
    if (name == "suspension") return makeCellSimulation(casesDir / "suspension.toml");
    if (name == "two-cells-shear") return makeCellSimulation(casesDir / "two_cells_shear.toml");
    // The same channel and lattice with one cell (round(0.017 x 800 / 13.55) = 1): the same
    // number of particles, to compare the cost of many cells at equal N.
    if (name == "suspension-one-cell") return makeCellSimulation(casesDir / "suspension.toml", {"cells.hematocrit=0.017"});
    return nullptr;
}

}  // namespace rbcsph::scenario
