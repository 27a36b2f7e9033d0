#include "sph/viscous_operator.hpp"

#include <algorithm>
#include <cmath>

#include "core/error.hpp"
#include "core/team.hpp"

namespace rbcsph::sph {

namespace {
constexpr auto kWallPhase = static_cast<std::int32_t>(Phase::Wall);
constexpr Real kAbsoluteFloor = 1e-9;
/// Rows per work item of the row loops (any split gives the same results: each row is computed
/// from its own entries alone).
constexpr std::size_t kRowsPerItem = 256;

/// f(begin, end) over [0, n) in items of kRowsPerItem rows, shared out between the team's
/// threads (core/team.hpp), with the barrier at its end.
template <class F>
void forRows(std::size_t n, F&& f) {
    const std::size_t items = (n + kRowsPerItem - 1) / kRowsPerItem;
    teamFor(items, [&](std::size_t c) { f(c * kRowsPerItem, std::min(n, (c + 1) * kRowsPerItem)); });
}

/// Compressed rows from the (row, partner, slot) triples that `pairs(add)` gives, twice (once to
/// count, once to fill, in the same order).
template <class Pairs>
void buildRows(std::size_t n, std::vector<std::uint32_t>& start, std::vector<std::uint32_t>& col,
               std::vector<std::uint32_t>& slot, Pairs&& pairs) {
    start.assign(n + 1, 0);
    pairs([&](std::uint32_t i, std::uint32_t, std::uint32_t) { ++start[i + 1]; });
    for (std::size_t i = 0; i < n; ++i) start[i + 1] += start[i];
    col.resize(start[n]);
    slot.resize(start[n]);
    std::vector<std::uint32_t> next(start.begin(), start.end() - 1);
    pairs([&](std::uint32_t i, std::uint32_t j, std::uint32_t k) {
        col[next[i]] = j;
        slot[next[i]++] = k;
    });
}
}  // namespace

void ViscousOperator::setTarget(simd::Target t) {
    target_ = simd::resolve(t);
    kernels_ = &viscous::viscousKernels(target_);
    generation_ = ~std::uint64_t{0};  // the slots are the target's layout's
}

void ViscousOperator::refreshRows(const ParticleSet& ps, const neighbor::StripList& list) {
    // Once per list build: the half list in the target's layout, and the rows: each pair of it
    // (fluid-fluid, fluid-wall; wall-wall pairs take no part) in both of its rows, as its
    // partner and the slot of its weight.
    const std::size_t n = ps.size();
    const neighbor::BatchLayout layout = kernels_->layout;
    ownBatches_ = layout != neighbor::BatchLayout{8, false};
    if (ownBatches_) neighbor::packHalfList(list, layout, packed_);
    const neighbor::StripList::Batch* batches = ownBatches_ ? packed_.batches.data() : list.batches(0);
    const std::uint32_t* start = ownBatches_ ? packed_.start.data() : list.batchStarts();
    const std::uint32_t lanes = layout.lanes;
    const std::int32_t* phase = ps.phase.data();
    auto halfList = [&](auto&& fluidPair, auto&& wallPair) {
        for (std::size_t i = 0; i < n; ++i) {
            const bool wi = phase[i] == kWallPhase;
            for (std::uint32_t b = start[i]; b < start[i + 1]; ++b)
                for (std::uint32_t lane = 0; lane < lanes; ++lane) {
                    if (!(batches[b].mask() >> lane & 1u)) continue;
                    const std::uint32_t j = batches[b].index(lane), k = b * lanes + lane;
                    const bool wj = phase[j] == kWallPhase;
                    if (wi && wj) continue;
                    if (wi || wj) wallPair(static_cast<std::uint32_t>(i), j, k);
                    else fluidPair(static_cast<std::uint32_t>(i), j, k);
                }
        }
    };
    auto none = [](std::uint32_t, std::uint32_t, std::uint32_t) {};
    halfPairs_ = 0;
    halfList([&](std::uint32_t, std::uint32_t, std::uint32_t) { ++halfPairs_; }, none);
    buildRows(n, fluidStart_, fluidCol_, fluidSlot_, [&](auto&& add) {
        halfList([&](std::uint32_t i, std::uint32_t j, std::uint32_t k) { add(i, j, k), add(j, i, k); }, none);
    });
    buildRows(n, wallStart_, wallCol_, wallSlot_, [&](auto&& add) {
        halfList(none, [&](std::uint32_t i, std::uint32_t j, std::uint32_t k) { add(i, j, k), add(j, i, k); });
    });
    const std::size_t slots = static_cast<std::size_t>(start[n]) * lanes;
    for (auto* v : {&slotW_, &slotWallK_}) v->resize(slots);
    w_.resize(fluidCol_.size());
    // Each particle's flags for the slot kernel: minimum images, and whether every candidate
    // has its mass and viscosity (materials do not change: once per list build).
    flags_.resize(n);
    for (std::size_t i = 0; i < n; ++i) {
        bool uniform = true;
        for (std::uint32_t b = start[i]; b < start[i + 1] && uniform; ++b)
            for (std::uint32_t lane = 0; lane < lanes; ++lane) {
                if (!(batches[b].mask() >> lane & 1u)) continue;
                const std::uint32_t j = batches[b].index(lane);
                uniform = uniform && ps.mass[j] == ps.mass[i] && ps.mu[j] == ps.mu[i];
            }
        flags_[i] = static_cast<std::uint8_t>((list.nearEdge(i) ? viscous::kSlotWrap : 0) |
                                              (uniform ? viscous::kSlotUniform : 0));
    }
    batches_ = batches;
    batchStart_ = start;
    generation_ = list.generation();
}

void ViscousOperator::assemble(const ParticleSet& ps, const neighbor::StripList& list, const CubicSpline2D& kernel,
                               Real eta2, Real dt, const Real* lagVx, const Real* lagVy) {
    RBCSPH_CHECK_EQ(list.size(), ps.size());
    RBCSPH_CHECK_GE(list.cutoff(), kernel.support() * (1.0 - 1e-12));
    asTeam(ps.size() >= kViscousParallelMinParticles, [&] {
        assembleTeam(ps, list, kernel, eta2, dt, lagVx, lagVy);
        return 0;
    });
}

void ViscousOperator::assembleTeam(const ParticleSet& ps, const neighbor::StripList& list, const CubicSpline2D& kernel,
                                   Real eta2, Real dt, const Real* lagVx, const Real* lagVy) {
    const std::size_t n = ps.size();
    teamSingle([&] {
        if (generation_ != list.generation() || fluidStart_.size() != n + 1) refreshRows(ps, list);
        if (!ownBatches_) batches_ = list.batches(0), batchStart_ = list.batchStarts();  // the list may have moved
        n_ = n;
        diag_.resize(n);
        wallRhs_.resize(2 * n);
        invRho_.resize(n);
        avgVx_.resize(n);
        avgVy_.resize(n);
    });
    if (lagVx == nullptr) lagVx = ps.vx.data();
    if (lagVy == nullptr) lagVy = ps.vy.data();
    forRows(n, [&](std::size_t b, std::size_t e) {
        const Real* __restrict rho = ps.rho.data();
        Real* __restrict irw = invRho_.data();
        for (std::size_t i = b; i < e; ++i) {
            irw[i] = 1.0 / rho[i];
            avgVx_[i] = avgVy_[i] = 0;
        }
    });
    // The pair weights, slot by slot (sph/viscous_kernels.cpp).
    const Real rc = list.cutoff() < kernel.support() ? list.cutoff() : kernel.support();
    const viscous::SlotInputs in{ps.x.data(), ps.y.data(), ps.mass.data(), ps.mu.data(), invRho_.data(),
                                 ps.phase.data(), batches_, batchStart_, rc * rc, eta2, dt, list.box().lx(),
                                 list.box().invLxImage(), kernel, slotW_.data(), slotWallK_.data()};
    const viscous::SlotKernel slotKernel = kernels_->slots;
    const std::uint8_t* flags = flags_.data();
    forRows(n, [&](std::size_t b, std::size_t e) { slotKernel(in, flags, b, e); });
    // The rows, each from its own entries in their order. First each wall's fluid average
    // <v>_w of the lagged velocities (Adami 2012: v~_w = 2 v_w - <v>_w) ...
    const std::int32_t* phase = ps.phase.data();
    forRows(n, [&](std::size_t b, std::size_t e) {
        for (std::size_t i = b; i < e; ++i) {
            if (phase[i] != kWallPhase) continue;
            Real sw = 0, svx = 0, svy = 0;
            for (std::uint32_t q = wallStart_[i]; q < wallStart_[i + 1]; ++q) {
                const Real W = slotWallK_[wallSlot_[q]];
                const std::uint32_t f = wallCol_[q];
                sw += W;
                svx += W * lagVx[f];
                svy += W * lagVy[f];
            }
            if (sw > 0) {
                avgVx_[i] = svx / sw;
                avgVy_[i] = svy / sw;
            }
        }
    });
    // ... then the fluid rows: their weights in row order (the product's entries), the diagonal
    // m_i + sum_j w_ij + (1 or 2) sum_w w_iw (WallCoupling) and the walls' part of b,
    // sum_w w_iw (2 v_w - <v>_w) (Lagged) or sum_w w_iw (2 v_w - <v>_w + v_i^lag) (SplitDiagonal).
    const bool split = wallCoupling_ == WallCoupling::SplitDiagonal;
    const Real wallDiag = split ? 2.0 : 1.0, own = split ? 1.0 : 0.0;
    const Real* vx = ps.vx.data();
    const Real* vy = ps.vy.data();
    const Real* m = ps.mass.data();
    forRows(n, [&](std::size_t b, std::size_t e) {
        Real* __restrict w = w_.data();
        const Real* __restrict sfw = slotW_.data();
        const std::uint32_t* __restrict fs = fluidSlot_.data();
        for (std::size_t i = b; i < e; ++i) {
            if (phase[i] == kWallPhase) {
                diag_[i] = 1.0;
                wallRhs_[2 * i] = wallRhs_[2 * i + 1] = 0.0;
                continue;
            }
            Real s[4] = {0, 0, 0, 0};  // four sums in turn (the additions' latency)
            for (std::uint32_t q = fluidStart_[i], u = 0; q < fluidStart_[i + 1]; ++q, u = (u + 1) & 3u) {
                w[q] = sfw[fs[q]];
                s[u] += w[q];
            }
            Real dw = 0, bx = 0, by = 0;
            for (std::uint32_t q = wallStart_[i]; q < wallStart_[i + 1]; ++q) {
                const Real ww = slotW_[wallSlot_[q]];
                const std::uint32_t wl = wallCol_[q];
                dw += ww;
                bx += ww * (2.0 * vx[wl] - avgVx_[wl] + own * lagVx[i]);
                by += ww * (2.0 * vy[wl] - avgVy_[wl] + own * lagVy[i]);
            }
            diag_[i] = m[i] + ((s[0] + s[1]) + (s[2] + s[3])) + wallDiag * dw;
            wallRhs_[2 * i] = bx;
            wallRhs_[2 * i + 1] = by;
        }
    });
}

void ViscousOperator::apply(std::span<const Real> xs, std::span<Real> ys) {
    RBCSPH_CHECK_EQ(xs.size(), 2 * n_);
    RBCSPH_CHECK_EQ(ys.size(), 2 * n_);
    const viscous::ApplyKernel kernel = kernels_->apply;
    const viscous::Rows rows{fluidStart_.data(), fluidCol_.data(), w_.data(), diag_.data()};
    asTeam(n_ >= kViscousParallelMinParticles, [&] {
        forRows(n_, [&](std::size_t b, std::size_t e) { kernel(rows, xs.data(), ys.data(), b, e); });
        return 0;
    });
}

void ViscousOperator::applyTwo(std::span<const Real> x1, std::span<Real> y1, std::span<const Real> x2,
                               std::span<Real> y2) {
    asTeam(n_ >= kViscousParallelMinParticles, [&] {
        applyTwoTeam(x1, y1, x2, y2);
        return 0;
    });
}

void ViscousOperator::applyTwoTeam(std::span<const Real> x1, std::span<Real> y1, std::span<const Real> x2,
                                   std::span<Real> y2) {
    for (std::size_t s : {x1.size(), y1.size(), x2.size(), y2.size()}) RBCSPH_CHECK_EQ(s, 2 * n_);
    const viscous::ApplyTwoKernel kernel = kernels_->applyTwo;
    const viscous::Rows rows{fluidStart_.data(), fluidCol_.data(), w_.data(), diag_.data()};
    forRows(n_, [&](std::size_t b, std::size_t e) { kernel(rows, x1.data(), y1.data(), x2.data(), y2.data(), b, e); });
}

void ViscousOperator::diagonal(std::span<Real> d) const {
    RBCSPH_CHECK_EQ(d.size(), 2 * n_);
    asTeam(n_ >= kViscousParallelMinParticles, [&] {
        forRows(n_, [&](std::size_t b, std::size_t e) {
            for (std::size_t i = b; i < e; ++i) d[2 * i] = d[2 * i + 1] = diag_[i];
        });
        return 0;
    });
}

std::size_t ViscousOperator::pairCount() const {
    std::size_t c = 0;
    for (Real w : w_) c += w != 0 ? 1 : 0;
    return c / 2;  // each pair in both its rows
}

solver::CgStats ImplicitViscosity::step(ParticleSet& ps, const neighbor::StripList& list, const CubicSpline2D& kernel,
                                        Real eta2, Real dt, const solver::CgSettings& settings, Real lagged,
                                        const Real* lagVx, const Real* lagVy) {
    return asTeam(ps.size() >= kViscousParallelMinParticles,
                  [&] { return stepTeam(ps, list, kernel, eta2, dt, settings, lagged, lagVx, lagVy); });
}

solver::CgStats ImplicitViscosity::stepTeam(ParticleSet& ps, const neighbor::StripList& list,
                                            const CubicSpline2D& kernel, Real eta2, Real dt,
                                            const solver::CgSettings& settings, Real lagged, const Real* lagVx,
                                            const Real* lagVy) {
    op_.assembleTeam(ps, list, kernel, eta2, dt, lagVx, lagVy);
    const std::size_t n = ps.size();
    const std::size_t chunks = (n + kRowsPerItem - 1) / kRowsPerItem;
    teamSingle([&] {
        for (auto* v : {&b_, &x_, &d_, &sv_, &sd_, &r0_}) v->resize(2 * n);
        mvPartials_.resize(chunks);
    });
    const std::vector<Real>& wr = op_.wallRhs();
    const Real back = lagged * dt;
    // v* (the kicks' velocity less the lagged viscous half-kick) into x_, for S v*; the warm
    // start d0 = dt a_v.
    const std::int32_t* phase = ps.phase.data();
    forRows(n, [&](std::size_t b, std::size_t e) {
        for (std::size_t i = b; i < e; ++i) {
            const bool wall = phase[i] == kWallPhase;
            const Real vx = wall ? 0.0 : ps.vx[i] - back * ps.avx[i], vy = wall ? 0.0 : ps.vy[i] - back * ps.avy[i];
            if (!wall) {
                ps.vx[i] = vx;
                ps.vy[i] = vy;
            }
            x_[2 * i] = vx;
            x_[2 * i + 1] = vy;
            d_[2 * i] = wall ? 0.0 : dt * ps.avx[i];
            d_[2 * i + 1] = wall ? 0.0 : dt * ps.avy[i];
        }
    });
    // The system for the viscous increment d = v^{n+1} - v*: S d = b - S v* (= the walls' terms
    // minus dt M K v*), from the warm start d0. Its tolerance is relative to that right-hand
    // side, the size of the step's viscous change (not to m v*, which would let a slowly
    // relaxing flow stall at an error of tolerance x its relaxation time in steps). S v* and
    // S d0 in one pass; the solve starts from r0 = b - S d0.
    op_.applyTwoTeam(x_, sv_, d_, sd_);
    // The floor: a residual below kAbsoluteFloor ||M v*|| stops the solve even where the
    // increment's right-hand side is round-off (a steady flow); the error it lets through is at
    // most that times the flow's relaxation time in steps (~50-250 here), 1e-7 of the flow.
    // ||M v*||^2 in fixed chunks (each summed in index order, the chunks in order).
    Real* mvp = mvPartials_.data();
    forRows(n, [&](std::size_t b, std::size_t e) {
        Real mv2 = 0;
        for (std::size_t i = b; i < e; ++i) {
            const bool wall = phase[i] == kWallPhase;
            b_[2 * i] = wall ? 0.0 : ps.mass[i] * x_[2 * i] + wr[2 * i] - sv_[2 * i];
            b_[2 * i + 1] = wall ? 0.0 : ps.mass[i] * x_[2 * i + 1] + wr[2 * i + 1] - sv_[2 * i + 1];
            r0_[2 * i] = b_[2 * i] - sd_[2 * i];
            r0_[2 * i + 1] = b_[2 * i + 1] - sd_[2 * i + 1];
            mv2 += ps.mass[i] * ps.mass[i] * (x_[2 * i] * x_[2 * i] + x_[2 * i + 1] * x_[2 * i + 1]);
        }
        mvp[b / kRowsPerItem] = mv2;
    });
    Real mv2 = 0;
    for (std::size_t c = 0; c < chunks; ++c) mv2 += mvp[c];
    solver::CgSettings cg = settings;
    cg.absoluteResidual = kAbsoluteFloor * std::sqrt(mv2);
    const solver::CgStats st = solver::solveCg(op_, b_, d_, cg, work_, r0_);
    const Real invDt = 1.0 / dt;
    forRows(n, [&](std::size_t b, std::size_t e) {
        for (std::size_t i = b; i < e; ++i) {
            if (phase[i] == kWallPhase) continue;
            ps.avx[i] = d_[2 * i] * invDt;
            ps.avy[i] = d_[2 * i + 1] * invDt;
            ps.vx[i] += d_[2 * i];
            ps.vy[i] += d_[2 * i + 1];
        }
    });
    return st;
}

}  // namespace rbcsph::sph
