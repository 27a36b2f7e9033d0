#include "neighbor/strip_list.hpp"

#include <algorithm>
#include <atomic>
#include <bit>
#include <cmath>
#include <numeric>

#include "core/error.hpp"

namespace rbcsph::neighbor {

namespace {
int stripOf(Real y, const Box& box, Real height, int strips) {
    const int s = static_cast<int>(std::floor((y - box.ylo) / height));
    return std::clamp(s, 0, strips - 1);
}

/// std::lower_bound(xs + b, xs + e, a) - xs (the first j in [b, e) with xs[j] >= a; xs sorted
/// on [b, e)), searched from `hint` (the last particle's answer, a few places away): a few
/// steps either way, then halving. The binary searches' unpredictable branches were most of
/// the list's build.
std::uint32_t lowerFrom(const Real* xs, std::uint32_t b, std::uint32_t e, std::uint32_t hint, Real a) {
    std::uint32_t j = std::clamp(hint, b, e);
    for (int k = 0; k < 8; ++k) {
        if (j < e && xs[j] < a) ++j;  // the answer is above j
        else if (j > b && !(xs[j - 1] < a)) --j;  // the answer is below j
        else return j;
    }
    if (j < e && xs[j] < a) return static_cast<std::uint32_t>(std::lower_bound(xs + j, xs + e, a) - xs);
    return static_cast<std::uint32_t>(std::lower_bound(xs + b, xs + j, a) - xs);
}

/// std::upper_bound(xs + b, xs + e, z) - xs (the first j in [b, e) with xs[j] > z), likewise.
std::uint32_t upperFrom(const Real* xs, std::uint32_t b, std::uint32_t e, std::uint32_t hint, Real z) {
    std::uint32_t j = std::clamp(hint, b, e);
    for (int k = 0; k < 8; ++k) {
        if (j < e && !(z < xs[j])) ++j;
        else if (j > b && z < xs[j - 1]) --j;
        else return j;
    }
    if (j < e && !(z < xs[j])) return static_cast<std::uint32_t>(std::upper_bound(xs + j, xs + e, z) - xs);
    return static_cast<std::uint32_t>(std::upper_bound(xs + b, xs + j, z) - xs);
}
}  // namespace

std::vector<std::uint32_t> StripList::sortOrder(const Box& box, Real cutoff, Real skin, const std::vector<Real>& x,
                                                const std::vector<Real>& y) {
    RBCSPH_CHECK_GT(cutoff, 0.0);
    RBCSPH_CHECK_GE(skin, 0.0);
    RBCSPH_CHECK_EQ(x.size(), y.size());
    const Real R = cutoff + skin;
    const Real height = R / 3.0;
    const int strips = std::max(1, static_cast<int>(std::ceil(box.ly() / height)));
    const std::size_t n = x.size();
    // Counting sort by strip (stable), then by x within each strip (ties: old index).
    key_.resize(n);
    std::vector<std::uint32_t> start(static_cast<std::size_t>(strips) + 1, 0);
    for (std::size_t i = 0; i < n; ++i) {
        key_[i] = static_cast<std::uint32_t>(stripOf(y[i], box, height, strips));
        ++start[key_[i] + 1];
    }
    std::partial_sum(start.begin(), start.end(), start.begin());
    std::vector<std::uint32_t> order(n), fill(start.begin(), start.end() - 1);
    for (std::size_t i = 0; i < n; ++i) order[fill[key_[i]]++] = static_cast<std::uint32_t>(i);
    for (int s = 0; s < strips; ++s)
        std::sort(order.begin() + start[static_cast<std::size_t>(s)], order.begin() + start[static_cast<std::size_t>(s) + 1],
                  [&](std::uint32_t a, std::uint32_t b) { return x[a] < x[b] || (x[a] == x[b] && a < b); });
    return order;
}

void StripList::build(const Box& box, Real cutoff, Real skin, const std::vector<Real>& x, const std::vector<Real>& y) {
    RBCSPH_CHECK_GT(cutoff, 0.0);
    RBCSPH_CHECK_GE(skin, 0.0);
    RBCSPH_CHECK_EQ(x.size(), y.size());
    box_ = box;
    cutoff_ = cutoff;
    skin_ = skin;
    const Real R = cutoff + skin;
    const Real lx = box.lx();
    // The main window and its periodic image must not overlap.
    if (box.periodic) RBCSPH_CHECK_GT(lx, 2.0 * R);
    stripHeight_ = R / 3.0;
    strips_ = std::max(1, static_cast<int>(std::ceil(box.ly() / stripHeight_)));
    const std::size_t n = x.size();
    // Strip starts (the particles are sorted by strip, then x).
    stripStart_.assign(static_cast<std::size_t>(strips_) + 1, 0);
    for (std::size_t i = 0; i < n; ++i) ++stripStart_[static_cast<std::size_t>(stripOf(y[i], box, stripHeight_, strips_)) + 1];
    std::partial_sum(stripStart_.begin(), stripStart_.end(), stripStart_.begin());
    for (int s = 0; s < strips_; ++s) {
        const std::uint32_t b = stripStart_[static_cast<std::size_t>(s)], e = stripStart_[static_cast<std::size_t>(s) + 1];
        for (std::uint32_t k = b; k + 1 < e; ++k) RBCSPH_CHECK_LE(x[k], x[k + 1]);
    }
    // Only each particle's first count_[i] ranges are ever read: the array is sized, not
    // cleared (filling 16 ranges per particle was a fifth of the build).
    ranges_.resize(n * kMaxRanges);
    count_.assign(n, 0);
    nearEdge_.assign(n, 0);
    const Real* xs = x.data();
    const Real* ys = y.data();
    const Real R2 = R * R;
    const Real halfLx = 0.5 * lx;
#pragma omp parallel if (n >= kParallelMinParticles)
    {
        // Each window's last answers, by strip offset (-3..3) and window (the box's, the image's):
        // consecutive particles of a strip have their windows a few places apart.
        std::uint32_t hintFirst[8][2] = {}, hintLast[8][2] = {};
#pragma omp for schedule(static)
        for (std::size_t i = 0; i < n; ++i) {
            const Real xi = x[i], yi = y[i];
            Range* out = &ranges_[i * kMaxRanges];
            int c = 0;
            const int si = stripOf(yi, box, stripHeight_, strips_);
            const int s0 = stripOf(yi - R, box, stripHeight_, strips_);
            const int s1 = stripOf(yi + R, box, stripHeight_, strips_);
            for (int s = s0; s <= s1; ++s) {
                // Nearest distance from yi to the strip (its members lie inside it at build; the
                // first and last strips also hold anything clamped into them, so they reach out).
                const Real lo = s == 0 ? -HUGE_VAL : box.ylo + s * stripHeight_;
                const Real hi = s == strips_ - 1 ? HUGE_VAL : box.ylo + (s + 1) * stripHeight_;
                const Real dy = yi < lo ? lo - yi : (yi > hi ? yi - hi : 0.0);
                if (dy >= R) continue;
                const Real chord = std::sqrt(R * R - dy * dy);
                const std::uint32_t b = stripStart_[static_cast<std::size_t>(s)];
                const std::uint32_t e = stripStart_[static_cast<std::size_t>(s) + 1];
                // Indices of the strip with a <= x <= z, trimmed at both ends to the first and
                // last particle within R of i (the chord over the strip's nearest edge holds the
                // strip's corners too: trimmed, a row of particles gives just the row's pairs).
                // The minimum image along x (R < lx/2, so a separation beyond half the box is the
                // image's, and either image of one at exactly half the box is out of reach).
                auto within = [&](std::uint32_t j) {
                    Real ex = xi - xs[j];
                    if (box.periodic) ex = ex > halfLx ? ex - lx : (ex < -halfLx ? ex + lx : ex);
                    const Real ey = yi - ys[j];
                    return ex * ex + ey * ey < R2;
                };
                const auto slot = static_cast<std::size_t>(std::clamp(s - si + 3, 0, 7));
                auto window = [&](Real a, Real z, std::size_t w) {
                    auto first = lowerFrom(xs, b, e, hintFirst[slot][w], a);
                    auto last = upperFrom(xs, first, e, std::max(first, hintLast[slot][w]), z);
                    hintFirst[slot][w] = first;
                    hintLast[slot][w] = last;
                    while (first < last && !within(first)) ++first;
                    while (last > first && !within(last - 1)) --last;
                    if (first < last) out[c++] = Range{first, last};
                };
                const Real a = xi - chord, z = xi + chord;
                if (!box.periodic) {  // a closed box: nothing beyond its edges
                    window(a, z, 0);
                } else if (a < box.xlo) {  // wraps below: [xlo, z] and the image [a + lx, xhi)
                    window(box.xlo, z, 0);
                    window(a + lx, box.xhi, 1);
                } else if (z >= box.xhi) {  // wraps above
                    window(box.xlo, z - lx, 1);
                    window(a, box.xhi, 0);
                } else {
                    window(a, z, 0);
                }
            }
            count_[i] = static_cast<std::uint8_t>(c);
            // Near the periodic edge now or after moving skin/2: distances need the minimum image.
            nearEdge_[i] = box.periodic && (xi - R - skin < box.xlo || xi + R + skin >= box.xhi) ? 1 : 0;
        }
    }
    // The half list: the ranges clipped to j > i, packed in order into batches of 8 lanes of
    // at most two runs each (a run that does not fit goes on in the next batch).
    auto pack = [&](std::size_t i, auto&& emit) {
        union Runs {
            Runs() {}  // left uninitialised: zeroing 16 ranges twice per particle cost a third of the packing
            Range r[kMaxRanges];
        } clipped;
        std::size_t c = 0;
        for (std::uint32_t k = 0; k < count_[i]; ++k) {
            const Range r = ranges(i)[k];
            const std::uint32_t b = std::max(r.begin, static_cast<std::uint32_t>(i) + 1);
            if (b < r.end) clipped.r[c++] = Range{b, r.end};
        }
        packRuns(clipped.r, c, emit);
    };
    batchStart_.assign(n + 1, 0);
#pragma omp parallel for schedule(static) if (n >= kParallelMinParticles)
    for (std::size_t i = 0; i < n; ++i) {
        std::uint32_t c = 0;
        pack(i, [&](const Batch&) { ++c; });
        batchStart_[i + 1] = c;
    }
    std::partial_sum(batchStart_.begin(), batchStart_.end(), batchStart_.begin());
    batches_.resize(batchStart_[n]);
#pragma omp parallel for schedule(static) if (n >= kParallelMinParticles)
    for (std::size_t i = 0; i < n; ++i) {
        Batch* out = batches_.data() + batchStart_[i];
        pack(i, [&](const Batch& bt) { *out++ = bt; });
    }
    blockStart_.clear();
    // A particle of strip s meets strips s..s+3 at most (height R/3), so a block of 3 strips
    // meets itself and the next block only.
    for (int s = 0; s < strips_; s += 3) blockStart_.push_back(stripStart_[static_cast<std::size_t>(s)]);
    blockStart_.push_back(static_cast<std::uint32_t>(n));
    static std::atomic<std::uint64_t> builds{0};
    generation_ = ++builds;
    x0_ = x;
    y0_ = y;
}

bool StripList::needsRebuild(const std::vector<Real>& x, const std::vector<Real>& y) const {
    const std::size_t n = x.size();
    if (n != x0_.size() || n == 0) return true;
    const Box box = box_;
    const Real invLx = box.invLxImage();
    Real worst = 0;
#pragma omp parallel for schedule(static) reduction(max : worst) if (n >= kParallelMinParticles)
    for (std::size_t i = 0; i < n; ++i)
        worst = std::max(worst, box.minimumImageDistance2(x[i] - x0_[i], y[i] - y0_[i], invLx));
    return needsRebuild(worst, n);
}

std::size_t StripList::candidateCount() const {
    std::size_t c = 0;
    for (std::size_t i = 0; i < count_.size(); ++i)
        for (std::uint32_t k = 0; k < count_[i]; ++k) c += ranges(i)[k].end - ranges(i)[k].begin;
    return c;
}

std::size_t StripList::batchLanesUsed() const {
    std::size_t c = 0;
    for (const Batch& b : batches_) c += static_cast<std::size_t>(std::popcount(b.mask()));
    return c;
}

}  // namespace rbcsph::neighbor
