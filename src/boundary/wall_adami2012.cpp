#include "boundary/wall_adami2012.hpp"

#include <algorithm>
#include <cmath>
#include <utility>

#include "boundary/wall_kernels.hpp"
#include "core/error.hpp"
#include "core/team.hpp"
#include "neighbor/batch_layout.hpp"

namespace rbcsph::boundary {

namespace {
/// p, rho and the extrapolated velocity of wall w from its sums (see the header).
void setWallState(ParticleSet& ps, std::size_t w, Real sw, Real svx, Real svy, Real sp, const sph::Eos& eos) {
    const Real rho0w = ps.rho0[w];
    if (sw > 0) {
        const Real pw = sp / sw;
        ps.p[w] = pw;
        ps.rho[w] = eos.density(pw, rho0w);
        ps.wvx[w] = 2.0 * ps.vx[w] - svx / sw;
        ps.wvy[w] = 2.0 * ps.vy[w] - svy / sw;
    } else {
        ps.p[w] = eos.background;
        ps.rho[w] = rho0w;
        ps.wvx[w] = ps.vx[w];
        ps.wvy[w] = ps.vy[w];
    }
}

/// The reference wall loop over `Neighbours::forEachNeighbor` (a CellList).
template <class Neighbours>
void updateWalls(ParticleSet& ps, const Neighbours& cells, const sph::FluidForces& fluid,
                 const std::array<Vec2, kPhaseCount>& bodyForce);
}  // namespace

void updateWallsAdami2012(ParticleSet& ps, const neighbor::CellList& cells, const sph::FluidForces& fluid,
                          const std::array<Vec2, kPhaseCount>& bodyForce) {
    updateWalls(ps, cells, fluid, bodyForce);
}

void WallsAdami2012::refresh(const ParticleSet& ps, const neighbor::StripList& list) {
    const std::size_t n = ps.size();
    const auto wall = static_cast<std::int32_t>(Phase::Wall);
    reached_.clear();
    alone_.clear();
    batchStart_.assign(1, 0);
    batches_.clear();
    wrap_.clear();
    std::vector<neighbor::StripList::Range> runs;
    for (std::size_t w = 0; w < n; ++w) {
        if (ps.phase[w] != wall) continue;
        // The wall's candidates cut into runs of consecutive fluid indices.
        runs.clear();
        const auto* rg = list.ranges(w);
        for (std::uint32_t r = 0; r < list.rangeCount(w); ++r)
            for (std::uint32_t j = rg[r].begin; j < rg[r].end;) {
                if (ps.phase[j] == wall) { ++j; continue; }
                const std::uint32_t b = j;
                while (j < rg[r].end && ps.phase[j] != wall) ++j;
                runs.push_back({b, j});
            }
        if (runs.empty()) {
            alone_.push_back(static_cast<std::uint32_t>(w));
            continue;
        }
        reached_.push_back(static_cast<std::uint32_t>(w));
        wrap_.push_back(list.nearEdge(w) ? 1 : 0);
        neighbor::packRunsFor(layout_, runs.data(), runs.size(), static_cast<std::uint32_t>(n),
                              [&](const neighbor::StripList::Batch& bt) { batches_.push_back(bt); });
        batchStart_.push_back(static_cast<std::uint32_t>(batches_.size()));
    }
    generation_ = list.generation();
    size_ = n;
    batchesLayout_ = layout_;
}

void WallsAdami2012::setTarget(simd::Target t) {
    target_ = simd::resolve(t);
    layout_ = kernels::wallKernels(target_).layout;
}

namespace {
/// The four sums of one wall particle over its fluid candidates: sum W, sum v_f W (x, y),
/// sum (p_f + rho_f g_f . r_wf) W over those within the support. Scalar reference.
template <bool Wrap>
void wallSumsScalar(const ParticleSet& ps, std::size_t w, const neighbor::StripList::Batch* bt, std::uint32_t nb,
                    Real rc2, Real lx, const sph::CubicSpline2D& k, const std::array<Vec2, kPhaseCount>& g, Real& sw,
                    Real& svx, Real& svy, Real& sp) {
    for (std::uint32_t b = 0; b < nb; ++b)
        for (std::uint32_t lane = 0; lane < 8; ++lane) {
            if (!(bt[b].mask() >> lane & 1u)) continue;
            const std::uint32_t f = bt[b].index(lane);
            Real dx = ps.x[w] - ps.x[f];
            if constexpr (Wrap) dx -= lx * std::nearbyint(dx / lx);
            const Real dy = ps.y[w] - ps.y[f];
            const Real r2 = dx * dx + dy * dy;
            if (!(r2 < rc2 && r2 > 0)) continue;
            const Real W = k.value(std::sqrt(r2));
            const Vec2 gf = g[static_cast<std::size_t>(ps.phase[f])];
            sw += W;
            svx += ps.vx[f] * W;
            svy += ps.vy[f] * W;
            sp += (ps.p[f] + ps.rho[f] * (gf.x * dx + gf.y * dy)) * W;
        }
}

}  // namespace

void WallsAdami2012::prepareList(const ParticleSet& ps, const neighbor::StripList& list) {
    RBCSPH_CHECK_EQ(list.size(), ps.size());
    if (generation_ != list.generation() || size_ != ps.size() || batchesLayout_ != layout_) refresh(ps, list);
    sums_.resize(reached_.size());
}

void WallsAdami2012::updateReached(ParticleSet& ps, const neighbor::StripList& list, const sph::FluidForces& fluid,
                                   const std::array<Vec2, kPhaseCount>& bodyForce, std::size_t kb, std::size_t ke) {
    const auto& kern = fluid.kernel();
    const auto& eos = fluid.params().eos;
    const Real rc = list.cutoff() < kern.support() ? list.cutoff() : kern.support();
    const Real lx = list.box().lx();
    kernels::WallSums* out = sums_.data();
    if (!scalar_) {
        kernels::WallInputs in{ps.x.data(), ps.y.data(), ps.vx.data(), ps.vy.data(), ps.p.data(), ps.rho.data(),
                               ps.phase.data(), rc * rc, lx, list.box().invLxImage(), kern, {}, {}};
        for (std::size_t a = 0; a < kPhaseCount; ++a) {
            in.gx[a] = bodyForce[a].x;
            in.gy[a] = bodyForce[a].y;
        }
        const kernels::WallBatches wb{reached_.data(), batchStart_.data(), batches_.data(), wrap_.data()};
        kernels::wallKernels(target_).sums(in, wb, kb, ke, out);
    } else {
        for (std::size_t k = kb; k < ke; ++k) {
            const std::size_t w = reached_[k];
            const auto* bt = batches_.data() + batchStart_[k];
            const std::uint32_t nb = batchStart_[k + 1] - batchStart_[k];
            kernels::WallSums& s = out[k];
            s = {};
            if (wrap_[k]) wallSumsScalar<true>(ps, w, bt, nb, rc * rc, lx, kern, bodyForce, s.w, s.vx, s.vy, s.p);
            else wallSumsScalar<false>(ps, w, bt, nb, rc * rc, lx, kern, bodyForce, s.w, s.vx, s.vy, s.p);
        }
    }
    for (std::size_t k = kb; k < ke; ++k) setWallState(ps, reached_[k], out[k].w, out[k].vx, out[k].vy, out[k].p, eos);
}

void WallsAdami2012::update(ParticleSet& ps, const neighbor::StripList& list, const sph::FluidForces& fluid,
                            const std::array<Vec2, kPhaseCount>& bodyForce) {
    prepareList(ps, list);
    const std::size_t chunks = (reached_.size() + kWallChunk - 1) / kWallChunk;
#pragma omp parallel for schedule(static) if (ps.size() >= kParallelMinParticles)
    for (std::size_t c = 0; c < chunks; ++c)
        updateReached(ps, list, fluid, bodyForce, c * kWallChunk, std::min(reached_.size(), (c + 1) * kWallChunk));
    for (std::uint32_t w : alone_) setWallState(ps, w, 0, 0, 0, 0, fluid.params().eos);
}

namespace {
/// fluid.prepareRange over walls[kb, ke), in runs of consecutive indices.
void prepareWalls(ParticleSet& ps, sph::FluidForces& fluid, const std::array<Vec2, kPhaseCount>& bodyForce,
                  const std::vector<std::uint32_t>& walls, std::size_t kb, std::size_t ke) {
    for (std::size_t k = kb; k < ke;) {
        std::size_t e = k + 1;
        while (e < ke && walls[e] == walls[e - 1] + 1) ++e;
        fluid.prepareRange(ps, bodyForce, false, walls[k], walls[e - 1] + 1);
        k = e;
    }
}
}  // namespace

void WallsAdami2012::updateShared(ParticleSet& ps, const neighbor::StripList& list, sph::FluidForces& fluid,
                                  const std::array<Vec2, kPhaseCount>& bodyForce) {
    RBCSPH_CHECK(generation_ == list.generation() && size_ == ps.size() && sums_.size() == reached_.size());
    // The pair loop's per-particle quantities of the walls just updated are refreshed with
    // them (fluid.prepareRange: the same operations, so the same values, whatever the range).
    const std::size_t chunks = (reached_.size() + kWallChunk - 1) / kWallChunk;
#pragma omp for schedule(static) nowait
    for (std::size_t c = 0; c < chunks; ++c) {
        const std::size_t kb = c * kWallChunk, ke = std::min(reached_.size(), kb + kWallChunk);
        updateReached(ps, list, fluid, bodyForce, kb, ke);
        prepareWalls(ps, fluid, bodyForce, reached_, kb, ke);
    }
    // The walls out of the fluid's reach take the no-fluid state.
    const std::size_t aloneChunks = (alone_.size() + kWallChunk - 1) / kWallChunk;
    teamFor(aloneChunks, [&](std::size_t c) {
        const std::size_t kb = c * kWallChunk, ke = std::min(alone_.size(), kb + kWallChunk);
        for (std::size_t k = kb; k < ke; ++k) setWallState(ps, alone_[k], 0, 0, 0, 0, fluid.params().eos);
        prepareWalls(ps, fluid, bodyForce, alone_, kb, ke);
    });
}

void WallsAdami2012::updateRange(ParticleSet& ps, const neighbor::StripList& list, sph::FluidForces& fluid,
                                 const std::array<Vec2, kPhaseCount>& bodyForce, std::size_t begin, std::size_t end) {
    // The walls of [begin, end) among the reached and the alone ones (both in index order).
    auto within = [&](const std::vector<std::uint32_t>& walls) {
        const auto b = std::lower_bound(walls.begin(), walls.end(), begin), e = std::lower_bound(b, walls.end(), end);
        return std::pair{static_cast<std::size_t>(b - walls.begin()), static_cast<std::size_t>(e - walls.begin())};
    };
    const auto [rb, re] = within(reached_);
    for (std::size_t kb = rb; kb < re; kb += kWallChunk) {
        const std::size_t ke = std::min(re, kb + kWallChunk);
        updateReached(ps, list, fluid, bodyForce, kb, ke);
        prepareWalls(ps, fluid, bodyForce, reached_, kb, ke);
    }
    const auto [ab, ae] = within(alone_);
    for (std::size_t k = ab; k < ae; ++k) setWallState(ps, alone_[k], 0, 0, 0, 0, fluid.params().eos);
    prepareWalls(ps, fluid, bodyForce, alone_, ab, ae);
}

namespace {
template <class Neighbours>
void updateWalls(ParticleSet& ps, const Neighbours& cells, const sph::FluidForces& fluid,
                 const std::array<Vec2, kPhaseCount>& bodyForce) {
    const std::size_t n = ps.size();
    const auto wall = static_cast<std::int32_t>(Phase::Wall);
    const auto& kern = fluid.kernel();
    const auto& eos = fluid.params().eos;
    const Real* x = ps.x.data();
    const Real* y = ps.y.data();
#pragma omp parallel for schedule(static) if (n >= kParallelMinParticles)
    for (std::size_t w = 0; w < n; ++w) {
        if (ps.phase[w] != wall) continue;
        Real sw = 0, svx = 0, svy = 0, sp = 0;
        cells.forEachNeighbor(w, x, y, [&](std::uint32_t f, Real dx, Real dy, Real r2) {
            if (ps.phase[f] == wall) return;
            const Real W = kern.value(std::sqrt(r2));
            const Vec2 g = bodyForce[static_cast<std::size_t>(ps.phase[f])];
            sw += W;
            svx += ps.vx[f] * W;
            svy += ps.vy[f] * W;
            sp += (ps.p[f] + ps.rho[f] * (g.x * dx + g.y * dy)) * W;  // (dx, dy) = r_w - r_f
        });
        setWallState(ps, w, sw, svx, svy, sp, eos);
    }
}

}  // namespace

}  // namespace rbcsph::boundary
