#!/usr/bin/env python3
"""Kinetic energy against step for one or more runs (series.csv), e.g. a stable and an
unstable time step; a run stopped by the blow-up detector ends where its line ends.

    python3 scripts/plot_energy.py out/a:"CFL 0.3" out/b:"CFL 4" --out doc/figures/blowup.png
"""
import argparse
import os
import sys

import needs  # noqa: E402

needs.require("matplotlib")
import matplotlib

matplotlib.use("Agg")
import matplotlib.pyplot as plt

sys.path.insert(0, os.path.dirname(os.path.abspath(__file__)))
from run_output import labelled, read_rows, save_figure  # noqa: E402


def main():
    ap = argparse.ArgumentParser(description=__doc__, formatter_class=argparse.RawDescriptionHelpFormatter)
    ap.add_argument("runs", nargs="+", help="RUN_DIR[:label]")
    ap.add_argument("--out", default="energy.png")
    args = ap.parse_args()
    fig, ax = plt.subplots(figsize=(6.5, 4.5))
    for path, label in labelled(args.runs):
        rows = read_rows(path, "series.csv")
        steps = [int(r["step"]) for r in rows]
        ke = [max(float(r["kinetic_energy"]), 1e-30) for r in rows]
        ax.semilogy(steps, ke, label=f"{label} (last step {steps[-1]})")
    ax.set_xlabel("step")
    ax.set_ylabel("kinetic energy (J per m)")
    ax.legend()
    save_figure(fig, args.out)


if __name__ == "__main__":
    main()
