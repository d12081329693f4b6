#!/usr/bin/env python3
"""Rubber-ring collision (inputs/stability/rings.opts): particle positions at chosen times for
one or more runs (e.g. artificial stress on and off), and a table of the smallest particle
separation over dx at every snapshot.

    python3 scripts/plot_rings.py out/rings-on:"artificial stress" out/rings-off:"none" \
        --dx 0.001 --times 0 2e-4 4e-4 6e-4 --out doc/figures/rings.png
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
from run_output import labelled, nearest_neighbour_distances, read_snapshots, save_figure  # noqa: E402


def main():
    ap = argparse.ArgumentParser(description=__doc__, formatter_class=argparse.RawDescriptionHelpFormatter)
    ap.add_argument("runs", nargs="+", help="RUN_DIR[:label]")
    ap.add_argument("--dx", type=float, required=True, help="initial particle spacing (m)")
    ap.add_argument("--times", type=float, nargs="+", default=[0.0, 2e-4, 4e-4, 6e-4])
    ap.add_argument("--out", default="rings.png")
    args = ap.parse_args()
    runs = []
    for path, label in labelled(args.runs):
        runs.append((read_snapshots(path), label))
    fig, axes = plt.subplots(len(runs), len(args.times), figsize=(3.0 * len(args.times), 2.0 * len(runs)),
                             squeeze=False)
    print("| run | time (s) | min separation / dx | particles closer than 0.3 dx |")
    print("|---|---|---|---|")
    for row, (snaps, label) in enumerate(runs):
        for snap in snaps:
            nn = nearest_neighbour_distances(snap["position"], 2.0 * args.dx) / args.dx
            snap["nn"] = nn
        for col, t in enumerate(args.times):
            snap = min(snaps, key=lambda s: abs(s["time"] - t))
            ax = axes[row][col]
            x = snap["position"]
            ax.scatter(x[:, 0], x[:, 1], s=0.3, c=snap["pressure"], cmap="coolwarm", linewidths=0)
            ax.set_aspect("equal")
            ax.set_xlim(-0.15, 0.15)
            ax.set_ylim(-0.06, 0.06)
            ax.set_xticks([])
            ax.set_yticks([])
            ax.set_title(f"{label}, t = {snap['time'] * 1e6:.0f} us", fontsize=8)
            close = int((snap["nn"] < 0.3).sum())
            print(f"| {label} | {snap['time']:.3g} | {snap['nn'].min():.3f} | {close} |")
    save_figure(fig, args.out)


if __name__ == "__main__":
    main()
