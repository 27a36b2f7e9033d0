"""Shared fixtures of the python tier: the source tree, the program, and short cases."""
import os
import pathlib
import subprocess

import pytest

SOURCE = pathlib.Path(os.environ.get("RBCSPH_SOURCE_DIR", pathlib.Path(__file__).resolve().parents[2]))
BINARY = pathlib.Path(os.environ.get("RBCSPH_BINARY", SOURCE / "build" / "rbcsph"))
CASES = SOURCE / "cases"

# Short versions of two cases: a channel (Morris 1997 start-up Poiseuille) and the shear cell.
POISEUILLE = CASES / "poiseuille_startup.toml"
POISEUILLE_SHORT = {"time.end": 0.045, "output.interval": 0.0225}
SHEAR = CASES / "shear.toml"
SHEAR_SHORT = {"time.end": 2e-5, "output.interval": 1e-5, "output.cell_interval": 5e-6}


def sets(overrides):
    """The same overrides as the program's --set arguments."""
    out = []
    for k, v in overrides.items():
        value = str(v).lower() if isinstance(v, bool) else f'"{v}"' if isinstance(v, str) else repr(v)
        out += ["--set", f"{k}={value}"]
    return out


def run_cli(*args, check=True):
    """Run the program with one thread; returns the CompletedProcess (text)."""
    env = dict(os.environ, OMP_NUM_THREADS="1")
    r = subprocess.run([str(BINARY), *map(str, args)], capture_output=True, text=True, env=env)
    if check and r.returncode != 0:
        raise AssertionError(f"rbcsph {' '.join(map(str, args))}: exit {r.returncode}\n{r.stderr}")
    return r


@pytest.fixture
def rbcsph():
    import rbcsph as m

    m.set_threads(1)
    return m
