#pragma once
/// \file Preconditioned conjugate gradients (Hestenes & Stiefel 1952; the preconditioned form
/// as in Saad, "Iterative Methods for Sparse Linear Systems", 2003, algorithm 9.1) for a
/// symmetric positive definite LinearOperator, with the Jacobi (diagonal) preconditioner. Every
/// dot product and norm is a fixed-order sum (reduction.hpp), so the iterates, the iteration
/// count and the residual do not depend on the thread count.
///
/// Stopping rule: ||r||_2 <= max(tolerance ||b||_2, absoluteResidual), r = b - A x by the
/// recurrence (the true residual to round-off). b = 0 gives x = 0 at once.
#include <span>
#include <vector>

#include "core/types.hpp"
#include "solver/linear_operator.hpp"

namespace rbcsph::solver {

struct CgSettings {
    Real tolerance = 1e-5;    ///< relative residual ||r|| / ||b|| to reach
    int maxIterations = 500;  ///< give up (converged = false) after this many products
    /// Also stop once ||r|| <= absoluteResidual (0: never): a floor for a right-hand side that
    /// is round-off, whose relative reduction would chase noise.
    Real absoluteResidual = 0;
};

struct CgStats {
    int iterations = 0;    ///< products A p done (0: the initial guess was good enough)
    Real residual = 0;     ///< ||b - A x|| / ||b|| at the end (0 when b = 0)
    bool converged = false;
};

/// Scratch vectors of the solver, kept between solves so that a solve allocates nothing.
struct CgWorkspace {
    std::vector<Real> r, z, p, q, invDiag, partials;
};

/// Solve A x = b. On entry x is the initial guess (warm start), on exit the solution.
/// `initialResidual`, if not empty, is b - A x for that guess, computed by the caller (who may
/// have had A x from a product of its own); otherwise the solver computes it.
CgStats solveCg(LinearOperator& A, std::span<const Real> b, std::span<Real> x, const CgSettings& settings,
                CgWorkspace& work, std::span<const Real> initialResidual = {});

}  // namespace rbcsph::solver
