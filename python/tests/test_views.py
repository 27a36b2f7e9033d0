"""sim.particles are numpy views of the ParticleSet's arrays: no copy, valid across steps and
reorderings, a write seen by the next step, the Simulation kept alive by a view."""
import gc

import numpy as np
import pytest

from conftest import POISEUILLE, SHEAR, SHEAR_SHORT


def test_views_alias_the_particles(rbcsph):
    sim = rbcsph.Case.from_file(POISEUILLE).build()
    p = sim.particles
    x = p.x
    assert x.base is not None and not x.flags.owndata
    assert p.x.ctypes.data == x.ctypes.data  # the same memory every time
    assert len(p) == x.size == p.id.size
    builds = sim.neighbour_builds
    sim.step(200)
    assert sim.neighbour_builds >= builds
    assert p.x.ctypes.data == x.ctypes.data  # still the same memory after steps and rebuilds
    # The view reads what the simulation holds now.
    ids = p.id.copy()
    assert np.array_equal(np.sort(ids), np.arange(len(p)))
    assert np.array_equal(p.index_of_id()[ids], np.arange(len(p)))


def test_a_write_is_seen_by_the_next_step(rbcsph):
    a = rbcsph.Case.from_file(POISEUILLE).build()
    b = rbcsph.Case.from_file(POISEUILLE).build()
    fluid = a.particles.phase != 3
    dv = 1e-7  # m/s, a small upward kick of the fluid
    a.particles.vy[fluid] += dv
    a.step()
    b.step()
    ya = a.particles.y[a.particles.index_of_id()]
    yb = b.particles.y[b.particles.index_of_id()]
    moved = ya - yb
    fluid_by_id = (a.particles.phase != 3)[a.particles.index_of_id()]
    assert np.allclose(moved[fluid_by_id], dv * a.dt, rtol=1e-3, atol=0)
    assert np.all(moved[~fluid_by_id] == 0)


def test_read_only_fields_refuse_writes(rbcsph):
    sim = rbcsph.Case.from_file(POISEUILLE).build()
    for name in ("id", "phase", "cell", "mass", "rho0", "mu", "p"):
        arr = getattr(sim.particles, name)
        with pytest.raises(ValueError):
            arr[0] = arr[0]


def test_a_view_keeps_its_simulation_alive(rbcsph):
    sim = rbcsph.Case.from_file(POISEUILLE).build()
    x = sim.particles.x
    expected = x.copy()
    del sim
    gc.collect()
    assert np.array_equal(x, expected)


def test_cells_metrics_and_cell_column(rbcsph):
    sim = rbcsph.Case.from_file(SHEAR, SHEAR_SHORT).build()
    (cell,) = sim.cells
    assert cell["membrane_particles"] == 88
    assert cell["ring"].shape == (88, 2)
    assert 0 < cell["deformation_index"] < 1
    assert cell["wrong_side"] == 0
    p = sim.particles
    assert np.count_nonzero(p.cell == 0) == cell["membrane_particles"] + cell["cytoplasm_particles"]
    assert set(np.unique(p.phase)) == {0, 1, 2, 3}
    sim.run(until=1e-5, every=5e-6, callback=lambda s: None)
    assert sim.step_count == int(np.ceil(1e-5 / sim.dt - 1e-6))
