"""The membrane model alone (paper section 2.1, docs/membrane.md): a closed ring of springs with
stretching, bending and area energies. Rings are (n, 2) arrays of positions (m) in ring order,
counter-clockwise; energies are J/m and forces N/m (per unit depth). Bad input (a ring of the
wrong shape, fewer than 3 points, coinciding neighbours, an unknown preset) raises
rbcsph.InputError."""

from typing import Any, TypedDict

import numpy as np
import numpy.typing as npt

Ring = npt.ArrayLike  # (n, 2) positions (m)

class Energies(TypedDict):
    stretch: float  #: E_l (J/m), eq. 1
    bend: float  #: E_b (J/m), eq. 2
    area: float  #: E_s (J/m), eq. 3
    total: float  #: E (J/m), eq. 4
    clamped_angles: int  #: hairpin angles clamped (0 in every physical state)

class RelaxResult(TypedDict):
    ring: npt.NDArray[np.float64]  #: (n, 2) final positions (m)
    energies: Energies
    max_force: float  #: max_i |F_i| (N/m)
    rms_force: float
    converged: bool  #: max_force <= force_tolerance * Kb/l0
    evaluations: int
    restarts: int

class Params:
    """The constants of the energies (SI, per unit depth)."""

    kl: float  #: stretching constant Kl (J/m), eq. 1
    kb: float  #: bending constant Kb (J/m), eq. 2
    ks: float  #: area penalty Ks (J/m), eq. 3
    l0: float  #: spring rest length (m)
    se: float  #: target enclosed area (m^2)
    def __init__(self, kl: float, kb: float, ks: float, l0: float, se: float) -> None: ...
    @staticmethod
    def from_preset(
        preset: str = "section-2.1", n: int = 88, radius: float = 2.8e-6, area_fraction: float = 0.55
    ) -> Params:
        """A preset's constants for a ring of n particles on a circle of `radius` (m) with target
        area area_fraction * pi radius^2, rescaled so that the continuum moduli stay the paper's
        (as a case's [membrane] does)."""
    @property
    def bending_rigidity(self) -> float:
        """kappa = Kb l0 / 4 (J)."""
    @property
    def stretch_modulus(self) -> float:
        """Kl / l0 (N/m)."""

def preset_names() -> list[str]:
    """The presets' names, as case files use them ("section-2.1", "table-1")."""

def preset(name: str) -> dict[str, float]:
    """A preset's kl, kb, ks as published, for the paper's ring (N = 88, R0 = 2.8 um)."""

def energies(ring: Ring, params: Params) -> Energies:
    """E_l, E_b, E_s and their total (J/m), eqs. 1-4."""

def forces(ring: Ring, params: Params) -> npt.NDArray[np.float64]:
    """F_i = -dE/dr_i (N/m) as an (n, 2) array, eq. 5."""

def measure_shape(ring: Ring) -> dict[str, Any]:
    """length, rim_thickness, centre_thickness (m), area (m^2), perimeter (m), reduced_area,
    centroid, major_axis_angle (rad): in the ring's principal axes."""

def circle(n: int = 88, radius: float = 2.8e-6) -> npt.NDArray[np.float64]:
    """n points on a circle (counter-clockwise, point 0 on +x)."""

def relax(
    ring: Ring, params: Params, force_tolerance: float = 1e-6, max_evaluations: int = 400000
) -> RelaxResult:
    """Minimise E from this ring (L-BFGS) until max |F| <= force_tolerance * Kb/l0."""

def rest_shape(params: Params, n: int = 88, radius: float = 2.8e-6) -> RelaxResult:
    """The rest shape as a case computes it: a circle of n points with a 1 % mode-2 break,
    relaxed; centred at the origin, major axis along x."""
