#pragma once
/// \file Steady plane flow of fluid layers between two plates (REFERENCES.md section 5, "Two-layer
/// Couette/Poiseuille"): plates at y = 0 (velocity vb) and y = W (vt), layer k between
/// y_{k-1} and y_k (y_0 = 0, the last top W) of viscosity mu_k, driven by a force density f_k
/// (N/m^3: rho_k times the body-force acceleration). In each layer mu_k v'' = -f_k; across an
/// interface v and the shear stress tau = mu v' are continuous. With g(y) = -int_0^y f,
///
///   tau(y) = tau_0 + g(y),   v(y) = vb + tau_0 P(y) + Q(y),
///   P(y) = int_0^y ds / mu(s),   Q(y) = int_0^y g(s) / mu(s) ds,   tau_0 = (vt - vb - Q(W)) / P(W),
///
/// integrated exactly layer by layer (g is linear in each).
#include <vector>

#include "core/types.hpp"

namespace rbcsph::analysis {

struct Layer {
    Real top = 0;           ///< upper edge of the layer (m); the layers are listed bottom to top
    Real viscosity = 0;     ///< Pa s, > 0
    Real forceDensity = 0;  ///< N/m^3 along x (rho F)
};

class LayeredChannel {
public:
    /// `layers` bottom to top, tops increasing, the last one the channel width.
    LayeredChannel(std::vector<Layer> layers, Real bottomVelocity, Real topVelocity);
    /// Steady x-velocity at y in [0, W] (m/s).
    Real velocity(Real y) const;
    /// Steady shear stress mu dv/dy at y (Pa).
    Real shearStress(Real y) const;
    /// max over y of |v| (2001 samples and the layer edges), for normalising errors.
    Real peakSpeed() const;
    Real width() const noexcept { return layers_.back().top; }

private:
    /// The layer holding y and its lower edge.
    std::size_t layerAt(Real y) const;
    std::vector<Layer> layers_;
    std::vector<Real> bottom_, g0_, p0_, q0_;  ///< at each layer's lower edge: y, g, P, Q
    Real vb_ = 0, tau0_ = 0;
};

}  // namespace rbcsph::analysis
