#!/usr/bin/python3
"""Figures of a channel run (rbcsph run cases/*_startup.toml): velocity profiles against the
analytic start-up solution at several times (as Morris, Fox & Zhu 1997, figs. 3-4), and the
error and kinetic energy against time.

    /usr/bin/python3 scripts/plot_channel.py RUN_DIR   ->  RUN_DIR/profiles.png, RUN_DIR/errors.png
"""
import json
import sys
from pathlib import Path

import matplotlib

matplotlib.use("Agg")
import matplotlib.pyplot as plt  # noqa: E402
import numpy as np  # noqa: E402

from csv_table import read_csv  # noqa: E402  (scripts/csv_table.py, beside this file)


def main(run):
    run = Path(run)
    prof = read_csv(run / "profiles.csv")
    summary = json.loads((run / "summary.json").read_text())
    times = np.unique(prof["time"])
    # The Morris 1997 comparison times are 1/40, 1/20, 1/8, 1/4 of the case's end (0.9 s) and the
    # end itself (steady): pick the frames nearest those fractions.
    fractions = [0.025, 0.05, 0.125, 0.25, 1.0]
    pick = sorted({times[np.argmin(np.abs(times - f * times[-1]))] for f in fractions} - {0.0})
    fig, ax = plt.subplots(figsize=(6.4, 4.8))
    colors = plt.cm.viridis(np.linspace(0, 0.9, len(pick)))
    for t, col in zip(pick, colors):
        m = prof["time"] == t
        y = prof["y"][m] * 1e6
        ax.plot(prof["vx_analytic"][m], y, "-", color=col, lw=1.2)
        ax.plot(prof["vx"][m], y, "o", color=col, ms=3, label=f"t = {t:.4g} s")
    ax.set_xlabel("x-velocity (m/s)")
    ax.set_ylabel("y (um)")
    ax.set_title("SPH (dots) vs analytic start-up solution (lines)")
    ax.legend(fontsize=8)
    fig.tight_layout()
    fig.savefig(run / "profiles.png", dpi=130)
    plt.close(fig)

    fig, (a1, a2) = plt.subplots(1, 2, figsize=(9, 3.6))
    t = np.array(summary["profile_times_s"])
    a1.semilogy(t[1:], np.array(summary["profile_error_linf"])[1:], "o-", ms=3, label="Linf")
    a1.semilogy(t[1:], np.array(summary["profile_error_l2"])[1:], "s-", ms=3, label="L2")
    a1.set_xlabel("time (s)")
    a1.set_ylabel("error / peak speed")
    a1.legend()
    series = read_csv(run / "series.csv")
    a2.plot(series["time"], series["kinetic_energy"], "-")
    a2.set_xlabel("time (s)")
    a2.set_ylabel("kinetic energy (J/m)")
    fig.tight_layout()
    fig.savefig(run / "errors.png", dpi=130)
    plt.close(fig)


if __name__ == "__main__":
    if len(sys.argv) != 2:
        sys.exit(__doc__)
    main(sys.argv[1])
