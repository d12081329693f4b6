#!/usr/bin/env python3
"""Velocity profile of a chute run (-scene_type chute) against its law's steady flow in closed form.

Reads particles_final.csv and summary.txt of the run, bins the material by height above the
floor (one particle row per bin), and prints and plots each row's mean velocity down the slope and
its stress ratio sqrt(J2)/p. The reference is the closed-form steady profile the run printed
(mu(I): Bagnold's; the viscoplastic Drucker-Prager law: Perzyna's; doc/chute.md)
    u(z) = C [a^n - max(a - z, 0)^n]
from summary.txt (steady_profile_coefficient, _exponent, steady_shear_depth_m).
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
    value = run_output.options_used(run_dir).get("-particle_spacing")
    if not value:
        sys.exit("%s: no -particle_spacing in options_used.txt" % run_dir)
    return float(value)


def main():
    ap = argparse.ArgumentParser(description=__doc__, formatter_class=argparse.RawDescriptionHelpFormatter)
    ap.add_argument("run_dir")
    args = ap.parse_args()
    needs.require("matplotlib")
    import matplotlib
    matplotlib.use("Agg")
    import matplotlib.pyplot as plt

    summary = run_output.summary(args.run_dir)
    h = float(summary["chute_depth_m"])
    steady = "steady_profile_coefficient" in summary
    if steady:
        C, n, a = (float(summary[k]) for k in ("steady_profile_coefficient", "steady_profile_exponent",
                                                "steady_shear_depth_m"))

    def closed_form(z):
        return C * (a ** n - max(a - min(max(z, 0.0), h), 0.0) ** n) if steady else float("nan")
    prof = profile(args.run_dir, spacing(args.run_dir))
    print("mean velocity %s m/s; steady flow %s" % (summary["mean_velocity_m_s"], "%s m/s (%s)" % (
        summary["steady_mean_velocity_m_s"], summary["steady_flow_law"]) if steady else "(none in closed form)"))
    print("z/h     u (m/s)  closed form  sqrt(J2)/p")
    for z, u, ratio in prof:
        print("%.3f  %.4f   %.4f       %.4f" % (z / h, u, closed_form(z), ratio))
    fig, ax = plt.subplots(figsize=(5, 4.5))
    ax.plot([u for _, u, _ in prof], [z / h for z, _, _ in prof], "o", ms=4, label="gransph (rows)")
    if steady:
        zs = [h * k / 100.0 for k in range(101)]
        ax.plot([closed_form(z) for z in zs], [z / h for z in zs], "k-", label=summary["steady_flow_law"])
    ax.set_xlabel("velocity down the slope (m/s)")
    ax.set_ylabel("z / h")
    ax.set_title("chute at %s deg" % summary["chute_angle_deg"])
    ax.legend()
    ax.grid(alpha=0.3)
    run_output.save_figure(fig, os.path.join(args.run_dir, "chute-profile.png"))


if __name__ == "__main__":
    main()
