// Per-target include guard (Highway's convention; see neighbor/batch_lanes-inl.hpp).
#if defined(RBCSPH_SPH_KERNEL_INL_H_) == defined(HWY_TARGET_TOGGLE)
#ifdef RBCSPH_SPH_KERNEL_INL_H_
#undef RBCSPH_SPH_KERNEL_INL_H_
#else
#define RBCSPH_SPH_KERNEL_INL_H_
#endif
/// \file The cubic spline (sph/kernel.hpp) and the interface viscosity factor
/// (sph/viscosity_morris1997.hpp) as vector expressions of the current Highway target, written
/// once for every vector kernel that needs them: the fluid pair loop (sph/fluid_kernels.cpp),
/// the walls (boundary/wall_kernels.cpp) and the implicit viscous operator
/// (sph/viscous_kernels.cpp). Both pieces of each piecewise function are evaluated and one is
/// selected (no branches on the data).
#include <hwy/highway.h>

#include "core/types.hpp"
#include "sph/kernel.hpp"

HWY_BEFORE_NAMESPACE();
namespace rbcsph::sph::HWY_NAMESPACE {
namespace hn = hwy::HWY_NAMESPACE;

/// The spline's constants as vectors, set up once per call of a kernel. invH = 1/h,
/// sigma = 10/(7 pi h^2); F = fInA + fInB q for q < 1 (fInA = -3 sigma/h^2,
/// fInB = 2.25 sigma/h^2), fOut (2 - q)^2 / r beyond (fOut = -0.75 sigma/h).
template <class D>
struct SplineLanes {
    using V = hn::Vec<D>;
    V invH, h, sigma, fInA, fInBr, fOut, one, two, threeHalves, c075, c025;
    SplineLanes(D d, Real invH_, Real sigma_, Real fInA_, Real fInB_, Real fOut_)
        : invH(hn::Set(d, invH_)), h(hn::Set(d, 1.0 / invH_)), sigma(hn::Set(d, sigma_)), fInA(hn::Set(d, fInA_)),
          fInBr(hn::Set(d, fInB_ * invH_)), fOut(hn::Set(d, fOut_)), one(hn::Set(d, 1.0)), two(hn::Set(d, 2.0)),
          threeHalves(hn::Set(d, 1.5)), c075(hn::Set(d, 0.75)), c025(hn::Set(d, 0.25)) {}
    /// The same constants from the spline itself (as FluidForces computes them).
    SplineLanes(D d, const CubicSpline2D& k)
        : SplineLanes(d, k.invH, k.sigma, -3.0 * k.sigma * k.invH * k.invH, 2.25 * k.sigma * k.invH * k.invH,
                      -0.75 * k.sigma * k.invH) {}
};

/// F(r) = (dW/dr)/r (1/m^4) for 0 < r < 2h, given r and 1/r.
template <class D>
hn::Vec<D> gradFactor(const SplineLanes<D>& s, hn::Vec<D> r, hn::Vec<D> ir) {
    const auto t = hn::NegMulAdd(r, s.invH, s.two);
    return hn::IfThenElse(hn::Lt(r, s.h), hn::MulAdd(s.fInBr, r, s.fInA), hn::Mul(hn::Mul(s.fOut, ir), hn::Mul(t, t)));
}

/// W (1/m^2) at q = r/h < 2: sigma (1 - 1.5 q^2 + 0.75 q^3) for q < 1, sigma 0.25 (2 - q)^3 beyond.
template <class D>
hn::Vec<D> kernelValue(const SplineLanes<D>& s, hn::Vec<D> q) {
    const auto t = hn::Sub(s.two, q);
    const auto q2 = hn::Mul(q, q);
    const auto inner = hn::MulAdd(q2, hn::MulSub(s.c075, q, s.threeHalves), s.one);
    const auto outer = hn::Mul(s.c025, hn::Mul(t, hn::Mul(t, t)));
    return hn::Mul(s.sigma, hn::IfThenElse(hn::Lt(q, s.one), inner, outer));
}

/// s_ij = 1 - ((mu_i - mu_j)/(mu_i + mu_j))^2 (interfaceViscosityFactor: exactly 1 for equal
/// viscosities; the division by 1 where both are 0).
template <class D>
hn::Vec<D> interfaceFactor(D d, hn::Vec<D> mui, hn::Vec<D> muj) {
    const auto one = hn::Set(d, 1.0), sum = hn::Add(mui, muj);
    const auto dmu = hn::Div(hn::Sub(mui, muj), hn::IfThenElse(hn::Gt(sum, hn::Zero(d)), sum, one));
    return hn::NegMulAdd(dmu, dmu, one);
}

}  // namespace rbcsph::sph::HWY_NAMESPACE
HWY_AFTER_NAMESPACE();

#endif  // per-target include guard
