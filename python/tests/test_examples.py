"""The examples run (shortened where they take long) and write their figures."""
import os
import subprocess
import sys

from conftest import SHEAR, SHEAR_SHORT, SOURCE

EXAMPLES = SOURCE / "examples"


def run_example(name, *args, cwd):
    paths = os.environ.get("PYTHONPATH", "").split(os.pathsep)
    env = dict(os.environ, OMP_NUM_THREADS="1", PYTHONPATH=os.pathsep.join(os.path.abspath(p) for p in paths if p))
    r = subprocess.run([sys.executable, str(EXAMPLES / name), *map(str, args)], capture_output=True, text=True,
                       env=env, cwd=cwd, timeout=120)
    assert r.returncode == 0, r.stdout + r.stderr
    return r.stdout


def test_relax_outline(tmp_path):
    out = run_example("relax_outline.py", "--out", tmp_path / "relaxed.png", cwd=tmp_path)
    assert "converged True" in out
    assert (tmp_path / "relaxed.png").stat().st_size > 0
    # The user's own outline from a file.
    outline = tmp_path / "outline.csv"
    outline.write_text("x,y\n" + "\n".join(f"{x:.9g},{y:.9g}" for x, y in [
        (3e-6, 0), (2e-6, 2e-6), (0, 2.5e-6), (-2e-6, 2e-6), (-3e-6, 0), (-2e-6, -2e-6), (0, -1e-6), (2e-6, -2e-6)]))
    out = run_example("relax_outline.py", "--outline", outline, "--particles", 44, "--out", tmp_path / "b.png",
                      cwd=tmp_path)
    assert "converged True" in out


def test_stiffness_sweep_shortened(tmp_path):
    out = run_example("stiffness_sweep.py", "--end", 4e-6, "--scales", "1,10", "--samples", 2, "--out",
                      tmp_path / "sweep.png", cwd=tmp_path)
    assert out.count("stiffness_scale") == 2
    assert (tmp_path / "sweep.png").stat().st_size > 0


def test_plot_frame_of_a_run(rbcsph, tmp_path):
    rbcsph.run_case(SHEAR, tmp_path / "run", overrides=SHEAR_SHORT, plots=False)
    out = run_example("plot_frame.py", tmp_path / "run", "--time", 1e-5, cwd=tmp_path)
    assert "frame at t = 1e-05 s" in out
    assert (tmp_path / "run" / "frame.png").stat().st_size > 0
