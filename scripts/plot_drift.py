#!/usr/bin/env python3
"""Long-run drift of a silo held closed (inputs/stability/silo-closed-drift.opts): kinetic
energy relative to M g H against step (series.csv), and from the snapshots the creep of the
free surface and the largest change of any particle's pressure since the first snapshot.

    python3 scripts/plot_drift.py out/silo-closed-drift --height 1.2 --out doc/figures/drift.png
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
from run_output import read_rows, read_snapshots, save_figure  # noqa: E402


def main():
    ap = argparse.ArgumentParser(description=__doc__, formatter_class=argparse.RawDescriptionHelpFormatter)
    ap.add_argument("run")
    ap.add_argument("--height", type=float, required=True, help="fill height H (m)")
    ap.add_argument("--gravity", type=float, default=9.81)
    ap.add_argument("--out", default="drift.png")
    args = ap.parse_args()
    rows = read_rows(args.run, "series.csv")
    step = np.array([int(r["step"]) for r in rows])
    ke = np.array([float(r["kinetic_energy"]) for r in rows])
    mass = np.array([float(r["mass"]) for r in rows])
    rel_ke = ke / (mass * args.gravity * args.height)
    snaps = read_snapshots(args.run)
    first = snaps[0]
    order0 = np.argsort(first["gid"])
    mat0 = first["kind"][order0] == 0
    p0 = first["pressure"][order0][mat0]
    z0 = first["position"][order0][mat0][:, -1]
    top = z0 > z0.max() - 0.5 * (z0.max() - z0.min()) / 60
    times, surface, dp = [], [], []
    scale = np.abs(p0).max()
    for s in snaps:
        order = np.argsort(s["gid"])
        mat = s["kind"][order] == 0
        z = s["position"][order][mat][:, -1]
        p = s["pressure"][order][mat]
        times.append(s["time"])
        surface.append((z[top] - z0[top]).mean())
        # Relative to the largest pressure in the bed (particles near the surface carry ~0).
        dp.append(np.abs(p - p0).max() / scale)
    fig, (a1, a2) = plt.subplots(1, 2, figsize=(11, 4))
    a1.semilogy(step, np.maximum(rel_ke, 1e-30))
    a1.set_xlabel("step")
    a1.set_ylabel("kinetic energy / (M g H)")
    a2.plot(times, np.array(surface) * 1e6, label="free-surface creep (um)")
    a2.plot(times, np.array(dp) * 100, label="max |p - p(first)| / p_max (%)")
    a2.set_xlabel("time (s)")
    a2.legend()
    save_figure(fig, args.out)
    print(f"steps {step[-1]}: max KE/(M g H) over the run {rel_ke[1:].max():.3e}, final {rel_ke[-1]:.3e}")
    print(f"free surface moved {surface[-1] * 1e6:.3f} um (max |{np.abs(surface).max() * 1e6:.3f}| um) over "
          f"{times[-1] - times[0]:.2f} s; largest pressure change {max(dp) * 100:.4f}% of p_max")


if __name__ == "__main__":
    main()
