#!/usr/bin/env python3
"""Velocity profile of a chute run (-scene_type chute) against the steady Bagnold flow of mu(I).

Reads particles_final.csv and summary.txt of the run, bins the material by height above the
floor (one particle row per bin), and prints and plots each row's mean velocity down the slope and
its stress ratio sqrt(J2)/p. The reference is the closed-form profile
    u(z) = (5/3) u_mean [1 - (1 - z/h)^1.5]
with u_mean the Bagnold mean velocity the run printed (bagnold_mean_velocity_m_s; mu(I) only).
Writes RUN_DIR/chute-profile.png.

  scripts/plot_chute.py out/chute-bagnold
"""
import argparse
import csv
import math
import os
import sys

sys.path.insert(0, os.path.dirname(__file__))
import needs  # noqa: E402
import run_output  # noqa: E402


def profile(run_dir, dx):
    """The material of the final state by rows of height dx: (z, mean vx, mean sqrt(J2)/p)."""
    bins = {}
    for r in csv.DictReader(open(os.path.join(run_dir, "particles_final.csv"))):
        if r["kind"] != "0":
            continue
        z = float(r["z"] if "z" in r else r["y"])
        b = bins.setdefault(int(z // dx), [0, 0.0, 0.0, 0])
        b[0] += 1
        b[1] += float(r["vx"])
        p = float(r["pressure"])
        if p > 0.0:
            b[2] += float(r["von_mises"]) / math.sqrt(3.0) / p
            b[3] += 1
    return [((k + 0.5) * dx, b[1] / b[0], b[2] / b[3] if b[3] else float("nan")) for k, b in sorted(bins.items())]


def spacing(run_dir):
    """-particle_spacing of the run, from its options_used.txt."""
    for line in open(os.path.join(run_dir, "options_used.txt")):
        words = line.split()
        if len(words) == 2 and words[0] == "-particle_spacing":
            return float(words[1])
    sys.exit("%s: no -particle_spacing in options_used.txt" % run_dir)


def main():
    ap = argparse.ArgumentParser(description=__doc__, formatter_class=argparse.RawDescriptionHelpFormatter)
    ap.add_argument("run_dir")
    a = ap.parse_args()
    needs.require("matplotlib")
    import matplotlib
    matplotlib.use("Agg")
    import matplotlib.pyplot as plt

    summary = run_output.summary(a.run_dir)
    h = float(summary["chute_depth_m"])
    mean = summary.get("bagnold_mean_velocity_m_s")
    prof = profile(a.run_dir, spacing(a.run_dir))
    print("mean velocity %s m/s; Bagnold %s m/s" % (summary["mean_velocity_m_s"], mean or "(not a steady mu(I) flow)"))
    print("z/h     u (m/s)  Bagnold  sqrt(J2)/p")
    for z, u, ratio in prof:
        ref = 5.0 / 3.0 * float(mean) * (1.0 - max(1.0 - z / h, 0.0) ** 1.5) if mean else float("nan")
        print("%.3f  %.4f   %.4f   %.4f" % (z / h, u, ref, ratio))
    fig, ax = plt.subplots(figsize=(5, 4.5))
    ax.plot([u for _, u, _ in prof], [z / h for z, _, _ in prof], "o", ms=4, label="gransph (rows)")
    if mean:
        zs = [k / 100.0 for k in range(101)]
        ax.plot([5.0 / 3.0 * float(mean) * (1.0 - (1.0 - z) ** 1.5) for z in zs], zs, "k-", label="Bagnold")
    ax.set_xlabel("velocity down the slope (m/s)")
    ax.set_ylabel("z / h")
    ax.set_title("chute at %s deg" % summary["chute_angle_deg"])
    ax.legend()
    ax.grid(alpha=0.3)
    run_output.save_figure(fig, os.path.join(a.run_dir, "chute-profile.png"))


if __name__ == "__main__":
    main()
