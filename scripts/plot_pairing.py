#!/usr/bin/env python3
"""Pairing instability: the distribution of nearest-neighbour distances (over dx) of the
material particles at the end of runs with different kernels and h/dx (particles_final.csv).
A kernel that pairs shows a population of particles far closer than dx.

    python3 scripts/plot_pairing.py out/a:"cubic, h = 2 dx" out/b:"Wendland, h = 2 dx" --dx 0.005 \
        --out doc/figures/pairing.png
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
from run_output import final_material, labelled, nearest_neighbour_distances, save_figure  # noqa: E402


def main():
    ap = argparse.ArgumentParser(description=__doc__, formatter_class=argparse.RawDescriptionHelpFormatter)
    ap.add_argument("runs", nargs="+", help="RUN_DIR[:label]")
    ap.add_argument("--dx", type=float, required=True)
    ap.add_argument("--out", default="pairing.png")
    args = ap.parse_args()
    fig, ax = plt.subplots(figsize=(6.5, 4.5))
    print("| run | particles | min NN / dx | 1st percentile | share closer than 0.5 dx |")
    print("|---|---|---|---|---|")
    for path, label in labelled(args.runs):
        rows, up = final_material(path)
        cols = ["x", "y", "z"] if up == "z" else ["x", "y"]
        x = np.array([[float(r[c]) for c in cols] for r in rows])
        nn = nearest_neighbour_distances(x, 2.0 * args.dx) / args.dx
        ax.hist(nn, bins=np.linspace(0, 1.5, 61), histtype="step", label=label, density=True)
        print(f"| {label} | {len(nn)} | {nn.min():.3f} | {np.percentile(nn, 1):.3f} | {(nn < 0.5).mean() * 100:.1f}% |")
    ax.set_xlabel("nearest-neighbour distance / dx")
    ax.set_ylabel("probability density")
    ax.legend()
    save_figure(fig, args.out)


if __name__ == "__main__":
    main()
