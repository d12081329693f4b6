#!/usr/bin/env python3
"""Pressure noise, remedy off and on: the RMS difference between a particle's pressure and its
Shepard average over interior particles (series.csv, column pressure_noise: run with
-output_pressure_noise), relative to
rho0 g H, and for silo runs the mean bottom pressure (silo_wall.csv) against time.

    python3 scripts/plot_noise.py out/a:"no filter" out/b:"filter every 10" --rho 2260 --height 1.5 \
        --out doc/figures/pressure_noise.png
Prints, per run, the mean relative noise before and after the outlet opens (--open) and the
bottom-pressure oscillation (standard deviation of its step-to-step change) after it.
"""
import argparse
import os
import sys

import needs  # noqa: E402

needs.require("matplotlib", "numpy")
import matplotlib

matplotlib.use("Agg")
import matplotlib.pyplot as plt
import numpy as np

sys.path.insert(0, os.path.dirname(os.path.abspath(__file__)))
from run_output import labelled, read_rows, save_figure  # noqa: E402


def main():
    ap = argparse.ArgumentParser(description=__doc__, formatter_class=argparse.RawDescriptionHelpFormatter)
    ap.add_argument("runs", nargs="+", help="RUN_DIR[:label]")
    ap.add_argument("--rho", type=float, required=True, help="bulk density rho0 (kg/m^3)")
    ap.add_argument("--height", type=float, required=True, help="fill height H (m)")
    ap.add_argument("--gravity", type=float, default=9.81)
    ap.add_argument("--open", type=float, default=None, help="time the outlet opens (s)")
    ap.add_argument("--out", default="pressure_noise.png")
    args = ap.parse_args()
    ref = args.rho * args.gravity * args.height
    fig, (ax1, ax2) = plt.subplots(1, 2, figsize=(11, 4))
    print("| run | noise / rho g H, at rest | noise / rho g H, flowing | bottom-pressure jitter / rho g H |")
    print("|---|---|---|---|")
    for path, label in labelled(args.runs):
        rows = read_rows(path, "series.csv")
        t = np.array([float(r["time"]) for r in rows])
        noise = np.array([float(r["pressure_noise"]) for r in rows]) / ref
        keep = noise > 0
        ax1.plot(t[keep], noise[keep], label=label, lw=0.8)
        t_open = args.open if args.open is not None else t[-1]
        rest = noise[keep & (t < t_open) & (t > 0.5 * t_open)]
        flow = noise[keep & (t > t_open)]
        jitter = float("nan")
        wall = os.path.join(path, "silo_wall.csv")
        if os.path.exists(wall):
            bottom = [r for r in read_rows(path, "silo_wall.csv") if r["kind"] == "bottom"]
            tb = np.array([float(r["time"]) for r in bottom])
            pb = np.array([float(r["normal_stress"]) for r in bottom]) / ref
            ax2.plot(tb, pb, label=label, lw=0.8)
            after = pb[tb > t_open]
            if len(after) > 2:
                jitter = float(np.std(np.diff(after)))
        print(f"| {label} | {rest.mean() if len(rest) else float('nan'):.4f} | "
              f"{flow.mean() if len(flow) else float('nan'):.4f} | {jitter:.4f} |")
    ax1.set_xlabel("time (s)")
    ax1.set_ylabel("RMS(p - Shepard average of p) / rho0 g H")
    ax1.set_yscale("log")
    ax1.legend()
    ax2.set_xlabel("time (s)")
    ax2.set_ylabel("mean bottom normal stress / rho0 g H")
    if args.open is not None:
        for ax in (ax1, ax2):
            ax.axvline(args.open, color="grey", lw=0.5, ls="--")
    ax2.legend()
    save_figure(fig, args.out)


if __name__ == "__main__":
    main()
