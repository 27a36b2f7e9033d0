#pragma once
/// \file ParticleSet: all particles of a simulation as a structure of arrays (STYLE.md habit 3).
///
/// One table of fields (`realFields()`, `intFields()`) is what output, checkpoints, reordering
/// and tests iterate over: a field added here is written, saved and permuted everywhere.
#include <array>
#include <cstddef>
#include <cstdint>
#include <string_view>
#include <vector>

#include "core/types.hpp"

namespace rbcsph {

/// What a particle is. The integer values are part of the output format (VTU `phase`).
enum class Phase : std::int32_t { Plasma = 0, Cytoplasm = 1, Membrane = 2, Wall = 3 };
inline constexpr int kPhaseCount = 4;
constexpr std::string_view phaseName(Phase p) noexcept {
    switch (p) {
        case Phase::Plasma: return "plasma";
        case Phase::Cytoplasm: return "cytoplasm";
        case Phase::Membrane: return "membrane";
        case Phase::Wall: return "wall";
    }
    return "?";
}
constexpr bool isFluid(Phase p) noexcept { return p != Phase::Wall; }
/// table[phase] by selects rather than an indexed load, so that loops over particles that
/// look up a per-phase constant vectorise (GCC does not gather from a small local table).
inline Real byPhase(const std::array<Real, kPhaseCount>& table, std::int32_t phase) noexcept {
    Real v = table[0];
    for (std::size_t a = 1; a < kPhaseCount; ++a) v = phase == static_cast<std::int32_t>(a) ? table[a] : v;
    return v;
}

/// One particle, for building a set.
struct ParticleInit {
    Vec2 r;            ///< position (m)
    Vec2 v;            ///< velocity (m/s); for walls the prescribed wall velocity
    Real rho = 0;      ///< density (kg/m^3)
    Real mass = 0;     ///< mass per unit depth (kg/m)
    Real rho0 = 0;     ///< reference density of its material (kg/m^3), > 0
    Real mu = 0;       ///< dynamic viscosity of its material (Pa s), >= 0
    Phase phase = Phase::Plasma;
    std::int32_t cell = -1;  ///< the cell it belongs to (cytoplasm, membrane), -1 for none
    std::int64_t id = 0;
};

struct ParticleSet {
    std::vector<Real> x, y;     ///< position (m)
    std::vector<Real> vx, vy;   ///< velocity (m/s); walls: prescribed velocity
    std::vector<Real> ax, ay;   ///< acceleration (m/s^2)
    std::vector<Real> rho;      ///< density (kg/m^3)
    std::vector<Real> drho;     ///< density rate (kg/m^3/s)
    std::vector<Real> p;        ///< pressure (Pa)
    std::vector<Real> mass;     ///< mass per unit depth (kg/m)
    std::vector<Real> wvx, wvy; ///< walls: velocity used in the viscous term (Adami 2012), m/s
    /// The implicit viscous step's acceleration in the last step, (v^{n+1} - v*)/dt (m/s^2), and
    /// the warm start of the next solve (sph/viscous_operator.hpp); 0 with the explicit step.
    std::vector<Real> avx, avy;
    // What a particle is made of (its material), apart from what it is (phase): each particle
    // carries its material's constants, so a region's fluid or a cell's cytoplasm keeps them
    // as it moves, and per-particle loops read them with unit stride.
    std::vector<Real> rho0;     ///< reference density of the EOS (kg/m^3)
    std::vector<Real> mu;       ///< dynamic viscosity (Pa s); walls: that of the fluid they bound
    std::vector<std::int32_t> phase;  ///< Phase as int
    std::vector<std::int32_t> cell;   ///< cell index (cytoplasm and membrane of a cell), -1 for none
    std::vector<std::int64_t> id;     ///< stable id (kept through reordering)

    struct RealField { std::string_view name; std::string_view unit; std::vector<Real> ParticleSet::*member; };
    struct IntField { std::string_view name; std::vector<std::int32_t> ParticleSet::*member; };
    struct IdField { std::string_view name; std::vector<std::int64_t> ParticleSet::*member; };

    /// Every per-particle Real field, in a fixed order.
    static constexpr std::array<RealField, 16> realFields() {
        return {{{"x", "m", &ParticleSet::x},        {"y", "m", &ParticleSet::y},
                 {"vx", "m/s", &ParticleSet::vx},    {"vy", "m/s", &ParticleSet::vy},
                 {"ax", "m/s^2", &ParticleSet::ax},  {"ay", "m/s^2", &ParticleSet::ay},
                 {"rho", "kg/m^3", &ParticleSet::rho}, {"drho", "kg/m^3/s", &ParticleSet::drho},
                 {"p", "Pa", &ParticleSet::p},       {"mass", "kg/m", &ParticleSet::mass},
                 {"wvx", "m/s", &ParticleSet::wvx},  {"wvy", "m/s", &ParticleSet::wvy},
                 {"rho0", "kg/m^3", &ParticleSet::rho0}, {"mu", "Pa s", &ParticleSet::mu},
                 {"avx", "m/s^2", &ParticleSet::avx},  {"avy", "m/s^2", &ParticleSet::avy}}};
    }
    static constexpr std::array<IntField, 2> intFields() {
        return {{{"phase", &ParticleSet::phase}, {"cell", &ParticleSet::cell}}};
    }
    static constexpr std::array<IdField, 1> idFields() { return {{{"id", &ParticleSet::id}}}; }

    std::size_t size() const noexcept { return x.size(); }
    Phase phaseOf(std::size_t i) const noexcept { return static_cast<Phase>(phase[i]); }
    Vec2 pos(std::size_t i) const noexcept { return {x[i], y[i]}; }
    Vec2 vel(std::size_t i) const noexcept { return {vx[i], vy[i]}; }

    void resize(std::size_t n);
    void reserve(std::size_t n);
    /// Append one particle (acceleration, rate and pressure start at zero).
    std::size_t add(const ParticleInit& pi);
    /// Reorder all fields: new[k] = old[order[k]]. `order` must be a permutation. Each field
    /// keeps its storage (pointers into it stay valid: the Python module's numpy views).
    void permute(const std::vector<std::uint32_t>& order);
    /// Number of particles of a phase.
    std::size_t count(Phase ph) const noexcept;
};

}  // namespace rbcsph
