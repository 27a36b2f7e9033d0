#include "sph/fluid_forces.hpp"

#include <algorithm>
#include <array>
#include <chrono>
#include <cmath>
#include <utility>

#include "core/error.hpp"
#include "core/team.hpp"
#include "simd/chunks.hpp"
#include "sph/fluid_kernels.hpp"
#include "sph/viscosity_morris1997.hpp"

#if defined(_OPENMP)
#include <omp.h>
#endif

namespace rbcsph::sph {

namespace {

using kernels::PairInputs;
using kernels::RepRow;

/// Per i: its own quantities and its repulsion row.
struct PairI {
    Real x, y, vx, vy, vvx, vvy, m, pr, ir, mu;
    Real muMaterial;  ///< i's viscosity for the interface factor (mu is 0 when the loop has no viscous term)
    bool wall;
    const RepRow* rep;
};

constexpr auto kWall = static_cast<std::int32_t>(Phase::Wall);

/// Scalar reference of one particle's half-list pairs (any build; the vector loop's lanes in
/// the same formula).
template <bool Wrap>
void pairHalfScalar(const PairInputs& in, const PairI& pi, const neighbor::StripList::Batch* bt, std::uint32_t nb,
                    Real& drho, Real& ax, Real& ay) {
    Real sr = 0, sx = 0, sy = 0;
    for (std::uint32_t k = 0; k < nb; ++k)
        for (std::uint32_t lane = 0; lane < 8; ++lane) {
            if (!(bt[k].mask() >> lane & 1u)) continue;
            const std::uint32_t j = bt[k].index(lane);
            const bool jw = in.phase[j] == kWall;
            if (pi.wall && jw) continue;
            Real dx = pi.x - in.x[j];
            if constexpr (Wrap) dx -= in.lx * std::nearbyint(dx * in.invLx);
            const Real dy = pi.y - in.y[j];
            const Real r2 = dx * dx + dy * dy;
            if (!(r2 < in.rc2 && r2 > 0)) continue;
            const Real r = std::sqrt(r2);
            const Real q = r * in.invH;
            const Real F = q < 1.0 ? in.fInA + in.fInB * q : in.fOut * (2.0 - q) * (2.0 - q) / r;
            const Real C = F * ((pi.vx - in.vx[j]) * dx + (pi.vy - in.vy[j]) * dy);
            const Real P = F * (pi.pr + in.pr[j]);
            // Issue 14: times the interface factor s_ij (1 for equal viscosities; viscosity_morris1997.hpp).
            const Real V = F * r2 / (r2 + in.eta2) * pi.ir * (pi.mu * in.ir[j] + in.muIr[j]) *
                           interfaceViscosityFactor(pi.muMaterial, in.mu[j]);
            // The viscous term takes a wall's extrapolated velocity (Adami 2012).
            const Real tx = V * (pi.vvx - (jw ? in.wvx[j] : in.vx[j])) - P * dx;
            const Real ty = V * (pi.vvy - (jw ? in.wvy[j] : in.vy[j])) - P * dy;
            Real gi = 0, gj = 0;
            const auto b = static_cast<std::size_t>(in.phase[j]);
            if (r2 < pi.rep->r0sq[b]) {
                const Real s2 = pi.rep->r0sq[b] / r2, s4 = s2 * s2;
                const Real g = (s4 * s4 * s4 - s4) / r2;
                gi = pi.rep->D[b] * g;
                gj = pi.rep->Dj[b] * g;
            }
            const Real mj = in.m[j];
            sr += mj * C;
            sx += mj * tx + gi * dx;
            sy += mj * ty + gi * dy;
            if (!jw) {
                in.drho[j] += pi.m * C;
                in.ax[j] -= pi.m * tx + gj * dx;
                in.ay[j] -= pi.m * ty + gj * dy;
            }
        }
    drho = sr;
    ax = sx;
    ay = sy;
}

}  // namespace

FluidForces::FluidForces(FluidParams params, simd::Target target) : params_(params), kernel_(params.h) {
    // The pair loop takes one cut-off per phase pair for both directions.
    for (std::size_t a = 0; a < kPhaseCount; ++a)
        for (std::size_t b = 0; b < kPhaseCount; ++b)
            if (params_.repulsion[a][b].strength > 0 && params_.repulsion[b][a].strength > 0)
                RBCSPH_CHECK_EQ(params_.repulsion[a][b].r0, params_.repulsion[b][a].r0);
    setTarget(target);
}

void FluidForces::setTarget(simd::Target t) {
    target_ = simd::resolve(t);
    kernels_ = &kernels::fluidKernels(target_);
}

namespace {
kernels::ParticleArrays particleArrays(ParticleSet& ps, std::vector<Real>& ir, std::vector<Real>& pr,
                                       std::vector<Real>& muIr, bool viscousTerm) {
    return {ps.rho.data(), ps.rho0.data(), ps.mu.data(), ps.phase.data(), ps.p.data(), ir.data(), pr.data(),
            muIr.data(), ps.drho.data(), ps.ax.data(), ps.ay.data(), viscousTerm ? 1.0 : 0.0};
}
}  // namespace

void FluidForces::computePressure(ParticleSet& ps) const {
    const kernels::ParticleArrays a{ps.rho.data(), ps.rho0.data(), ps.mu.data(), ps.phase.data(), ps.p.data(),
                                    nullptr, nullptr, nullptr, nullptr, nullptr, nullptr};
    const Eos eos = params_.eos;
    const kernels::PressureKernel k = kernels_->pressure;
    simd::parallelChunks(ps.size(), [&](std::size_t b, std::size_t e) { k(a, eos, b, e); });
}

void FluidForces::computeRates(ParticleSet& ps, const neighbor::CellList& cells) {
    RBCSPH_CHECK_GE(cells.cutoff(), kernel_.support() * (1.0 - 1e-12));
    const std::size_t n = ps.size();
    pOverRho2_.resize(n);
    invRho_.resize(n);
    // Once per particle: p/rho^2, 1/rho (STYLE: EOS and 1/rho once per particle).
#pragma omp parallel for schedule(static) if (n >= kParallelMinParticles)
    for (std::size_t i = 0; i < n; ++i) {
        const Real ir = 1.0 / ps.rho[i];
        invRho_[i] = ir;
        pOverRho2_[i] = ps.p[i] * ir * ir;
    }
    const Real* mu = ps.mu.data();
    const Real viscous = params_.viscousTerm ? 1.0 : 0.0;  // issue 14: off when an implicit step takes it
    const Real* x = ps.x.data();
    const Real* y = ps.y.data();
    const Real* vx = ps.vx.data();
    const Real* vy = ps.vy.data();
    const Real* wvx = ps.wvx.data();
    const Real* wvy = ps.wvy.data();
    const Real* m = ps.mass.data();
    const std::int32_t* phase = ps.phase.data();
    const Real eta2 = params_.etaFactor * params_.h * params_.h;
    const auto wall = static_cast<std::int32_t>(Phase::Wall);
    const CubicSpline2D kern = kernel_;
    const auto repulsion = params_.repulsion;

#pragma omp parallel for schedule(static) if (n >= kParallelMinParticles)
    for (std::size_t i = 0; i < n; ++i) {
        if (phase[i] == wall) { ps.drho[i] = 0; ps.ax[i] = 0; ps.ay[i] = 0; continue; }
        const Real vxi = vx[i], vyi = vy[i];
        const Real pri = pOverRho2_[i], iri = invRho_[i], mui = mu[i];
        const auto& repRow = repulsion[static_cast<std::size_t>(phase[i])];
        Real drho = 0, axi = 0, ayi = 0;
        cells.forEachNeighbor(i, x, y, [&](std::uint32_t j, Real dx, Real dy, Real r2) {
            const Real r = std::sqrt(r2);
            const Real F = kern.gradFactor(r);  // grad_i W = F (dx, dy)
            const Real mj = m[j];
            const bool jw = phase[j] == wall;
            // Continuity: wall j moves with its prescribed velocity.
            const Real dvx = vxi - vx[j], dvy = vyi - vy[j];
            drho += mj * F * (dvx * dx + dvy * dy);
            // Pressure.
            const Real pterm = -mj * (pri + pOverRho2_[j]) * F;
            // Viscosity (Morris 1997): r_ij . grad W = F r^2; wall j uses its extrapolated velocity.
            const Real dvxv = jw ? vxi - wvx[j] : dvx;
            const Real dvyv = jw ? vyi - wvy[j] : dvy;
            const Real visc = mj * (mui + mu[j]) * F * r2 * iri * invRho_[j] / (r2 + eta2) *
                              interfaceViscosityFactor(mui, mu[j]) * viscous;  // issue 14
            axi += pterm * dx + visc * dvxv;
            ayi += pterm * dy + visc * dvyv;
            const RepulsionMonaghan1994& rep = repRow[static_cast<std::size_t>(phase[j])];
            if (rep.strength > 0) {
                const Real g = rep.factor(r2);
                axi += g * dx;
                ayi += g * dy;
            }
        });
        ps.drho[i] = drho;
        ps.ax[i] = axi;
        ps.ay[i] = ayi;
    }
}

void FluidForces::prepareList(const ParticleSet& ps, const neighbor::StripList& list) {
    using namespace kernels;
    RBCSPH_CHECK_GE(list.cutoff(), kernel_.support() * (1.0 - 1e-12));
    RBCSPH_CHECK_EQ(list.size(), ps.size());
    const std::size_t n = ps.size();
    for (auto* v : {&pOverRho2_, &invRho_, &muIr_}) v->resize(n);
    if (flagsGeneration_ == list.generation() && pairFlags_.size() == n && cacheLayout_ == kernels_->layout) return;
    pairFlags_.assign(n, 0);
    const auto& rep = params_.repulsion;
#pragma omp parallel for schedule(static) if (n >= kParallelMinParticles)
    for (std::size_t i = 0; i < n; ++i) {
        const auto a = static_cast<std::size_t>(ps.phase[i]);
        std::uint8_t f = list.nearEdge(i) ? kWrap : 0;
        if (ps.phase[i] == kWall) f |= kWalls;
        bool uniform = true;
        const auto* bt = list.batches(i);
        for (std::uint32_t k = 0; k < list.batchCount(i); ++k)
            for (std::uint32_t lane = 0; lane < 8; ++lane) {
                if (!(bt[k].mask() >> lane & 1u)) continue;
                const std::uint32_t j = bt[k].index(lane);
                const auto b = static_cast<std::size_t>(ps.phase[j]);
                if (ps.phase[j] == kWall) f |= kWalls;
                if (rep[a][b].strength > 0 || rep[b][a].strength > 0) f |= kRep;
                uniform = uniform && ps.mass[j] == ps.mass[i] && ps.mu[j] == ps.mu[i];
            }
        if (uniform && !(f & (kRep | kWalls))) f |= kUniform;
        pairFlags_[i] = f;
    }
    // The list's own batches are 8 lanes from lane 0 with masked access; any other layout gets
    // the same runs packed again (neighbor/batch_layout.hpp).
    const neighbor::BatchLayout layout = kernels_->layout;
    ownBatches_ = layout != neighbor::BatchLayout{8, false};
    if (ownBatches_) neighbor::packHalfList(list, layout, packed_);
    const std::uint32_t* start = ownBatches_ ? packed_.start.data() : list.batchStarts();
    // Each block's time until it is measured (the first call after a build): its batches + 1
    // at the last list's time per batch (or ~21 ns, a batch's time on the development machine).
    const std::size_t blocks = list.blockCount();
    double seconds = 0, batches = 0;
    for (std::size_t b = 0; b < blockCost_.size() && timingsSinceBuild_ > 0; ++b) seconds += blockCost_[b];
    batches = static_cast<double>(batchesCosted_);
    const double perBatch = seconds > 0 && batches > 0 ? seconds / batches : 21e-9;
    blockCost_.resize(blocks);
    timedCost_.assign(blocks, 0.0);
    lastTimed_.assign(blocks, 0.0);
    batchesCosted_ = 0;
    for (std::size_t b = 0; b < blocks; ++b) {
        const std::uint32_t nb = start[list.blockBegin(b + 1)] - start[list.blockBegin(b)] + 1;
        blockCost_[b] = perBatch * static_cast<double>(nb);
        batchesCosted_ += nb;
    }
    timingsSinceBuild_ = 0;
    blockDone_ = std::make_unique<std::atomic<std::uint64_t>[]>(blocks);  // zeros: below every epoch
    flagsGeneration_ = list.generation();
    cacheLayout_ = layout;
}

void FluidForces::computeRates(ParticleSet& ps, const neighbor::StripList& list,
                               const std::array<Vec2, kPhaseCount>& bodyForce) {
    prepareList(ps, list);
    const std::size_t n = ps.size();
    teamRegion(n >= kParallelMinParticles, [&] {
        // Once per particle: p/rho^2, 1/rho, mu/rho, so the loop holds no divisions; the rates
        // start from the body force. (forChunks ends with the team's barrier.)
        simd::forChunks(n, [&](std::size_t b, std::size_t e) { prepareRange(ps, bodyForce, false, b, e); });
        addPairSums(ps, list);
    });
}

void FluidForces::prepareRange(ParticleSet& ps, const std::array<Vec2, kPhaseCount>& bodyForce, bool withPressure,
                               std::size_t begin, std::size_t end) {
    using namespace kernels;
    std::array<Real, kPhaseCount> gx{}, gy{};
    for (std::size_t a = 0; a < kPhaseCount; ++a)
        if (static_cast<std::int32_t>(a) != kWall) { gx[a] = bodyForce[a].x; gy[a] = bodyForce[a].y; }
    kernels_->prepare(particleArrays(ps, invRho_, pOverRho2_, muIr_, params_.viscousTerm), params_.eos, gx, gy, withPressure, begin, end);
}

void FluidForces::addPairSums(ParticleSet& ps, const neighbor::StripList& list,
                              const std::function<void(std::size_t, std::size_t)>& beforePair, const SideTask* side) {
    using namespace kernels;
    RBCSPH_CHECK(flagsGeneration_ == list.generation() && pairFlags_.size() == ps.size());
    const CubicSpline2D& k = kernel_;
    const PairInputs in{ps.x.data(), ps.y.data(), ps.vx.data(), ps.vy.data(), ps.wvx.data(), ps.wvy.data(),
                        ps.mass.data(), pOverRho2_.data(), invRho_.data(), muIr_.data(), ps.mu.data(), ps.phase.data(),
                        ps.drho.data(), ps.ax.data(), ps.ay.data(),
                        list.cutoff() < k.support() ? list.cutoff() * list.cutoff() : k.support() * k.support(),
                        params_.etaFactor * params_.h * params_.h, k.invH, -3.0 * k.sigma * k.invH * k.invH,
                        2.25 * k.sigma * k.invH * k.invH, -0.75 * k.sigma * k.invH, list.box().lx(),
                        list.box().invLxImage(), shiftSums_.sx, shiftSums_.sy, k.sigma, shiftSums_.invWdx,
                        shiftSums_.R};
    const std::uint8_t shiftFlag = shiftSums_.sx != nullptr ? kShift : 0;
    const auto& rep = params_.repulsion;
    const bool scalar = scalarPairLoop_;
    std::array<RepRow, kPhaseCount> repRows;
    for (std::size_t a = 0; a < kPhaseCount; ++a)
        for (std::size_t b = 0; b < kPhaseCount; ++b) {
            repRows[a].D[b] = rep[a][b].strength;
            repRows[a].Dj[b] = rep[b][a].strength;
            const Real r0 = rep[a][b].strength > 0 ? rep[a][b].r0 : rep[b][a].r0;
            repRows[a].r0sq[b] = r0 * r0;
        }
    const neighbor::StripList::Batch* batches = ownBatches_ ? packed_.batches.data() : list.batches(0);
    const std::uint32_t* batchStart = ownBatches_ ? packed_.start.data() : list.batchStarts();
    const std::array<PairKernel, kVariants>& variants = kernels_->pair;
    // Particles [i0, i1) of one block: runs of one phase and one variant go to one call of the
    // vector loop; the scalar loop takes them one by one.
    const std::int32_t* phase = ps.phase.data();
    const Real viscousOn = params_.viscousTerm ? 1.0 : 0.0;  // issue 14
    auto block = [&](std::size_t i0, std::size_t i1) {
        for (std::size_t i = i0; i < i1;) {
            const std::uint8_t f = pairFlags_[i];
            std::size_t e = i + 1;
            while (e < i1 && pairFlags_[e] == f && phase[e] == phase[i] && ps.mu[e] == ps.mu[i]) ++e;
            const auto a = static_cast<std::size_t>(phase[i]);
            const bool wall = phase[i] == kWall;
            if (!scalar) {
                const PairRun run{i, e, batches + batchStart[i], batchStart, &repRows[a], ps.mu[i] * viscousOn, ps.mu[i],
                                  wall};
                variants[f | shiftFlag](in, run);
                i = e;
                continue;
            }
            for (; i < e; ++i) {
                const PairI pi{ps.x[i], ps.y[i], ps.vx[i], ps.vy[i], wall ? ps.wvx[i] : ps.vx[i],
                               wall ? ps.wvy[i] : ps.vy[i], ps.mass[i], pOverRho2_[i],
                               invRho_[i], ps.mu[i] * viscousOn, ps.mu[i], wall, &repRows[a]};
                Real drho = 0, ax = 0, ay = 0;
                const auto* bt = batches + batchStart[i];
                const std::uint32_t nb = batchStart[i + 1] - batchStart[i];
                if (f & kWrap) pairHalfScalar<true>(in, pi, bt, nb, drho, ax, ay);
                else pairHalfScalar<false>(in, pi, bt, nb, drho, ax, ay);
                if (!wall) {
                    ps.drho[i] += drho;
                    ps.ax[i] += ax;
                    ps.ay[i] += ay;
                }
            }
        }
    };
    // Blocks of strips in two colours: even ones first (each writes only itself and the next
    // block), then odd ones; inside a block, particles in index order. The order every sum is
    // made in is fixed by the list alone, not by the threads. An odd block b writes what even
    // blocks b - 1 and b + 1 wrote, so it waits for those two alone (their flags), not for the
    // whole first colour: no barrier between the colours, and the threads' shares need only be
    // equal over both colours together.
    const std::size_t blocks = list.blockCount();
    // Each thread takes a contiguous range of blocks of about equal time, as measured (below),
    // the side task's time counted on the first or the last thread's share. Contiguous ranges
    // keep a thread on its part of the domain in both colours, so the rates it writes stay in
    // its core's cache: giving the blocks largest first to the least loaded thread balanced the
    // shear case better but interleaved the threads' blocks, and at 20k each thread then ran
    // 1.3-1.6x slower per batch (measured per thread: the rates' cache lines crossed between the
    // cores at every colour). Which thread runs a block does not change any sum.
    std::size_t t = 0, nt = 1;
#if defined(_OPENMP)
    t = static_cast<std::size_t>(omp_get_thread_num());
    nt = static_cast<std::size_t>(omp_get_num_threads());
#endif
    const std::vector<double>& cost = blockCost_;
    double total = 0;
    for (std::size_t b = 0; b < blocks; ++b) total += cost[b];
    const double sideCost = side ? side->seconds : 0.0;
    const double share = (total + sideCost) / static_cast<double>(nt);
    // Block b goes to the thread whose share holds its middle, the side task's time counted
    // before the first block (thread 0 runs it) or after the last (the last thread does),
    // whichever leaves the busiest thread less to do. Every thread computes the same.
    auto ownerOf = [&](double middle) {
        const double q = share > 0 ? middle / share : 0.0;
        return q >= static_cast<double>(nt - 1) ? nt - 1 : static_cast<std::size_t>(q);
    };
    auto busiest = [&](bool front) {
        double before = front ? sideCost : 0.0, load = before, most = 0;
        std::size_t current = 0;
        for (std::size_t b = 0; b < blocks; ++b) {
            const std::size_t owner = ownerOf(before + 0.5 * cost[b]);
            before += cost[b];
            if (owner != current) {
                most = std::max(most, load);
                load = 0;
                current = owner;
            }
            load += cost[b];
        }
        if (!front) {
            if (current != nt - 1) {
                most = std::max(most, load);
                load = 0;
            }
            load += sideCost;
        }
        return std::max(most, load);
    };
    const bool sideFirst = side && nt > 1 && busiest(true) < busiest(false);
    // This thread's range [first, last).
    std::size_t first = blocks, last = blocks;
    double before = sideFirst ? sideCost : 0.0;
    for (std::size_t b = 0; b < blocks; ++b) {
        const std::size_t owner = ownerOf(before + 0.5 * cost[b]);
        before += cost[b];
        if (owner == t && first == blocks) first = b;
        if (owner > t) {
            last = b;
            break;
        }
    }
    if (first == blocks) last = blocks;  // no block of its own
    if (side && t == (sideFirst ? 0 : nt - 1)) side->run();
    // The blocks' times, measured now and then with more than one thread (the first two calls
    // after each build, then every kTimedEvery calls): the clock is read at each block's start
    // and end only in those calls.
    const bool timed = nt > 1 && (pairCalls_ % kTimedEvery == 0 || timingsSinceBuild_ < 2);
    const std::uint64_t epoch = pairEpoch_ + 1;
    auto measure = [&](std::size_t b, auto&& f) {
        if (!timed) return f();
        const auto t0 = std::chrono::steady_clock::now();
        f();
        const double s = std::chrono::duration<double>(std::chrono::steady_clock::now() - t0).count();
        timedCost_[b] = s;
    };
    auto evenBlock = [&](std::size_t b) {
        measure(b, [&] {
            if (beforePair) beforePair(list.blockBegin(b), list.blockBegin(std::min(b + 2, blocks)));
            block(list.blockBegin(b), list.blockBegin(b + 1));
        });
        blockDone_[b].store(epoch, std::memory_order_release);
    };
    auto oddBlock = [&](std::size_t b) {
        waitFor(b - 1, epoch);
        if (b + 1 < blocks) waitFor(b + 1, epoch);
        measure(b, [&] { block(list.blockBegin(b), list.blockBegin(b + 1)); });
    };
    if (first < last) {
        // The first colour: the range's end blocks first (the neighbouring threads' odd blocks
        // wait for them), then the others.
        const std::size_t lastEven = (last - 1) % 2 == 0 ? last - 1 : last - 2;
        const std::size_t firstEven = first % 2 == 0 ? first : first + 1;
        if (firstEven < last) evenBlock(firstEven);
        if (lastEven != firstEven && lastEven < last && lastEven > first) evenBlock(lastEven);
        for (std::size_t b = firstEven + 2; b < lastEven; b += 2) evenBlock(b);
        // The second colour: the odd blocks that wait for a neighbour's even block last.
        const bool waitsBelow = first % 2 == 1, waitsAbove = (last - 1) % 2 == 1 && last < blocks;
        for (std::size_t b = first % 2 == 1 ? first + 2 : first + 1; b < last; b += 2)
            if (!(waitsAbove && b == last - 1)) oddBlock(b);
        if (waitsBelow) oddBlock(first);
        if (waitsAbove && last - 1 != first) oddBlock(last - 1);
    }
    teamBarrier();
#pragma omp master
    {
        // Read again only after the caller's next barrier or the region's end.
        ++pairEpoch_;
        ++pairCalls_;
        if (timed) {
            // The lesser of a block's last two times: a block takes microseconds, and one that
            // the host preempted (or a thread's wait for another) must not set the shares.
            for (std::size_t b = 0; b < blocks; ++b) {
                blockCost_[b] = timingsSinceBuild_ > 0 ? std::min(lastTimed_[b], timedCost_[b]) : timedCost_[b];
                lastTimed_[b] = timedCost_[b];
            }
            ++timingsSinceBuild_;
        }
    }
}

void FluidForces::waitFor(std::size_t b, std::uint64_t epoch) const {
    // A short spin (the neighbour's block is usually done or nearly), then yielding the core.
    int threads = 1;
#if defined(_OPENMP)
    threads = omp_get_num_threads();
#endif
    spinUntil(threads, [&] { return blockDone_[b].load(std::memory_order_acquire) >= epoch; });
}

}  // namespace rbcsph::sph
