#!/usr/bin/env python3
"""Final profile of a column collapse run: run-out and height, against the scaling law.

Reads RUN_DIR/particles_final.csv and summary.txt and prints
  - the final height at the back wall and the largest height,
  - the run-out: the front of the connected deposit (material beyond a gap wider than two
    particle spacings along x is left out: single particles that slid ahead), and the toe of
    the deposit thicker than two particle layers,
  - the normalised run-out (L - L0)/L0 against Lube et al. (2005), 1.2 a for aspect ratio a.
Usage: column_profile.py RUN_DIR --spacing DX
"""
import argparse
import csv
import os


def deposit_profile(run_dir, dx):
    """(connected front, toe, height at the wall, L0, H0, furthest particle) of a finished run."""
    summary = dict(line.strip().split(": ", 1) for line in open(os.path.join(run_dir, "summary.txt")) if ": " in line)
    L0, H0 = float(summary["initial_length_m"]), float(summary["initial_height_m"])
    rows = [r for r in csv.DictReader(open(os.path.join(run_dir, "particles_final.csv"))) if r["kind"] == "0"]
    up = "z" if "z" in rows[0] else "y"
    pts = sorted((float(r["x"]), float(r[up])) for r in rows)
    front = pts[0][0]
    for (x0, _), (x1, _) in zip(pts, pts[1:]):
        if x1 - x0 > 2 * dx:
            break
        front = x1
    front += 0.5 * dx
    # Surface height in bins one spacing wide; the toe is the last bin thicker than 2 layers.
    bins = {}
    for x, z in pts:
        b = int(x // dx)
        bins[b] = max(bins.get(b, -1.0), z + 0.5 * dx)
    toe = max((b + 1) * dx for b, h in bins.items() if h >= 2 * dx)
    wall_height = max(h for b, h in bins.items() if b <= 1)
    return front, toe, wall_height, L0, H0, float(summary["runout_m"])


def main():
    ap = argparse.ArgumentParser(description=__doc__, formatter_class=argparse.RawDescriptionHelpFormatter)
    ap.add_argument("run_dir")
    ap.add_argument("--spacing", type=float, required=True)
    a = ap.parse_args()
    front, toe, wall_height, L0, H0, furthest = deposit_profile(a.run_dir, a.spacing)
    a_ratio = H0 / L0
    print(f"run: {a.run_dir}")
    print(f"initial column L0 = {L0:g} m, H0 = {H0:g} m, aspect ratio a = {a_ratio:.3g}")
    print(f"final height at the wall: {wall_height:.4g} m (H/H0 = {wall_height / H0:.3f})")
    print(f"run-out, connected front: {front:.4g} m  ((L-L0)/L0 = {(front - L0) / L0:.3f})")
    print(f"run-out, toe of the deposit thicker than 2 layers: {toe:.4g} m  ((L-L0)/L0 = {(toe - L0) / L0:.3f})")
    print(f"Lube et al. 2005 scaling (L-L0)/L0 = 1.2 a = {1.2 * a_ratio:.3f}  ->  L = {L0 * (1 + 1.2 * a_ratio):.4g} m")
    print(f"furthest single particle: {furthest:.4g} m")


if __name__ == "__main__":
    main()
