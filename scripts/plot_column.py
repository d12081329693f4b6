#!/usr/bin/env python3
"""Picture of a column-collapse particle file (particles_final.csv): material coloured by a
chosen field, walls in grey. Usage: plot_column.py RUN_DIR [--field marker|pressure|...] [-o PNG]"""
import argparse
import csv
import os
import sys

import needs  # noqa: E402

needs.require("matplotlib")
import matplotlib
matplotlib.use("Agg")
import matplotlib.pyplot as plt


def read_rows(path):
    with open(path, newline="") as f:
        return list(csv.DictReader(f))


def main():
    ap = argparse.ArgumentParser(description=__doc__)
    ap.add_argument("run_dir")
    ap.add_argument("--field", default="marker")
    ap.add_argument("--file", default="particles_final.csv")
    ap.add_argument("-o", "--output", default=None)
    ap.add_argument("--initial", nargs=2, type=float, metavar=("L0", "H0"),
                    help="outline of the initial column")
    a = ap.parse_args()
    rows = read_rows(os.path.join(a.run_dir, a.file))
    if not rows:
        sys.exit("no particles in " + a.file)
    three_d = "z" in rows[0]
    up = "z" if three_d else "y"
    mat = [r for r in rows if r["kind"] == "0"]
    wall = [r for r in rows if r["kind"] == "1"]
    if three_d:  # a slice through the middle of the channel
        ys = sorted(float(r["y"]) for r in mat)
        mid = ys[len(ys) // 2]
        dy = (ys[-1] - ys[0]) / 20 + 1e-12
        mat = [r for r in mat if abs(float(r["y"]) - mid) < dy]
        wall = [r for r in wall if abs(float(r["y"]) - mid) < dy]
    fig, ax = plt.subplots(figsize=(10, 3.5))
    ax.scatter([float(r["x"]) for r in wall], [float(r[up]) for r in wall], s=2, c="0.7")
    sc = ax.scatter([float(r["x"]) for r in mat], [float(r[up]) for r in mat], s=3,
                    c=[float(r[a.field]) for r in mat], cmap="viridis")
    fig.colorbar(sc, ax=ax, label=a.field)
    if a.initial:
        L0, H0 = a.initial
        ax.plot([0, L0, L0], [H0, H0, 0], "r--", lw=1, label="initial column")
        ax.legend(loc="upper right")
    ax.set_aspect("equal")
    ax.set_xlabel("x (m)")
    ax.set_ylabel(up + " (m)")
    out = a.output or os.path.join(a.run_dir, "column.png")
    fig.tight_layout()
    fig.savefig(out, dpi=130)
    print(out)


if __name__ == "__main__":
    main()
