"""rbcsph.membrane: the ring model alone."""
import numpy as np
import pytest

import rbcsph
from rbcsph import membrane as mb


def test_presets():
    assert mb.preset_names() == ["section-2.1", "table-1"]
    assert mb.preset("section-2.1") == {"kl": 3e-12, "kb": 3e-12, "ks": 3e-8}
    p = mb.Params.from_preset("section-2.1")
    assert p.kl == pytest.approx(3e-12) and p.se == pytest.approx(0.55 * np.pi * 2.8e-6**2)
    with pytest.raises(rbcsph.InputError, match="section-2.1"):
        mb.Params.from_preset("no-such-preset")


def test_forces_are_minus_the_gradient_of_the_energy():
    p = mb.Params.from_preset("table-1", n=24, radius=2.8e-6)
    rng = np.random.default_rng(1)
    ring = mb.circle(24, 2.8e-6) + rng.uniform(-1e-7, 1e-7, (24, 2))
    f = mb.forces(ring, p)
    assert np.allclose(f.sum(axis=0), 0, atol=1e-12 * np.abs(f).max())
    h = 1e-12
    for i, k in [(0, 0), (5, 1), (17, 0)]:
        up, down = ring.copy(), ring.copy()
        up[i, k] += h
        down[i, k] -= h
        grad = (mb.energies(up, p)["total"] - mb.energies(down, p)["total"]) / (2 * h)
        assert f[i, k] == pytest.approx(-grad, rel=1e-5)


def test_rest_shape_and_relax():
    p = mb.Params.from_preset("section-2.1")
    r = mb.rest_shape(p)
    assert r["converged"] and r["ring"].shape == (88, 2)
    shape = mb.measure_shape(r["ring"])
    assert shape["area"] == pytest.approx(p.se, rel=1e-2)
    assert shape["centre_thickness"] < shape["rim_thickness"]  # biconcave
    again = mb.relax(r["ring"], p)
    assert again["converged"] and again["energies"]["total"] <= r["energies"]["total"] * (1 + 1e-9)


def test_bad_rings_are_input_errors():
    p = mb.Params.from_preset()
    with pytest.raises(rbcsph.InputError, match=r"\(n, 2\)"):
        mb.energies(np.zeros((5, 3)), p)
    with pytest.raises(rbcsph.InputError, match="at least 3"):
        mb.energies(np.zeros((2, 2)), p)
    ring = mb.circle(10, 1e-6)
    ring[3] = ring[2]
    with pytest.raises(rbcsph.InputError, match="coincide"):
        mb.forces(ring, p)
