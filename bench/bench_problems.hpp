#pragma once
/// \file Fixed problems for the kernel benchmarks (the same as `rbcsph bench`, src/app/cmd_bench.cpp).
#include <memory>
#include <string>

#include "core/error.hpp"
#include "coupling/membrane_force.hpp"
#include "io/config.hpp"
#include "scenario/cell_case.hpp"
#include "scenario/channel.hpp"
#include "sim/simulation.hpp"

namespace rbcsph::bench {

/// The LAMMPS in.poiseuille problem (../shared/bench/lammps): nx x ny plasma particles at
/// dx = 0.2 um between 3 wall rows per side, h = 1.5 dx, Tait, c = 10 m/s, mu = 1.2e-3 Pa s,
/// dt = 1 ns, body force for u_max = 1 mm/s, started from the parabola.
inline scenario::BuiltChannel lammpsPoiseuille(int nx, int ny) {
    constexpr Real dx = 0.2e-6, rho0 = 1025.0, mu = 1.2e-3, umax = 1.0e-3;
    scenario::ChannelCase c;
    c.length = nx * dx;
    c.width = ny * dx;
    c.spacing = dx;
    c.density = rho0;
    c.viscosity = mu;
    c.soundSpeed = 10.0;
    c.eos = "tait";
    c.hOverDx = 1.5;
    c.bodyForce = 8.0 * (mu / rho0) * umax / (c.width * c.width);
    c.endTime = 1.0;
    c.dt = 1.0e-9;
    scenario::BuiltChannel b = scenario::buildChannel(c);
    auto& ps = b.particles;
    for (std::size_t i = 0; i < ps.size(); ++i)
        if (ps.phaseOf(i) != Phase::Wall) ps.vx[i] = 4.0 * umax * ps.y[i] * (c.width - ps.y[i]) / (c.width * c.width);
    return b;
}

/// nx x ny of the 5k ... 320k problems (nx (ny + 6) = 5300, 20600, 81200, 322400 particles).
inline std::pair<int, int> lammpsSize(long n) {
    if (n <= 5300) return {50, 100};
    if (n <= 20600) return {100, 200};
    if (n <= 81200) return {200, 400};
    return {400, 800};
}

/// cases/shear.toml as `rbcsph run` builds it, membrane force included.
inline std::unique_ptr<sim::Simulation> shearCase() {
    io::Config cfg = io::Config::fromFile(std::string(RBCSPH_SOURCE_DIR) + "/cases/shear.toml");
    (void)cfg.string("case.kind", "cell");
    (void)cfg.string("case.description", "");
    const scenario::CellCase c = scenario::parseCellCase(cfg);
    scenario::BuiltCell bc = scenario::buildCell(c);
    auto s = std::make_unique<sim::Simulation>(bc.base.params, std::move(bc.base.particles));
    s->addForceTerm(std::make_unique<coupling::MembraneForce>(c.params, 0, bc.membraneCount));
    return s;
}

}  // namespace rbcsph::bench
