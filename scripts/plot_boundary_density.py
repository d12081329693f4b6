#!/usr/bin/env python3
"""Boundary deficiency: density against height in a column at rest for several density
methods (particles_final.csv of each run), and a table of the density of the layers next to
the floor and the free surface and of the gap between the material and the floor.

    python3 scripts/plot_boundary_density.py out/a:continuity out/b:summation --dx 0.01 --rho 2260 \
        --out doc/figures/boundary_density.png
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
from run_output import final_material, labelled, save_figure  # noqa: E402


def material(run_dir):
    rows, up = final_material(run_dir)
    height = np.array([float(r[up]) for r in rows])
    rho = np.array([float(r["rho"]) for r in rows])
    return height, rho


def main():
    ap = argparse.ArgumentParser(description=__doc__, formatter_class=argparse.RawDescriptionHelpFormatter)
    ap.add_argument("runs", nargs="+", help="RUN_DIR[:label]")
    ap.add_argument("--dx", type=float, required=True)
    ap.add_argument("--rho", type=float, required=True)
    ap.add_argument("--out", default="boundary_density.png")
    args = ap.parse_args()
    fig, ax = plt.subplots(figsize=(6, 5))
    print("| density method | bottom layer rho/rho0 | top layer rho/rho0 | interior rho/rho0 | floor gap / dx |")
    print("|---|---|---|---|---|")
    for path, label in labelled(args.runs):
        z, rho = material(path)
        r = rho / args.rho
        ax.plot(r, z, ".", ms=2, label=label)
        bottom = r[z < z.min() + 0.5 * args.dx]
        top = r[z > z.max() - 0.5 * args.dx]
        mid = r[(z > z.min() + 4 * args.dx) & (z < z.max() - 4 * args.dx)]
        print(f"| {label} | {bottom.mean():.4f} | {top.mean():.4f} | {mid.mean():.4f} | {z.min() / args.dx:.3f} |")
    ax.set_xlabel("rho / rho0")
    ax.set_ylabel("height (m)")
    ax.legend()
    save_figure(fig, args.out)


if __name__ == "__main__":
    main()
