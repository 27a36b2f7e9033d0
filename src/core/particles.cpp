#include "core/particles.hpp"

#include <algorithm>

#include "core/error.hpp"

namespace rbcsph {

namespace {
template <class T>
void resizeZero(std::vector<T>& v, std::size_t n) {
    if (n <= v.size()) v.erase(v.begin() + static_cast<std::ptrdiff_t>(n), v.end());
    else v.insert(v.end(), n - v.size(), T{});
}
}  // namespace

void ParticleSet::resize(std::size_t n) {
    for (const auto& f : realFields()) resizeZero(this->*f.member, n);
    for (const auto& f : intFields()) resizeZero(this->*f.member, n);
    for (const auto& f : idFields()) resizeZero(this->*f.member, n);
}

void ParticleSet::reserve(std::size_t n) {
    for (const auto& f : realFields()) (this->*f.member).reserve(n);
    for (const auto& f : intFields()) (this->*f.member).reserve(n);
    for (const auto& f : idFields()) (this->*f.member).reserve(n);
}

std::size_t ParticleSet::add(const ParticleInit& pi) {
    const std::size_t i = size();
    for (const auto& f : realFields()) (this->*f.member).push_back(0.0);
    RBCSPH_CHECK_GT(pi.rho0, 0.0);
    RBCSPH_CHECK_GE(pi.mu, 0.0);
    phase.push_back(static_cast<std::int32_t>(pi.phase));
    cell.push_back(pi.cell);
    id.push_back(pi.id);
    x[i] = pi.r.x;
    y[i] = pi.r.y;
    vx[i] = pi.v.x;
    vy[i] = pi.v.y;
    wvx[i] = pi.v.x;
    wvy[i] = pi.v.y;
    rho[i] = pi.rho;
    mass[i] = pi.mass;
    rho0[i] = pi.rho0;
    mu[i] = pi.mu;
    return i;
}

namespace {
template <class T>
void applyOrder(std::vector<T>& v, const std::vector<std::uint32_t>& order, std::vector<T>& tmp) {
    tmp.resize(v.size());
    for (std::size_t k = 0; k < order.size(); ++k) tmp[k] = v[order[k]];
    std::copy(tmp.begin(), tmp.end(), v.begin());
}
}  // namespace

void ParticleSet::permute(const std::vector<std::uint32_t>& order) {
    RBCSPH_CHECK_EQ(order.size(), size());
    std::vector<Real> tr;
    std::vector<std::int32_t> ti;
    std::vector<std::int64_t> tl;
    for (const auto& f : realFields()) applyOrder(this->*f.member, order, tr);
    for (const auto& f : intFields()) applyOrder(this->*f.member, order, ti);
    for (const auto& f : idFields()) applyOrder(this->*f.member, order, tl);
}

std::size_t ParticleSet::count(Phase ph) const noexcept {
    return static_cast<std::size_t>(
        std::count(phase.begin(), phase.end(), static_cast<std::int32_t>(ph)));
}

}  // namespace rbcsph
