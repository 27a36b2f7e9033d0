#include "sph/shifting_sun2017.hpp"

#include <algorithm>

#include "core/error.hpp"
#include "core/team.hpp"

namespace rbcsph::sph {

namespace {
constexpr auto kWall = static_cast<std::int32_t>(Phase::Wall);
/// Particles per chunk of the fixed-order sums of the volume constraint (any thread count: the
/// same chunks, each summed in index order, the chunks' sums added in chunk order).
constexpr std::size_t kSumChunk = 256;

/// The volume constraint's three sums over the non-wall particles of [i0, i1): sum m/rho,
/// sum m/rho0, sum m/rho^2.
void volumeSums(const ParticleSet& ps, std::size_t i0, std::size_t i1, Real* out) {
    Real volume = 0, reference = 0, slope = 0;
    for (std::size_t i = i0; i < i1; ++i) {
        if (ps.phase[i] == kWall) continue;
        const Real v = ps.mass[i] / ps.rho[i];
        volume += v;
        reference += ps.mass[i] / ps.rho0[i];
        slope += v / ps.rho[i];
    }
    out[0] = volume;
    out[1] = reference;
    out[2] = slope;
}

/// The offset from the chunks' sums (3 per chunk), added in chunk order.
Real offsetFromSums(const Real* sums, std::size_t chunks) {
    Real volume = 0, reference = 0, slope = 0;
    for (std::size_t c = 0; c < chunks; ++c) {
        volume += sums[3 * c];
        reference += sums[3 * c + 1];
        slope += sums[3 * c + 2];
    }
    return slope > 0 ? (volume - reference) / slope : 0.0;
}
}  // namespace

ShiftingSun2017::ShiftingSun2017(ShiftingParams params, CubicSpline2D kernel)
    : params_(params), kernel_(kernel), invWdx_(0) {
    RBCSPH_CHECK_GT(params_.spacing, 0.0);
    RBCSPH_CHECK_GE(params_.diffusivity, 0.0);
    RBCSPH_CHECK_GT(params_.maxShift, 0.0);
    RBCSPH_CHECK_GT(params_.interval, 0);
    const Real wdx = kernel_.value(params_.spacing);
    RBCSPH_CHECK_GT(wdx, 0.0);  // dx inside the support
    invWdx_ = 1.0 / wdx;
}

void ShiftingSun2017::computeSums(const ParticleSet& ps, const neighbor::StripList& list) {
    RBCSPH_CHECK_EQ(list.size(), ps.size());
    RBCSPH_CHECK_GE(list.cutoff(), kernel_.support() * (1.0 - 1e-12));
    const std::size_t n = ps.size();
    // Called by every thread of a parallel region (or by one, outside any): the loops below are
    // shared out (orphaned `omp for`), each followed by its barrier.
    teamSingle([&] {
        prepareSums(n);
        vol_.resize(n);
    });
    teamFor(n, [&](std::size_t i) {
        vol_[i] = ps.mass[i] / ps.rho[i];
        sx_[i] = sy_[i] = 0;
    });
    const Real* x = ps.x.data();
    const Real* y = ps.y.data();
    const Real* vol = vol_.data();
    const std::int32_t* phase = ps.phase.data();
    Real* sx = sx_.data();
    Real* sy = sy_.data();
    const Real rc2 = kernel_.support() * kernel_.support();
    const Real R = params_.antiClumping, invWdx = invWdx_;
    const Real invH = kernel_.invH, sigma = kernel_.sigma;
    const Box& box = list.box();
    // Particles of one block in index order, each pair once: i's share summed locally, j's
    // added to memory (a block writes only itself and the next one).
    auto block = [&](std::size_t i0, std::size_t i1) {
        for (std::size_t i = i0; i < i1; ++i) {
            const bool iWall = phase[i] == kWall, wrap = list.nearEdge(i);
            const Real xi = x[i], yi = y[i], vi = vol[i];
            Real si = 0, ti = 0;
            const neighbor::StripList::Batch* bt = list.batches(i);
            for (std::uint32_t b = 0; b < list.batchCount(i); ++b)
                for (std::uint32_t lane = 0; lane < 8; ++lane) {
                    if (!(bt[b].mask() >> lane & 1u)) continue;
                    const std::uint32_t j = bt[b].index(lane);
                    if (iWall && phase[j] == kWall) continue;
                    const Real dx = wrap ? box.wrapDx(xi - x[j]) : xi - x[j];
                    const Real dy = yi - y[j];
                    const Real r2 = dx * dx + dy * dy;
                    if (!(r2 < rc2 && r2 > 0)) continue;
                    // W and F = (dW/dr)/r of the cubic spline (sph/kernel.hpp) with one branch.
                    const Real r = std::sqrt(r2), q = r * invH;
                    Real W, F;
                    if (q < 1.0) {
                        W = sigma * (1.0 - q * q * (1.5 - 0.75 * q));
                        F = sigma * invH * invH * (-3.0 + 2.25 * q);
                    } else {
                        const Real t = 2.0 - q;
                        W = sigma * 0.25 * t * t * t;
                        F = -sigma * invH * 0.75 * t * t / r;
                    }
                    const Real g = shiftPairWeight(W, F, invWdx, R);
                    si += vol[j] * g * dx;
                    ti += vol[j] * g * dy;
                    sx[j] -= vi * g * dx;
                    sy[j] -= vi * g * dy;
                }
            sx[i] += si;
            sy[i] += ti;
        }
    };
    // Even blocks at the same time, then odd ones: the order of every sum is the list's alone.
    const std::size_t blocks = list.blockCount();
    for (std::size_t colour = 0; colour < 2; ++colour)
        teamFor((blocks + 1 - colour) / 2, [&](std::size_t k) {
            const std::size_t b = colour + 2 * k;
            block(list.blockBegin(b), list.blockBegin(b + 1));
        });
}

void ShiftingSun2017::prepareSums(std::size_t n) {
    sx_.resize(n);
    sy_.resize(n);
}

void ShiftingSun2017::clearSums(std::size_t begin, std::size_t end) {
    std::fill(sx_.begin() + static_cast<std::ptrdiff_t>(begin), sx_.begin() + static_cast<std::ptrdiff_t>(end), 0.0);
    std::fill(sy_.begin() + static_cast<std::ptrdiff_t>(begin), sy_.begin() + static_cast<std::ptrdiff_t>(end), 0.0);
}

Real volumeDensityOffset(const ParticleSet& ps) {
    const std::size_t chunks = (ps.size() + kSumChunk - 1) / kSumChunk;
    std::vector<Real> sums(3 * chunks);
    for (std::size_t c = 0; c < chunks; ++c) volumeSums(ps, c * kSumChunk, std::min(ps.size(), (c + 1) * kSumChunk), &sums[3 * c]);
    return offsetFromSums(sums.data(), chunks);
}

ShiftResult ShiftingSun2017::apply(ParticleSet& ps, const Box& box, Real tau) const {
    RBCSPH_CHECK_EQ(sx_.size(), ps.size());
    const std::size_t n = ps.size(), chunks = (n + kSumChunk - 1) / kSumChunk;
    const Real dTau = params_.diffusivity * tau;
    // Every thread of a region (or one), as computeSums: the chunks shared out, each thread then
    // adds the chunks' sums in chunk order itself (the same result on every thread).
    teamSingle([&] {
        sums_.resize(3 * chunks);
        capped_.resize(chunks);
    });
    teamFor(chunks, [&](std::size_t c) {
        const std::size_t i0 = c * kSumChunk, i1 = std::min(n, i0 + kSumChunk);
        std::size_t capped = 0;
        for (std::size_t i = i0; i < i1; ++i) {
            if (!params_.shifted[static_cast<std::size_t>(ps.phase[i])]) continue;
            Real dx = 0, dy = 0;
            if (shiftFromSum(sx_[i], sy_[i], dTau, params_.maxShift, dx, dy)) ++capped;
            ps.x[i] = box.wrapXOnce(ps.x[i] + dx);
            ps.y[i] += dy;
        }
        capped_[c] = capped;
        // The volume constraint's sums need only masses and densities, which the shift keeps.
        if (params_.conserveVolume) volumeSums(ps, i0, i1, &sums_[3 * c]);
    });
    ShiftResult out;
    for (std::size_t c = 0; c < chunks; ++c) out.capped += capped_[c];
    if (params_.conserveVolume) {
        out.densityOffset = offsetFromSums(sums_.data(), chunks);
        const Real offset = out.densityOffset;
        teamFor(n, [&](std::size_t i) {
            if (ps.phase[i] != kWall) ps.rho[i] += offset;
        });
    }
    return out;
}

}  // namespace rbcsph::sph
