"""The error channels as Python exceptions with the program's one-line messages: bad input is
rbcsph.InputError (a ValueError), a tripped guard rbcsph.InstabilityError with check, step and
particle."""
import re

import pytest

from conftest import POISEUILLE, POISEUILLE_SHORT, run_cli, sets


def cli_message(result, prefix):
    line = result.stderr.strip().splitlines()[-1]
    assert line.startswith(prefix), line
    return line[len(prefix):]


def test_bad_input_is_an_input_error_with_the_programs_message(rbcsph, tmp_path):
    bad = {"time.ennd": 1.0}
    r = run_cli("run", POISEUILLE, "--out", tmp_path / "cli", *sets(bad), check=False)
    assert r.returncode == 2
    with pytest.raises(rbcsph.InputError) as e:
        rbcsph.run_case(POISEUILLE, tmp_path / "py", overrides=bad)
    assert str(e.value) == cli_message(r, "rbcsph: error: ")
    assert isinstance(e.value, ValueError)
    assert not (tmp_path / "py").exists()  # nothing written
    with pytest.raises(rbcsph.InputError, match="time.ennd"):
        rbcsph.Case.from_file(POISEUILLE, bad)
    with pytest.raises(rbcsph.InputError, match="no_such_file"):
        rbcsph.Case.from_file(tmp_path / "no_such_file.toml")
    with pytest.raises(rbcsph.InputError, match="<mine>"):
        rbcsph.Case.from_string("[case]\nkind = 3\n", name="<mine>")


def test_a_tripped_guard_carries_check_step_and_particle(rbcsph, tmp_path):
    # Ten times the explicit viscous step's limit with the check off: the guard trips within a
    # few steps (the implicit viscous step, the default, is stable there).
    unstable = dict(POISEUILLE_SHORT, **{"time.dt": 2e-3, "time.check_stability": False,
                                         "time.viscosity": "explicit"})
    r = run_cli("run", POISEUILLE, "--out", tmp_path / "cli", *sets(unstable), "--no-plots", check=False)
    assert r.returncode == 3
    with pytest.raises(rbcsph.InstabilityError) as e:
        rbcsph.run_case(POISEUILLE, tmp_path / "py", overrides=unstable, plots=False)
    message = cli_message(r, "rbcsph: unstable run: ")
    assert str(e.value) == message
    err = e.value
    assert re.match(rf"guard '{re.escape(err.check)}' at step {err.step}, ", message)
    assert f"particle id {err.particle} " in message
    assert (tmp_path / "py" / "failed_state.vtu").exists()
    # The same from a Simulation stepped by hand.
    sim = rbcsph.Case.from_file(POISEUILLE, unstable).build()
    with pytest.raises(rbcsph.InstabilityError) as e2:
        sim.step(1000)
    assert e2.value.check == err.check and e2.value.step == err.step and e2.value.particle == err.particle
    assert sim.step_count == err.step


def test_a_time_step_above_its_limit_is_refused_before_the_first_step(rbcsph):
    case = rbcsph.Case.from_file(POISEUILLE, {"time.dt": 2e-3})
    with pytest.raises(rbcsph.InstabilityError) as e:
        case.build()
    assert e.value.check == "time step above its stability limit"
    assert e.value.step == 0 and e.value.particle is None
    assert str(e.value).startswith("guard 'time step above its stability limit' at step 0, t = 0 s: time.dt = 0.002 s")


def test_overrides_must_be_a_dict_or_a_list(rbcsph):
    with pytest.raises(TypeError):
        rbcsph.Case.from_file(POISEUILLE, "time.end=1")
    c = rbcsph.Case.from_file(POISEUILLE, ["time.end=0.1", "output.interval=0.05"])
    assert c.resolved()["time"]["end"] == 0.1
