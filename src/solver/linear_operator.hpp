#pragma once
/// \file The seam between a physics operator and a Krylov loop (STYLE.md, "A solver is a seam"):
/// a linear operator on vectors of n reals with its product and its diagonal. The solver module
/// knows nothing of particles, kernels or SPH; an operator knows nothing of the Krylov method.
#include <cstddef>
#include <span>

#include "core/types.hpp"

namespace rbcsph::solver {

class LinearOperator {
public:
    virtual ~LinearOperator() = default;
    /// Number of unknowns n.
    virtual std::size_t size() const = 0;
    /// y = A x (x and y of length n, not aliased).
    virtual void apply(std::span<const Real> x, std::span<Real> y) = 0;
    /// d = diag(A) (length n), for the Jacobi preconditioner.
    virtual void diagonal(std::span<Real> d) const = 0;
    /// Whether apply and diagonal, called by every thread of a parallel region, share their work
    /// out between them (core/team.hpp; then the solver calls them from every thread);
    /// otherwise the solver calls them from one.
    virtual bool sharesWork() const { return false; }
};

}  // namespace rbcsph::solver
