#include "solver/reduction.hpp"

#include "core/error.hpp"

namespace rbcsph::solver {

Real dot(std::span<const Real> a, std::span<const Real> b) {
    RBCSPH_CHECK_EQ(a.size(), b.size());
    std::vector<Real> partials;
    const Real* x = a.data();
    const Real* y = b.data();
    return chunkedSum(a.size(), [x, y](std::size_t k) { return x[k] * y[k]; }, partials);
}

}  // namespace rbcsph::solver
