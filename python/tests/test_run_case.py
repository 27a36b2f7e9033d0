"""run_case does what `rbcsph run` does: the same run directory, byte for byte apart from
timings (run.json's times and host, summary.json's "timing")."""
import json

import pytest

from conftest import POISEUILLE, POISEUILLE_SHORT, SHEAR, SHEAR_SHORT, run_cli, sets


def compare_run_dirs(a, b):
    files_a = sorted(p.relative_to(a) for p in a.rglob("*") if p.is_file())
    files_b = sorted(p.relative_to(b) for p in b.rglob("*") if p.is_file())
    assert files_a == files_b
    assert files_a, "no files written"
    for rel in files_a:
        da, db = (a / rel).read_bytes(), (b / rel).read_bytes()
        if rel.name == "summary.json":
            ja, jb = json.loads(da), json.loads(db)
            ja.pop("timing"), jb.pop("timing")
            assert ja == jb, rel
        elif rel.name == "run.json":  # the same build and threads; times and paths differ
            ja, jb = json.loads(da), json.loads(db)
            for k in ("start_time", "end_time", "command"):
                ja.pop(k), jb.pop(k)
            assert ja == jb
        else:
            assert da == db, f"{rel} differs"


@pytest.mark.parametrize("case,overrides", [(POISEUILLE, POISEUILLE_SHORT), (SHEAR, SHEAR_SHORT)],
                         ids=["channel", "cell"])
def test_python_and_cli_write_the_same_run(rbcsph, tmp_path, case, overrides):
    cli, py = tmp_path / "cli", tmp_path / "py"
    run_cli("run", case, "--out", cli, *sets(overrides), "--no-plots", "--threads", 1)
    summary = rbcsph.run_case(case, py, overrides=overrides, threads=1, plots=False)
    assert summary["status"] == "ok"
    compare_run_dirs(cli, py)
    run = json.loads((py / "run.json").read_text())
    assert run["threads"] == 1
    assert run["command"].startswith(f"rbcsph run {case} --out {py} --set ")


def test_run_case_refuses_a_non_empty_directory_and_resumes(rbcsph, tmp_path):
    out = tmp_path / "run"
    rbcsph.run_case(POISEUILLE, out, overrides=POISEUILLE_SHORT, plots=False)
    with pytest.raises(rbcsph.InputError):
        rbcsph.run_case(POISEUILLE, out, overrides=POISEUILLE_SHORT, plots=False)
    rbcsph.run_case(POISEUILLE, out, overrides=POISEUILLE_SHORT, plots=False, overwrite=True)
    # Resume extends the run, as `rbcsph run --resume DIR --set time.end=...` does.
    summary = rbcsph.run_case(out=out, resume=True, overrides={"time.end": 0.0675}, plots=False)
    assert summary["status"] == "ok"
    assert len(list((out / "frames").glob("*.vtu"))) == 4
