#include "membrane/membrane_params.hpp"

#include <cmath>

#include "core/error.hpp"

namespace rbcsph::membrane {

Real chordLength(int n, Real r0) {
    RBCSPH_CHECK_GE(n, 3);
    return 2 * r0 * std::sin(std::numbers::pi / static_cast<Real>(n));
}

const std::vector<std::string>& presetNames() {
    static const std::vector<std::string> names{"section-2.1", "table-1"};
    return names;
}

Stiffness presetByName(const std::string& name) {
    if (name == "section-2.1") return Stiffness::section21();
    if (name == "table-1") return Stiffness::table1();
    std::string valid;
    for (const auto& n : presetNames()) valid += (valid.empty() ? "" : ", ") + n;
    throw UserError("unknown membrane preset '" + name + "' (valid: " + valid + ")");
}

MembraneParams makeParams(Stiffness reference, int n, Real r0, Real areaFraction) {
    RBCSPH_CHECK_GE(n, 3);
    RBCSPH_CHECK_GT(r0, 0.0);
    RBCSPH_CHECK_GT(areaFraction, 0.0);
    RBCSPH_CHECK_LE(areaFraction, 1.0);
    const Real l0 = chordLength(n, r0);
    const Real l0ref = chordLength(kPaperParticles, kPaperRadius);
    MembraneParams p;
    p.kl = reference.kl * l0 / l0ref;
    p.kb = reference.kb * l0ref / l0;
    p.ks = reference.ks;
    p.l0 = l0;
    p.se = areaFraction * std::numbers::pi * r0 * r0;
    return p;
}

MembraneParams MembraneParams::section21(int n, Real r0, Real areaFraction) {
    return makeParams(Stiffness::section21(), n, r0, areaFraction);
}

MembraneParams MembraneParams::table1(int n, Real r0, Real areaFraction) {
    return makeParams(Stiffness::table1(), n, r0, areaFraction);
}

}  // namespace rbcsph::membrane
