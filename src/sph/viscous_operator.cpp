#include "sph/viscous_operator.hpp"

#include <cmath>

#include "core/error.hpp"
#include "sph/viscosity_morris1997.hpp"

#if defined(_OPENMP)
#include <omp.h>
#endif

namespace rbcsph::sph {

namespace {
constexpr auto kWallPhase = static_cast<std::int32_t>(Phase::Wall);
constexpr Real kAbsoluteFloor = 1e-9;

/// init(i) for every i in [0, n), then row(i) for every particle, blocks of the list's strips
/// coloured: even blocks at the same time, then odd ones, each block's rows in index order
/// (a row of block b writes only blocks b and b + 1). Each thread takes a contiguous share of a
/// colour's blocks of about equal work, as FluidForces does; which thread runs a block changes
/// no sum.
template <class Init, class Row>
void colouredRows(const neighbor::StripList& list, const std::vector<std::size_t>& work, std::size_t n, Init&& init,
                  Row&& row) {
    const std::size_t blocks = list.blockCount();
#pragma omp parallel if (n >= kViscousParallelMinParticles)
    {
        std::size_t t = 0, nt = 1;
#if defined(_OPENMP)
        t = static_cast<std::size_t>(omp_get_thread_num());
        nt = static_cast<std::size_t>(omp_get_num_threads());
#endif
#pragma omp for schedule(static)
        for (std::size_t i = 0; i < n; ++i) init(i);
        for (std::size_t colour = 0; colour < 2; ++colour) {
            std::size_t total = 0;
            for (std::size_t b = colour; b < blocks; b += 2) total += work[b];
            std::size_t before = 0;
            for (std::size_t b = colour; b < blocks; b += 2) {
                const std::size_t owner = (2 * before + work[b]) * nt / (2 * total);
                before += work[b];
                if (owner != t) continue;
                for (std::size_t i = list.blockBegin(b); i < list.blockBegin(b + 1); ++i) row(i);
            }
#pragma omp barrier
        }
    }
}
}  // namespace

void ViscousOperator::refreshCandidates(const ParticleSet& ps, const neighbor::StripList& list) {
    // Once per list build: each row's half-list candidates, in the list's order, as fluid pairs
    // and fluid-wall pairs (wall-wall pairs take no part).
    const std::size_t n = ps.size();
    candStart_.assign(n + 1, 0);
    wallCandStart_.assign(n + 1, 0);
    cand_.clear();
    candRow_.clear();
    wallCand_.clear();
    for (std::size_t i = 0; i < n; ++i) {
        candStart_[i] = static_cast<std::uint32_t>(cand_.size());
        wallCandStart_[i] = static_cast<std::uint32_t>(wallCand_.size());
        const bool wi = ps.phase[i] == kWallPhase;
        const neighbor::StripList::Batch* bt = list.batches(i);
        for (std::uint32_t k = 0; k < list.batchCount(i); ++k)
            for (std::uint32_t lane = 0; lane < 8; ++lane) {
                if (!(bt[k].mask() >> lane & 1u)) continue;
                const std::uint32_t j = bt[k].index(lane);
                const bool wj = ps.phase[j] == kWallPhase;
                if (wi && wj) continue;
                if (wi || wj) {
                    wallCand_.push_back(j);
                    continue;
                }
                cand_.push_back(j);
                candRow_.push_back(static_cast<std::uint32_t>(i));
            }
    }
    candStart_[n] = static_cast<std::uint32_t>(cand_.size());
    wallCandStart_[n] = static_cast<std::uint32_t>(wallCand_.size());
    candW_.resize(cand_.size());
    wallW_.resize(wallCand_.size());
    blockWork_.resize(list.blockCount());
    for (std::size_t b = 0; b < blockWork_.size(); ++b)
        blockWork_[b] = candStart_[list.blockBegin(b + 1)] - candStart_[list.blockBegin(b)] + 1;
    generation_ = list.generation();
}

void ViscousOperator::assemble(const ParticleSet& ps, const neighbor::StripList& list, const CubicSpline2D& kernel,
                               Real eta2, Real dt, const Real* lagVx, const Real* lagVy) {
    RBCSPH_CHECK_EQ(list.size(), ps.size());
    RBCSPH_CHECK_GE(list.cutoff(), kernel.support() * (1.0 - 1e-12));
    const std::size_t n = ps.size();
    if (generation_ != list.generation() || candStart_.size() != n + 1) refreshCandidates(ps, list);
    if (lagVx == nullptr) lagVx = ps.vx.data();
    if (lagVy == nullptr) lagVy = ps.vy.data();
    n_ = n;
    list_ = &list;
    diag_.resize(n);
    wallRhs_.assign(2 * n, 0.0);
    wall_.resize(n);
    invRho_.resize(n);
    for (auto* v : {&sumW_, &sumVx_, &sumVy_}) v->resize(n);
    const Real rc = list.cutoff() < kernel.support() ? list.cutoff() : kernel.support();
    const Real rc2 = rc * rc;
    const Box& box = list.box();
    const Real invLxImage = box.invLxImage();
    const Real lx = box.lx();
    invLxOf_.resize(n);  // 1/lx where a particle needs the minimum image, else 0
    for (std::size_t i = 0; i < n; ++i) invLxOf_[i] = list.nearEdge(i) ? invLxImage : 0.0;
    const Real* x = ps.x.data();
    const Real* y = ps.y.data();
    const Real* m = ps.mass.data();
    const Real* mu = ps.mu.data();
    const Real* vx = ps.vx.data();
    const Real* vy = ps.vy.data();
    const std::int32_t* phase = ps.phase.data();
    Real* diag = diag_.data();
    Real* rhs = wallRhs_.data();  // interleaved: x and y of particle i at 2i, 2i + 1
    Real* sW = sumW_.data();
    Real* sVx = sumVx_.data();
    Real* sVy = sumVy_.data();
    const std::uint8_t* wallOf = wall_.data();
    const Real* ir = invRho_.data();
    // A fluid-wall pair enters the diagonal with this factor (WallCoupling).
    const Real wallDiag = wallCoupling_ == WallCoupling::SplitDiagonal ? 2.0 : 1.0;
    {
        const Real* __restrict rho = ps.rho.data();
        const Real* __restrict ms = m;
        const std::int32_t* __restrict ph = phase;
        std::uint8_t* __restrict wl = wall_.data();
        Real* __restrict irw = invRho_.data();
        Real* __restrict dg = diag;
        Real* __restrict s0 = sW;
        Real* __restrict s1 = sVx;
        Real* __restrict s2 = sVy;
#pragma omp parallel for simd schedule(static) if (n >= kViscousParallelMinParticles)
        for (std::size_t i = 0; i < n; ++i) {
            const bool wall = ph[i] == kWallPhase;
            wl[i] = wall ? 1 : 0;
            irw[i] = 1.0 / rho[i];
            dg[i] = wall ? 1.0 : ms[i];
            s0[i] = s1[i] = s2[i] = 0;
        }
    }
    // Pass 1a: the weight w = dt m_i m_j k_ij of every fluid candidate (0 for those out of
    // reach), one long loop over all of them (each row has only ~10: too short for vectors):
    // no branches, GCC vectorises it (with the square root that sets no errno,
    // src/CMakeLists.txt). Per pair one square root and one division: 1/(r (r^2 + eta^2)) gives
    // both 1/r and 1/(r^2 + eta^2).
    {
        const std::size_t K = cand_.size();
        const std::uint32_t* __restrict ci = candRow_.data();
        const std::uint32_t* __restrict cj = cand_.data();
        const Real* __restrict xs = x;
        const Real* __restrict ys = y;
        const Real* __restrict ms = m;
        const Real* __restrict mus = mu;
        const Real* __restrict irs = invRho_.data();
        const Real* __restrict invLxOf = invLxOf_.data();
        Real* __restrict cw = candW_.data();
        const CubicSpline2D kern = kernel;
        const Real safe2 = kern.h * kern.h, period = lx, cut2 = rc2, e2 = eta2, step = dt;
#pragma omp parallel for simd schedule(static) if (K >= 8 * kViscousParallelMinParticles)
        for (std::size_t k = 0; k < K; ++k) {
            const std::uint32_t i = ci[k], j = cj[k];
            Real dx = xs[i] - xs[j];
            dx -= period * std::nearbyint(dx * invLxOf[i]);
            const Real dy = ys[i] - ys[j];
            const Real r2 = dx * dx + dy * dy;
            const bool valid = (r2 < cut2) & (r2 > 0);
            const Real rs2 = valid ? r2 : safe2;  // a harmless distance for the candidates out of reach
            const Real r = std::sqrt(rs2);
            const Real e = rs2 + e2;
            const Real inv = 1.0 / (r * e);  // 1/r = e inv, 1/(r^2 + eta^2) = r inv
            const Real F = kern.gradFactorInside(r, e * inv);
            const Real w = step * ms[i] * ms[j] *
                           morrisViscousCoefficientInv<false>(F, rs2, r * inv, mus[i], mus[j], irs[i], irs[j]);
            cw[k] = valid ? w : 0.0;
        }
    }
    // Pass 1b (rows, coloured): the diagonal, the fluid-wall weights and each wall's kernel sums
    // of the lagged fluid velocities. (The fluid candidates are ~99 % pairs in reach: the
    // product reads candW_ as it is, zeros included.)
    auto weights = [&](std::size_t i) {
        const bool wi = wallOf[i] != 0;
        const Real invLx = list.nearEdge(i) ? invLxImage : 0.0;
        if (!wi) {
            Real di = 0;
            for (std::uint32_t k = candStart_[i]; k < candStart_[i + 1]; ++k) {
                const Real w = candW_[k];
                di += w;
                diag[cand_[k]] += w;
            }
            diag[i] += di;
        }
        Real dw = 0, swi = 0, svxi = 0, svyi = 0;
        for (std::uint32_t k = wallCandStart_[i]; k < wallCandStart_[i + 1]; ++k) {
            const std::uint32_t j = wallCand_[k];
            Real dx = x[i] - x[j];
            dx -= lx * std::nearbyint(dx * invLx);
            const Real dy = y[i] - y[j];
            const Real r2 = dx * dx + dy * dy;
            if (!(r2 < rc2 && r2 > 0)) {
                wallW_[k] = 0;
                continue;
            }
            const Real r = std::sqrt(r2);
            const Real F = kernel.gradFactor(r);
            const Real w = dt * m[i] * m[j] * morrisViscousCoefficient(F, r2, eta2, mu[i], mu[j], ir[i], ir[j]);
            const Real W = kernel.value(r);
            wallW_[k] = w;
            if (!wi) {  // i fluid, j wall
                dw += wallDiag * w;
                sW[j] += W;
                sVx[j] += W * lagVx[i];
                sVy[j] += W * lagVy[i];
            } else {  // i wall, j fluid
                diag[j] += wallDiag * w;
                swi += W;
                svxi += W * lagVx[j];
                svyi += W * lagVy[j];
            }
        }
        if (wi) {
            sW[i] += swi;
            sVx[i] += svxi;
            sVy[i] += svyi;
        } else {
            diag[i] += dw;
        }
    };
    colouredRows(list, blockWork_, n, [](std::size_t) {}, weights);
    // Each wall's fluid average <v>_w of the lagged velocities (Adami 2012: v~_w = 2 v_w - <v>_w).
    for (std::size_t w = 0; w < n; ++w)
        if (wallOf[w] != 0 && sW[w] > 0) {
            sVx[w] /= sW[w];
            sVy[w] /= sW[w];
        }
    // Pass 2: the walls' part of b, sum_w w_fw (2 v_w - <v>_w) (Lagged) or
    // sum_w w_fw (2 v_w - <v>_w + v_f^lag) (SplitDiagonal: 2 w_fw on the diagonal).
    const Real own = wallCoupling_ == WallCoupling::SplitDiagonal ? 1.0 : 0.0;
    auto walls = [&](std::size_t i) {
        const bool wi = wallOf[i] != 0;
        Real bx = 0, by = 0;
        for (std::uint32_t k = wallCandStart_[i]; k < wallCandStart_[i + 1]; ++k) {
            if (wallW_[k] == 0) continue;
            const std::uint32_t j = wallCand_[k];
            const std::size_t wl = wi ? i : j, f = wi ? j : i;
            const Real cx = wallW_[k] * (2.0 * vx[wl] - sVx[wl] + own * lagVx[f]);
            const Real cy = wallW_[k] * (2.0 * vy[wl] - sVy[wl] + own * lagVy[f]);
            if (wi) {
                rhs[2 * j] += cx;
                rhs[2 * j + 1] += cy;
            } else {
                bx += cx;
                by += cy;
            }
        }
        if (!wi) {
            rhs[2 * i] += bx;
            rhs[2 * i + 1] += by;
        }
    };
    colouredRows(list, blockWork_, n, [](std::size_t) {}, walls);
}

void ViscousOperator::apply(std::span<const Real> xs, std::span<Real> ys) {
    RBCSPH_CHECK_EQ(xs.size(), 2 * n_);
    RBCSPH_CHECK_EQ(ys.size(), 2 * n_);
    const std::size_t n = n_;
    const Real* __restrict x = xs.data();
    Real* __restrict y = ys.data();
    const Real* __restrict diag = diag_.data();
    const std::uint32_t* __restrict start = candStart_.data();
    const std::uint32_t* __restrict col = cand_.data();
    const Real* __restrict w = candW_.data();
    const neighbor::StripList& list = *list_;
    auto init = [&](std::size_t i) {
        y[2 * i] = diag[i] * x[2 * i];
        y[2 * i + 1] = diag[i] * x[2 * i + 1];
    };
    // Row i: y_i -= sum_j w_ij x_j, and y_j -= w_ij x_i for each pair of the row (j > i).
    auto row = [&](std::size_t i) {
        // Local copies (a pointer captured by reference is reloaded each iteration).
        const Real* __restrict px = x;
        Real* __restrict py = y;
        const std::uint32_t* __restrict cj = col;
        const Real* __restrict wj = w;
        const Real xi = px[2 * i], yi = px[2 * i + 1];
        Real sx = 0, sy = 0;
        for (std::uint32_t k = start[i]; k < start[i + 1]; ++k) {
            const std::uint32_t j = cj[k];
            const Real wk = wj[k];
            sx += wk * px[2 * j];
            sy += wk * px[2 * j + 1];
            py[2 * j] -= wk * xi;
            py[2 * j + 1] -= wk * yi;
        }
        py[2 * i] -= sx;
        py[2 * i + 1] -= sy;
    };
    colouredRows(list, blockWork_, n, init, row);
}

void ViscousOperator::diagonal(std::span<Real> d) const {
    RBCSPH_CHECK_EQ(d.size(), 2 * n_);
    for (std::size_t i = 0; i < n_; ++i) d[2 * i] = d[2 * i + 1] = diag_[i];
}

std::size_t ViscousOperator::pairCount() const {
    std::size_t c = 0;
    for (Real w : candW_) c += w != 0 ? 1 : 0;
    return c;
}

solver::CgStats ImplicitViscosity::step(ParticleSet& ps, const neighbor::StripList& list, const CubicSpline2D& kernel,
                                        Real eta2, Real dt, const solver::CgSettings& settings, Real lagged,
                                        const Real* lagVx, const Real* lagVy) {
    op_.assemble(ps, list, kernel, eta2, dt, lagVx, lagVy);
    const std::size_t n = ps.size();
    b_.resize(2 * n);
    x_.resize(2 * n);
    d_.resize(2 * n);
    const std::vector<Real>& wr = op_.wallRhs();
    const Real back = lagged * dt;
    // v* (the kicks' velocity less the lagged viscous half-kick) into x_, for S v*.
    for (std::size_t i = 0; i < n; ++i) {
        const bool wall = ps.phase[i] == kWallPhase;
        const Real vx = wall ? 0.0 : ps.vx[i] - back * ps.avx[i], vy = wall ? 0.0 : ps.vy[i] - back * ps.avy[i];
        if (!wall) {
            ps.vx[i] = vx;
            ps.vy[i] = vy;
        }
        x_[2 * i] = vx;
        x_[2 * i + 1] = vy;
    }
    // The system for the viscous increment d = v^{n+1} - v*: S d = b - S v* (= the walls' terms
    // minus dt M K v*), from the warm start d0 = dt a_v. Its tolerance is relative to that
    // right-hand side, the size of the step's viscous change (not to m v*, which would let a
    // slowly relaxing flow stall at an error of tolerance x its relaxation time in steps).
    sv_.resize(2 * n);
    op_.apply(x_, sv_);
    for (std::size_t i = 0; i < n; ++i) {
        const bool wall = ps.phase[i] == kWallPhase;
        b_[2 * i] = wall ? 0.0 : ps.mass[i] * x_[2 * i] + wr[2 * i] - sv_[2 * i];
        b_[2 * i + 1] = wall ? 0.0 : ps.mass[i] * x_[2 * i + 1] + wr[2 * i + 1] - sv_[2 * i + 1];
        d_[2 * i] = wall ? 0.0 : dt * ps.avx[i];
        d_[2 * i + 1] = wall ? 0.0 : dt * ps.avy[i];
    }
    // The floor: a residual below kAbsoluteFloor ||M v*|| stops the solve even where the
    // increment's right-hand side is round-off (a steady flow); the error it lets through is at
    // most that times the flow's relaxation time in steps (~50-250 here), 1e-7 of the flow.
    Real mv2 = 0;
    for (std::size_t i = 0; i < n; ++i) mv2 += ps.mass[i] * ps.mass[i] * (x_[2 * i] * x_[2 * i] + x_[2 * i + 1] * x_[2 * i + 1]);
    solver::CgSettings cg = settings;
    cg.absoluteResidual = kAbsoluteFloor * std::sqrt(mv2);
    const solver::CgStats st = solver::solveCg(op_, b_, d_, cg, work_);
    const Real invDt = 1.0 / dt;
    for (std::size_t i = 0; i < n; ++i) {
        if (ps.phase[i] == kWallPhase) continue;
        ps.avx[i] = d_[2 * i] * invDt;
        ps.avy[i] = d_[2 * i + 1] * invDt;
        ps.vx[i] += d_[2 * i];
        ps.vy[i] += d_[2 * i + 1];
    }
    return st;
}

}  // namespace rbcsph::sph
