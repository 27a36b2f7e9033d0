"""Ctrl-C while C++ steps with the GIL released: KeyboardInterrupt between two steps, the state
intact (Simulation.step), or a checkpoint written (run_case), as the program does on SIGINT."""
import os
import subprocess
import sys
import textwrap

from conftest import POISEUILLE, SHEAR


def run_python(code):
    env = dict(os.environ, OMP_NUM_THREADS="1")
    r = subprocess.run([sys.executable, "-c", textwrap.dedent(code)], capture_output=True, text=True, env=env,
                       timeout=60)
    assert r.returncode == 0, r.stderr
    return r.stdout


PRELUDE = """
    import os, signal, threading
    import rbcsph
    def interrupt_in(seconds):
        threading.Timer(seconds, lambda: os.kill(os.getpid(), signal.SIGINT)).start()
"""


def test_ctrl_c_during_step_keeps_the_state():
    out = run_python(PRELUDE + f"""
    sim = rbcsph.Case.from_file({str(POISEUILLE)!r}).build()
    interrupt_in(0.5)
    try:
        sim.step(10**9)
        print("not interrupted")
    except KeyboardInterrupt:
        n = sim.step_count
        assert 0 < n < 10**9 and abs(sim.time - n * sim.dt) < 1e-9 * sim.time
        sim.step(2)
        assert sim.step_count == n + 2
        print("interrupted", n)
    """)
    assert out.startswith("interrupted"), out


def test_ctrl_c_during_run_case_writes_a_checkpoint(tmp_path):
    out = tmp_path / "run"
    text = run_python(PRELUDE + f"""
    interrupt_in(2.0)
    try:
        rbcsph.run_case({str(SHEAR)!r}, {str(out)!r}, plots=False)
        print("not interrupted")
    except KeyboardInterrupt as e:
        assert "checkpoint written" in str(e), str(e)
        print("interrupted")
    sim = rbcsph.Simulation.resume({str(out)!r})
    assert sim.step_count > 0
    """)
    assert text.startswith("interrupted"), text
    assert (out / "checkpoint.bin").exists()


def test_the_gil_is_released_while_stepping(rbcsph):
    import threading

    sim = rbcsph.Case.from_file(POISEUILLE).build()
    ticks = []
    stop = threading.Event()

    def count():
        while not stop.is_set():
            ticks.append(1)

    t = threading.Thread(target=count)
    t.start()
    before = len(ticks)
    sim.step(3000)  # about a second, in C++
    during = len(ticks) - before
    stop.set()
    t.join()
    assert during > 1000, during  # the other thread ran while C++ stepped
