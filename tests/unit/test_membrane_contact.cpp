// Contact between cells (issue 13): coupling::MembraneContact, the repulsion between membrane
// particles of different cells. Two rings driven into each other with only their membrane
// forces and the contact (no fluid: the contact alone must stop them) never cross, and without
// the contact they do (the control); the pair forces are equal and opposite (total momentum
// kept to round-off); the sums do not depend on the particles' order in memory (bit for bit);
// a ring's own particles never repel each other.
#include <gtest/gtest.h>

#include <algorithm>
#include <cstdio>
#include <cmath>
#include <numeric>
#include <optional>
#include <vector>

#include "core/box.hpp"
#include "core/particles.hpp"
#include "coupling/membrane_contact.hpp"
#include "coupling/membrane_forces.hpp"
#include "membrane/membrane_params.hpp"

using namespace rbcsph;

namespace {
constexpr std::size_t kRing = 88;
constexpr Real kRadius = 1.5e-6;  // m
constexpr Real kDx = 0.2e-6;      // m, the contact distance r0 (one spacing)
constexpr Real kMass = 1098.0 * kDx * kDx;  // kg/m, a membrane particle at dx = 0.2 um

struct TwoRings {
    Box box{-10e-6, 10e-6, -10e-6, 10e-6};
    ParticleSet ps;
    std::vector<std::uint32_t> indexOfId;

    /// Ring 0 centred at (-d/2, 0) moving at +u, ring 1 at (+d/2, 0) moving at -u.
    TwoRings(Real d, Real u) {
        for (int c = 0; c < 2; ++c)
            for (std::size_t k = 0; k < kRing; ++k) {
                const Real t = 2 * M_PI * static_cast<Real>(k) / static_cast<Real>(kRing);
                ParticleInit p;
                p.r = {(c == 0 ? -0.5 : 0.5) * d + kRadius * std::cos(t), kRadius * std::sin(t)};
                p.v = {c == 0 ? u : -u, 0.0};
                p.rho = p.rho0 = 1098;
                p.mass = kMass;
                p.phase = Phase::Membrane;
                p.cell = c;
                p.id = static_cast<std::int64_t>(ps.size());
                indexOfId.push_back(static_cast<std::uint32_t>(ps.add(p)));
            }
    }
};

coupling::MembraneContact contactOf(Real strength) {
    return coupling::MembraneContact({{0, kRing}, {static_cast<std::int64_t>(kRing), kRing}}, {strength, kDx});
}

bool springsCross(Vec2 p, Vec2 q, Vec2 r, Vec2 t) {
    auto o = [](Vec2 a, Vec2 b, Vec2 c) { return cross(b - a, c - a); };
    return (o(p, q, r) > 0) != (o(p, q, t) > 0) && (o(r, t, p) > 0) != (o(r, t, q) > 0);
}

/// Leapfrog (kick-drift-kick) of the two rings under their membrane forces and the contact
/// `strength`; the smallest distance between particles of different rings over the run, and
/// whether any spring of one ring crossed a spring of the other.
struct Outcome {
    Real closest = 1;
    bool crossed = false;
    std::size_t maxContacts = 0;
};
Outcome collide(Real strength, int steps) {
    TwoRings s(2 * kRadius + 2 * kDx, 0.1);  // gap 0.4 um, closing at 0.2 m/s
    const auto params = membrane::makeParams(membrane::Stiffness::section21(), kRing, kRadius, 1.0);
    std::vector<std::unique_ptr<ForceTerm>> terms;
    terms.push_back(std::make_unique<coupling::MembraneForces>(
        std::vector<coupling::MembraneForces::Ring>{{params, 0, kRing}, {params, kRing, kRing}}));
    auto contact = std::make_unique<coupling::MembraneContact>(contactOf(strength));
    auto* c = contact.get();
    terms.push_back(std::move(contact));
    const Real dt = 0.5 * terms[0]->stableTimeStep(s.ps);
    auto forces = [&] {
        std::fill(s.ps.ax.begin(), s.ps.ax.end(), 0.0);
        std::fill(s.ps.ay.begin(), s.ps.ay.end(), 0.0);
        ForceContext ctx{s.ps, s.box, s.indexOfId, 0.0};
        for (auto& t : terms) t->addForces(ctx);
    };
    Outcome out;
    forces();
    for (int n = 0; n < steps; ++n) {
        for (std::size_t i = 0; i < s.ps.size(); ++i) {
            s.ps.vx[i] += 0.5 * dt * s.ps.ax[i];
            s.ps.vy[i] += 0.5 * dt * s.ps.ay[i];
            s.ps.x[i] += dt * s.ps.vx[i];
            s.ps.y[i] += dt * s.ps.vy[i];
        }
        forces();
        for (std::size_t i = 0; i < s.ps.size(); ++i) {
            s.ps.vx[i] += 0.5 * dt * s.ps.ax[i];
            s.ps.vy[i] += 0.5 * dt * s.ps.ay[i];
        }
        out.maxContacts = std::max(out.maxContacts, c->contacts());
        for (std::size_t a = 0; a < kRing; ++a)
            for (std::size_t b = kRing; b < 2 * kRing; ++b) {
                const Vec2 pa = s.ps.pos(a), pb = s.ps.pos(b);
                out.closest = std::min(out.closest, norm(pa - pb));
                const std::size_t a1 = (a + 1) % kRing, b1 = kRing + (b - kRing + 1) % kRing;
                out.crossed = out.crossed || springsCross(pa, s.ps.pos(a1), pb, s.ps.pos(b1));
            }
    }
    return out;
}
}  // namespace

TEST(MembraneContact, TwoRingsDrivenIntoEachOtherDoNotCross) {
    // Closing at 0.2 m/s (100 times the cell cases' plate speeds) from a gap of 0.4 um: they
    // meet after 2 us. 6,000 steps of half the membrane's stable step (~0.9 ns here) run
    // ~5.4 us, long enough to meet and press. D = 0.45 m^2/s^2 is c^2 of the cell cases
    // (c = 0.67 m/s, docs/equations.md section 9).
    const Outcome with = collide(0.45, 6000);
    EXPECT_GT(with.maxContacts, 0u) << "the rings never came within the contact distance";
    EXPECT_FALSE(with.crossed);
    std::printf("closest approach %.3f r0, at most %zu pairs in contact\n", with.closest / kDx, with.maxContacts);
    // The barrier (r0/r)^12 holds them near r0: measured 0.936 r0 (14 pairs in contact at most).
    EXPECT_GT(with.closest, 0.8 * kDx);
    // Control: without the contact the same rings pass through each other.
    const Outcome without = collide(0.0, 6000);
    EXPECT_TRUE(without.crossed);
}

TEST(MembraneContact, PairForcesAreEqualAndOppositeAndOwnRingsAreIgnored) {
    // Rings 0.1 um apart (half the contact distance): many pairs in contact.
    TwoRings s(2 * kRadius + 0.1e-6, 0.0);
    s.ps.mass[3] = 2 * kMass;  // unequal masses: forces still equal and opposite
    auto c = contactOf(0.45);
    ForceContext ctx{s.ps, s.box, s.indexOfId, 0.0};
    c.addForces(ctx);
    EXPECT_GT(c.contacts(), 0u);
    Real fx = 0, fy = 0, scale = 0;
    for (std::size_t i = 0; i < s.ps.size(); ++i) {
        fx += s.ps.mass[i] * s.ps.ax[i];
        fy += s.ps.mass[i] * s.ps.ay[i];
        scale = std::max(scale, s.ps.mass[i] * std::hypot(s.ps.ax[i], s.ps.ay[i]));
    }
    // Round-off of ~100 pair forces of size `scale`: 1e-13 of it.
    EXPECT_LT(std::fabs(fx), 1e-13 * scale);
    EXPECT_LT(std::fabs(fy), 1e-13 * scale);
    // Ring 0 is pushed to -x, ring 1 to +x.
    Real f0 = 0, f1 = 0;
    for (std::size_t i = 0; i < kRing; ++i) { f0 += s.ps.mass[i] * s.ps.ax[i]; f1 += s.ps.mass[i + kRing] * s.ps.ax[i + kRing]; }
    EXPECT_LT(f0, 0);
    EXPECT_GT(f1, 0);
    // One ring alone (its neighbours 0.107 um apart, inside r0): no force at all.
    TwoRings one(2 * kRadius + 0.1e-6, 0.0);
    coupling::MembraneContact self({{0, kRing}}, {0.45, kDx});
    ForceContext c1{one.ps, one.box, one.indexOfId, 0.0};
    self.addForces(c1);
    EXPECT_EQ(self.contacts(), 0u);
    for (std::size_t i = 0; i < one.ps.size(); ++i) EXPECT_EQ(one.ps.ax[i], 0.0);
}

TEST(MembraneContact, SumsDoNotDependOnTheParticlesOrder) {
    // Across the periodic seam too: the rings meet at x = 10 um = -10 um.
    TwoRings a(2 * kRadius + 0.1e-6, 0.0);
    for (std::size_t i = 0; i < a.ps.size(); ++i) a.ps.x[i] = a.box.wrapX(a.ps.x[i] + 10e-6);
    TwoRings b = a;
    std::vector<std::uint32_t> order(b.ps.size());
    std::iota(order.begin(), order.end(), 0u);
    std::reverse(order.begin(), order.end());
    std::rotate(order.begin(), order.begin() + 37, order.end());
    b.ps.permute(order);
    for (std::size_t i = 0; i < b.ps.size(); ++i) b.indexOfId[static_cast<std::size_t>(b.ps.id[i])] = static_cast<std::uint32_t>(i);
    auto ca = contactOf(0.45), cb = contactOf(0.45);
    ForceContext xa{a.ps, a.box, a.indexOfId, 0.0}, xb{b.ps, b.box, b.indexOfId, 0.0};
    ca.addForces(xa);
    cb.addForces(xb);
    EXPECT_GT(ca.contacts(), 0u);
    EXPECT_EQ(ca.contacts(), cb.contacts());
    for (std::size_t id = 0; id < a.ps.size(); ++id) {
        EXPECT_EQ(a.ps.ax[a.indexOfId[id]], b.ps.ax[b.indexOfId[id]]) << id;
        EXPECT_EQ(a.ps.ay[a.indexOfId[id]], b.ps.ay[b.indexOfId[id]]) << id;
    }
}
