#!/usr/bin/env python3
"""Accuracy against cost: runs a sweep of spacing, kernel and h/dx on the column collapse and
the plane-strain silo, and draws core-seconds (log x) against error (y) with the Pareto front
and the defaults marked. Writes the chart and a Markdown table (doc/performance.md has both).

    python3 scripts/pareto.py --out doc/figures/pareto.png --table runs/pareto.md [--quick]

Errors:
  column: |run-out - reference| / reference for the front of the connected deposit
          (scripts/column_profile.py), reference = the default kernel at dx = 2 mm; Bui et al.'s
          measured run-out is not available here.
  silo:   |W - Beverloo| / Beverloo (slot form) for the mean flow rate 0.5-1.2 s after opening,
          and |W - W_finest| / W_finest.
Run on an idle machine: core-seconds are wall seconds x ranks (1 here). Runs already in
--work (a summary.txt) are reused unless --fresh, so the chart can be redrawn without rerunning.
"""
import argparse
import csv
import os
import subprocess
import sys

import matplotlib

matplotlib.use("Agg")
import matplotlib.pyplot as plt

sys.path.insert(0, os.path.dirname(os.path.abspath(__file__)))
from column_profile import deposit_profile  # noqa: E402

ROOT = os.path.dirname(os.path.dirname(os.path.abspath(__file__)))
EXE = os.path.join(ROOT, "build", "gransph")
KERNELS = [("wendland_c2", 1.3), ("cubic", 1.3), ("cubic", 2.0), ("quintic", 2.0)]
DEFAULT = ("wendland_c2", 1.3)


FRESH = False


def run(opts, out):
    if not FRESH and os.path.exists(os.path.join(out, "summary.txt")):
        with open(os.path.join(out, "summary.txt")) as f:
            return dict(line.strip().split(": ", 1) for line in f if ": " in line)
    env = dict(os.environ, OMPI_ALLOW_RUN_AS_ROOT="1", OMPI_ALLOW_RUN_AS_ROOT_CONFIRM="1")
    cmd = [EXE] + opts + ["-output_dir", out, "-output_progress_every", "100000000"]
    subprocess.run(cmd, check=True, env=env, stdout=subprocess.DEVNULL)
    with open(os.path.join(out, "summary.txt")) as f:
        return dict(line.strip().split(": ", 1) for line in f if ": " in line)


def silo_rate(out, t0, t1):
    with open(os.path.join(out, "silo.csv")) as f:
        rows = [r for r in csv.DictReader(f) if t0 <= float(r["time"]) <= t1]
    return sum(float(r["flow_rate"]) for r in rows) / len(rows)


def pareto(points):
    """Indices of points not dominated in (cost, error)."""
    front = []
    for i, (c, e) in enumerate(points):
        if not any((c2 <= c and e2 <= e) and (c2 < c or e2 < e) for c2, e2 in points):
            front.append(i)
    return front


def main():
    ap = argparse.ArgumentParser(description=__doc__, formatter_class=argparse.RawDescriptionHelpFormatter)
    ap.add_argument("--out", default="pareto.png")
    ap.add_argument("--table", default=None)
    ap.add_argument("--work", default=os.path.join(ROOT, "runs", "pareto"))
    ap.add_argument("--quick", action="store_true", help="coarser sweep (a few minutes)")
    ap.add_argument("--fresh", action="store_true", help="rerun every case even if its run directory exists")
    args = ap.parse_args()
    global FRESH
    FRESH = args.fresh
    os.makedirs(args.work, exist_ok=True)
    col_opts = ["-options_file", os.path.join(ROOT, "inputs", "column-bui2008.opts"), "-time_end", "1.0"]
    silo_opts = ["-options_file", os.path.join(ROOT, "inputs", "silo-plane-strain.opts"), "-time_end", "1.2",
                 "-silo_particles_interval", "0"]
    col_dx = [0.01, 0.005] if args.quick else [0.01, 0.005, 0.0025]
    silo_dx = [0.04] if args.quick else [0.04, 0.02]
    rows = []  # case, dx, kernel, h, core-seconds, value, error, error2
    ref_dir = os.path.join(args.work, "column-ref")
    ref = run(col_opts + ["-particle_spacing", "0.002"], ref_dir)
    ref_runout = deposit_profile(ref_dir, 0.002)[0]
    print(f"column reference (Wendland C2, h = 1.3 dx, dx = 2 mm): run-out {ref_runout:.4f} m, "
          f"{float(ref['wall_seconds']):.1f} s", flush=True)
    for dx in col_dx:
        for k, h in KERNELS:
            out = os.path.join(args.work, f"column-{k}-{h}-{dx}")
            s = run(col_opts + ["-particle_spacing", str(dx), "-kernel_type", k, "-kernel_h_ratio", str(h)], out)
            r = deposit_profile(out, dx)[0]
            rows.append(("column", dx, k, h, float(s["wall_seconds"]), r, abs(r - ref_runout) / ref_runout, None))
            print(rows[-1], flush=True)
    silo_runs = []
    for dx in silo_dx:
        for k, h in KERNELS:
            out = os.path.join(args.work, f"silo-{k}-{h}-{dx}")
            s = run(silo_opts + ["-particle_spacing", str(dx), "-kernel_type", k, "-kernel_h_ratio", str(h)], out)
            silo_runs.append((dx, k, h, float(s["wall_seconds"]), silo_rate(out, 0.7, 1.2), float(s["beverloo_kg_s"])))
            print(silo_runs[-1], flush=True)
    if not args.quick:  # the finest silo: the default kernel only
        out = os.path.join(args.work, "silo-ref")
        s = run(silo_opts + ["-particle_spacing", "0.01"], out)
        silo_runs.append((0.01, DEFAULT[0], DEFAULT[1], float(s["wall_seconds"]), silo_rate(out, 0.7, 1.2),
                          float(s["beverloo_kg_s"])))
        print(silo_runs[-1], flush=True)
    finest = min(silo_runs, key=lambda r: (r[0], (r[1], r[2]) != DEFAULT))
    for dx, k, h, wall, w, bev in silo_runs:
        rows.append(("silo", dx, k, h, wall, w, abs(w - bev) / bev, abs(w - finest[4]) / finest[4]))

    fig, axes = plt.subplots(1, 2, figsize=(12, 4.8))
    for ax, case, title in ((axes[0], "column", "column collapse: run-out vs finest run"),
                            (axes[1], "silo", "plane-strain silo: W vs Beverloo")):
        pts = [r for r in rows if r[0] == case]
        for k, h in KERNELS:
            sel = [r for r in pts if (r[2], r[3]) == (k, h)]
            ax.plot([r[4] for r in sel], [r[6] for r in sel], "o-", label=f"{k}, h = {h} dx")
            for r in sel:
                ax.annotate(f"{r[1] * 1000:g} mm", (r[4], r[6]), fontsize=7, textcoords="offset points", xytext=(3, 3))
        front = pareto([(r[4], r[6]) for r in pts])
        fr = sorted((pts[i] for i in front), key=lambda r: r[4])
        ax.step([r[4] for r in fr], [r[6] for r in fr], "k--", where="post", lw=0.8, label="Pareto front")
        d = [r for r in pts if (r[2], r[3]) == DEFAULT]
        ax.plot([r[4] for r in d], [r[6] for r in d], "k*", ms=12, mfc="none", label="defaults")
        ax.set_xscale("log")
        ax.set_xlabel("core-seconds")
        ax.set_ylabel("relative error")
        ax.set_title(title, fontsize=10)
        ax.legend(fontsize=7)
    fig.tight_layout()
    fig.savefig(args.out, dpi=130)
    lines = ["| case | dx (mm) | kernel | h/dx | core-seconds | value | error | error vs finest | on front |",
             "|---|---|---|---|---|---|---|---|---|"]
    for case in ("column", "silo"):
        pts = [r for r in rows if r[0] == case]
        front = set(pareto([(r[4], r[6]) for r in pts]))
        for i, r in enumerate(pts):
            e2 = "" if r[7] is None else f"{r[7]:.3f}"
            unit = "m" if case == "column" else "kg/s/m"
            lines.append(f"| {case} | {r[1] * 1000:g} | {r[2]} | {r[3]} | {r[4]:.2f} | {r[5]:.4g} {unit} | "
                         f"{r[6]:.3f} | {e2} | {'yes' if i in front else ''} |")
    table = "\n".join(lines)
    print(table)
    if args.table:
        with open(args.table, "w") as f:
            f.write(table + "\n")
    print(f"wrote {args.out}")


if __name__ == "__main__":
    sys.exit(main())
