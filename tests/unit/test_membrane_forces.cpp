// The membrane forces of all cells in one pass (issue 13): coupling::MembraneForces. Rings of
// different sizes and constants, one across the periodic seam, in a particle set shuffled with
// plasma between them: each particle's acceleration is, bit for bit, what the ring it belongs
// to gives alone (membrane::addForces on gatherRing's positions, F/m added to ax, ay: the
// arithmetic of the one term per cell it replaces), whatever the order of the rings; each
// ring's energies and clamp count are its own; the stable step is the smallest over the rings.
#include <gtest/gtest.h>

#include <algorithm>
#include <cmath>
#include <limits>
#include <numbers>
#include <random>
#include <vector>

#include "core/box.hpp"
#include "core/force_term.hpp"
#include "core/particles.hpp"
#include "coupling/membrane_forces.hpp"
#include "membrane/membrane_params.hpp"
#include "membrane/ring_energy.hpp"

using namespace rbcsph;
using coupling::MembraneForces;

namespace {

constexpr Real kDx = 0.2e-6;  // m, a cell case's spacing

/// Three rings (88, 40 and 60 particles; section 2.1, ten times stiffer, table 1), the first
/// across the periodic seam at x = 10 um, their points jittered so that every term acts, with
/// plasma particles after them; then every particle shuffled (indexOfId kept) and ax, ay set
/// to a body force, as the step leaves them before the force terms.
struct Rings {
    Box box{-10e-6, 10e-6, -10e-6, 10e-6, true};
    ParticleSet ps;
    std::vector<std::uint32_t> indexOfId;
    std::vector<MembraneForces::Ring> rings;

    Rings() {
        std::mt19937_64 rng(13);
        std::uniform_real_distribution<Real> jitter(-0.1 * kDx, 0.1 * kDx);
        struct Spec {
            std::size_t n;
            Real radius, cx, cy, rho;
            membrane::Stiffness stiffness;
            Real scale;
        };
        const Spec specs[] = {{88, 2.8e-6, 9.5e-6, 0.0, 1098, membrane::Stiffness::section21(), 1},
                              {40, 1.3e-6, -4e-6, 5e-6, 1050, membrane::Stiffness::section21(), 10},
                              {60, 1.9e-6, -3e-6, -5e-6, 1200, membrane::Stiffness::table1(), 1}};
        std::int64_t id = 0;
        int cell = 0;
        for (const Spec& s : specs) {
            auto params = membrane::makeParams(s.stiffness, static_cast<int>(s.n), s.radius, 0.6);
            params.kl *= s.scale;
            params.kb *= s.scale;
            params.ks *= s.scale;
            rings.push_back({params, id, s.n});
            for (std::size_t k = 0; k < s.n; ++k) {
                const Real t = 2 * std::numbers::pi * static_cast<Real>(k) / static_cast<Real>(s.n);
                ParticleInit p;
                p.r = {box.wrapX(s.cx + s.radius * std::cos(t) + jitter(rng)), s.cy + s.radius * std::sin(t) + jitter(rng)};
                p.rho = p.rho0 = s.rho;
                p.mass = s.rho * kDx * kDx;
                p.phase = Phase::Membrane;
                p.cell = cell;
                p.id = id++;
                ps.add(p);
            }
            ++cell;
        }
        for (int k = 0; k < 50; ++k) {
            ParticleInit p;
            p.r = {-9e-6 + 0.3e-6 * k, 9e-6};
            p.rho = p.rho0 = 1025;
            p.mass = 1025 * kDx * kDx;
            p.phase = Phase::Plasma;
            p.cell = -1;
            p.id = id++;
            ps.add(p);
        }
        std::vector<std::uint32_t> order(ps.size());
        for (std::size_t i = 0; i < order.size(); ++i) order[i] = static_cast<std::uint32_t>(i);
        std::shuffle(order.begin(), order.end(), rng);
        ps.permute(order);
        indexOfId.assign(ps.size(), 0);
        for (std::size_t i = 0; i < ps.size(); ++i) indexOfId[static_cast<std::size_t>(ps.id[i])] = static_cast<std::uint32_t>(i);
        for (std::size_t i = 0; i < ps.size(); ++i) {
            ps.ax[i] = 58.6;
            ps.ay[i] = -1.5 * static_cast<Real>(i % 7);
        }
    }

    ForceContext context() { return {ps, box, indexOfId, 0.0}; }
};

/// The reference: ring by ring on its own, gathered by gatherRing, F/m added per particle (the
/// arithmetic of the one MembraneForce term per cell before the single pass).
void addRingByRing(const Rings& s, ParticleSet& ps) {
    std::vector<Vec2> ring, forces;
    for (const auto& r : s.rings) {
        gatherRing(ps, s.box, s.indexOfId, r.firstId, r.n, ring);
        forces.assign(r.n, Vec2{});
        membrane::addForces(ring, r.params, forces);
        for (std::size_t k = 0; k < r.n; ++k) {
            const std::uint32_t i = s.indexOfId[static_cast<std::size_t>(r.firstId) + k];
            ps.ax[i] += forces[k].x / ps.mass[i];
            ps.ay[i] += forces[k].y / ps.mass[i];
        }
    }
}

}  // namespace

TEST(MembraneForces, EachParticleGetsItsOwnRingsForceBitForBit) {
    Rings s;
    ParticleSet ref = s.ps;
    addRingByRing(s, ref);
    MembraneForces term(s.rings);
    term.addForces(s.context());
    std::size_t changed = 0;
    for (std::size_t i = 0; i < s.ps.size(); ++i) {
        // Exact (0 ulp): the same operations in the same order for every particle.
        EXPECT_EQ(s.ps.ax[i], ref.ax[i]) << "particle " << i << " (id " << s.ps.id[i] << ")";
        EXPECT_EQ(s.ps.ay[i], ref.ay[i]) << "particle " << i << " (id " << s.ps.id[i] << ")";
        if (s.ps.phaseOf(i) == Phase::Membrane && s.ps.ax[i] != 58.6) ++changed;
    }
    EXPECT_GT(changed, s.ps.count(Phase::Membrane) / 2);  // the jittered rings are not at rest
}

TEST(MembraneForces, TheOrderOfTheRingsDoesNotMatter) {
    Rings a, b;
    MembraneForces forward(a.rings);
    std::vector<MembraneForces::Ring> reversed(b.rings.rbegin(), b.rings.rend());
    MembraneForces backward(reversed);
    forward.addForces(a.context());
    backward.addForces(b.context());
    for (std::size_t i = 0; i < a.ps.size(); ++i) {
        EXPECT_EQ(a.ps.ax[i], b.ps.ax[i]);  // exact: the rings share no particle
        EXPECT_EQ(a.ps.ay[i], b.ps.ay[i]);
    }
    for (std::size_t k = 0; k < 3; ++k) EXPECT_EQ(forward.energies(k).total(), backward.energies(2 - k).total());
}

TEST(MembraneForces, EnergiesClampCountsAndNetForcePerRing) {
    Rings s;
    std::fill(s.ps.ax.begin(), s.ps.ax.end(), 0.0);
    std::fill(s.ps.ay.begin(), s.ps.ay.end(), 0.0);
    MembraneForces term(s.rings);
    term.setClampedAnglesTotal(1, 5);  // as on resume
    term.addForces(s.context());
    term.addForces(s.context());
    std::vector<Vec2> ring;
    for (std::size_t k = 0; k < term.ringCount(); ++k) {
        const auto& r = term.ring(k);
        gatherRing(s.ps, s.box, s.indexOfId, r.firstId, r.n, ring);
        const membrane::Energies e = membrane::computeEnergies(ring, term.params(k));
        // computeEnergies runs the same loop without forces: the energies exactly equal.
        EXPECT_EQ(term.energies(k).stretch, e.stretch);
        EXPECT_EQ(term.energies(k).bend, e.bend);
        EXPECT_EQ(term.energies(k).area, e.area);
        EXPECT_GT(e.total(), 0);
        // No angle is near a hairpin: the counts are what was set.
        EXPECT_EQ(term.clampedAnglesTotal(k), k == 1 ? 5 : 0);
        // F = -grad E of a translation-invariant energy: zero net force on each ring (round-off
        // of 1e-12 of the sum of the force magnitudes; the two evaluations added 2 F / m).
        Real fx = 0, fy = 0, scale = 0;
        for (std::size_t j = 0; j < r.n; ++j) {
            const std::uint32_t i = s.indexOfId[static_cast<std::size_t>(r.firstId) + j];
            const Real ax = s.ps.ax[i], ay = s.ps.ay[i];
            fx += ax * s.ps.mass[i];
            fy += ay * s.ps.mass[i];
            scale += std::hypot(ax, ay) * s.ps.mass[i];
        }
        EXPECT_LT(std::hypot(fx, fy), 1e-12 * scale) << "ring " << k;
    }
}

TEST(MembraneForces, StableStepIsTheSmallestOverTheRings) {
    Rings s;
    MembraneForces term(s.rings);
    Real smallest = std::numeric_limits<Real>::infinity();
    for (std::size_t k = 0; k < term.ringCount(); ++k) smallest = std::min(smallest, term.stableTimeStep(s.ps, k));
    EXPECT_EQ(term.stableTimeStep(s.ps), smallest);
    // Each ring alone: 0.5 / sqrt(lambda_max / m_min), m_min the lightest membrane particle
    // (1050 dx^2, ring 1's).
    const Real mmin = 1050 * kDx * kDx;
    for (std::size_t k = 0; k < term.ringCount(); ++k) {
        const Real expected = 0.5 / std::sqrt(coupling::membraneStiffnessMax(term.params(k), term.ring(k).n) / mmin);
        EXPECT_NEAR(term.stableTimeStep(s.ps, k), expected, 1e-14 * expected);
    }
    // The same ring ten times stiffer: its limit sqrt(10) smaller (lambda_max is linear in Kl,
    // Kb, Ks; round-off 1e-12).
    auto params = s.rings[1].params;
    params.kl /= 10;
    params.kb /= 10;
    params.ks /= 10;
    MembraneForces soft({{params, s.rings[1].firstId, s.rings[1].n}});
    EXPECT_NEAR(soft.stableTimeStep(s.ps) / term.stableTimeStep(s.ps, 1), std::sqrt(10.0), 1e-12);
}
