#!/usr/bin/env python3
"""Accuracy against cost: runs a sweep of spacing, kernel and h/dx, constitutive law and
geometry model on three cases, and draws core-seconds (log x) against error (y) with the
Pareto front and the defaults marked. Writes the chart and a Markdown table (doc/performance.md
has both).

    python3 scripts/pareto.py --out doc/figures/pareto.png --table runs/pareto.md [--quick]

Axes: spacing x kernel/h (default law), spacing x law (default kernel), and for the thesis silo
spacing x geometry model (axisymmetric, quarter 3D).
Errors, each against an independent reference:
  column: |L_toe - L_Lube| / L_Lube for the toe of the deposit thicker than two layers
          (scripts/column_profile.py) against Lube et al.'s (2005) plane scaling
          (L - L0)/L0 = 1.2 a (Bui et al.'s measured run-out is not available here); a second
          column gives the error against our own finest run, for convergence only.
  silo:   |W - Beverloo| / Beverloo (slot form) for the mean flow rate 0.5-1.2 s after opening,
          and |W - W_finest| / W_finest.
  thesis: |W - Beverloo| / Beverloo for the thesis silo, W from 1.5 to 6.5 s after opening.
Run on an idle machine: core-seconds are wall seconds x ranks (1 here). Runs already in
--work (a summary.txt) are reused unless --fresh, so the chart can be redrawn without rerunning.
"""
import argparse
import csv
import os
import subprocess
import sys

import needs  # noqa: E402

needs.require("matplotlib")
import matplotlib

matplotlib.use("Agg")
import matplotlib.pyplot as plt

sys.path.insert(0, os.path.dirname(os.path.abspath(__file__)))
from column_profile import deposit_profile  # noqa: E402

ROOT = os.path.dirname(os.path.dirname(os.path.abspath(__file__)))
EXE = os.path.join(ROOT, "build", "gransph")
KERNELS = [("wendland_c2", 1.3), ("cubic", 1.3), ("cubic", 2.0), ("quintic", 2.0)]
DEFAULT = ("wendland_c2", 1.3)
# The laws on one static cone (scripts/compare_laws.py says why these parameters): for the rods
# of the column (c1 of the plane-strain fit to 19.8 degrees) and for the pellets of the silos.
C1_RODS = 3 * 3 ** 0.5 * 0.3600 / (9 + 12 * 0.3600 ** 2) ** 0.5  # tan(19.8 deg) = 0.3600
LAWS_RODS = {
    "viscoplastic_drucker_prager": ["-material_model", "viscoplastic_drucker_prager", "-material_vp_c1", repr(C1_RODS),
                                    "-material_vp_fluidity", "1000"],
    "mu_i": ["-material_model", "mu_i", "-material_mui_mu_s", repr(C1_RODS / 3 ** 0.5), "-material_mui_mu_2",
             repr(C1_RODS / 3 ** 0.5 + 0.26), "-material_mui_grain_diameter", "0.0015", "-material_mui_grain_density",
             "2650"],
}
LAWS_PELLETS = {
    "viscoplastic_drucker_prager": ["-material_model", "viscoplastic_drucker_prager", "-material_vp_c1", "1.05",
                                    "-material_vp_fluidity", "1000"],
    "mu_i": ["-material_model", "mu_i", "-material_mui_mu_s", repr(1.05 / 3 ** 0.5), "-material_mui_mu_2",
             repr(1.05 / 3 ** 0.5 + 0.26), "-material_mui_grain_diameter", "0.012", "-material_mui_grain_density",
             repr(2260 / 0.6)],
}
LUBE_RUNOUT = 0.2 * (1.0 + 1.2 * 0.5)  # L0 = 0.2 m, a = 0.5


def options_without_law(path):
    """An input's options less its Drucker-Prager parameters (another law is set on top)."""
    words = []
    for line in open(os.path.join(ROOT, "inputs", path), encoding="utf-8"):
        line = line.split("#", 1)[0].split()
        if line and not line[0].startswith(("-material_dp_", "-material_friction_angle", "-material_cohesion")):
            words += line
    return words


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
    ap.add_argument("--doc", default=None, help="also write the table into this file between "
                    "<!-- pareto:begin --> and <!-- pareto:end --> (doc/performance.md)")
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
    col_law_opts = options_without_law("column-bui2008.opts") + ["-time_end", "1.0"]
    silo_law_opts = options_without_law("silo-plane-strain.opts") + ["-time_end", "1.2", "-silo_particles_interval", "0"]
    thesis_opts = options_without_law("thesis-silo-3d.opts") + ["-time_end", "7.0", "-silo_particles_interval", "0"]
    col_dx = [0.01, 0.005] if args.quick else [0.01, 0.005, 0.0025]
    silo_dx = [0.04] if args.quick else [0.04, 0.02]
    rows = []  # case, dx, variant, h, core-seconds, value, error, error2
    ref_dir = os.path.join(args.work, "column-ref")
    ref = run(col_opts + ["-particle_spacing", "0.002"], ref_dir)
    ref_runout = deposit_profile(ref_dir, 0.002)[0]
    print(f"column reference (Wendland C2, h = 1.3 dx, dx = 2 mm): run-out {ref_runout:.4f} m, "
          f"{float(ref['wall_seconds']):.1f} s", flush=True)
    ref_toe = deposit_profile(ref_dir, 0.002)[1]
    for dx in col_dx:
        for k, h in KERNELS:
            out = os.path.join(args.work, f"column-{k}-{h}-{dx}")
            s = run(col_opts + ["-particle_spacing", str(dx), "-kernel_type", k, "-kernel_h_ratio", str(h)], out)
            toe = deposit_profile(out, dx)[1]
            rows.append(("column", dx, k, h, float(s["wall_seconds"]), toe, abs(toe - LUBE_RUNOUT) / LUBE_RUNOUT,
                         abs(toe - ref_toe) / ref_toe))
            print(rows[-1], flush=True)
        for law, opts in LAWS_RODS.items():
            out = os.path.join(args.work, f"column-{law}-{dx}")
            s = run(col_law_opts + ["-particle_spacing", str(dx)] + opts, out)
            toe = deposit_profile(out, dx)[1]
            rows.append(("column", dx, law, DEFAULT[1], float(s["wall_seconds"]), toe,
                         abs(toe - LUBE_RUNOUT) / LUBE_RUNOUT, None))
            print(rows[-1], flush=True)
    silo_runs = []
    for dx in silo_dx:
        for k, h in KERNELS:
            out = os.path.join(args.work, f"silo-{k}-{h}-{dx}")
            s = run(silo_opts + ["-particle_spacing", str(dx), "-kernel_type", k, "-kernel_h_ratio", str(h)], out)
            silo_runs.append((dx, k, h, float(s["wall_seconds"]), silo_rate(out, 0.7, 1.2), float(s["beverloo_kg_s"])))
            print(silo_runs[-1], flush=True)
        for law, opts in LAWS_PELLETS.items():
            out = os.path.join(args.work, f"silo-{law}-{dx}")
            s = run(silo_law_opts + ["-particle_spacing", str(dx)] + opts, out)
            silo_runs.append((dx, law, DEFAULT[1], float(s["wall_seconds"]), silo_rate(out, 0.7, 1.2),
                              float(s["beverloo_kg_s"])))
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
    # The thesis silo: the geometry model (and the law) against Beverloo.
    thesis = [("axisymmetric", dx, []) for dx in ([0.15, 0.1] if args.quick else [0.15, 0.1, 0.075])]
    thesis += [("quarter", dx, []) for dx in ([0.3] if args.quick else [0.3, 0.2])]
    thesis += [("axisymmetric " + law, dx, opts) for law, opts in LAWS_PELLETS.items()
               for dx in ([0.15] if args.quick else [0.15, 0.075])]
    for variant, dx, opts in thesis:
        model = variant.split()[0]
        out = os.path.join(args.work, f"thesis-{variant.replace(' ', '-')}-{dx}")
        s = run(thesis_opts + ["-model", model, "-particle_spacing", str(dx)] + (opts or
                ["-material_model", "drucker_prager", "-material_dp_c1", "1.05"]), out)
        w, bev = silo_rate(out, 0.5 + 1.5, 0.5 + 6.5), float(s["beverloo_kg_s"])
        rows.append(("thesis", dx, variant if opts else model + " drucker_prager", DEFAULT[1], float(s["wall_seconds"]),
                     w, abs(w - bev) / bev, None))
        print(rows[-1], flush=True)

    fig, axes = plt.subplots(1, 3, figsize=(17, 4.8))
    for ax, case, title in ((axes[0], "column", "column collapse: toe vs Lube's scaling"),
                            (axes[1], "silo", "plane-strain silo: W vs Beverloo"),
                            (axes[2], "thesis", "thesis silo: model and law, W vs Beverloo")):
        pts = [r for r in rows if r[0] == case]
        variants = []
        for r in pts:
            if (r[2], r[3]) not in variants:
                variants.append((r[2], r[3]))
        for k, h in variants:
            sel = [r for r in pts if (r[2], r[3]) == (k, h)]
            label = f"{k}, h = {h} dx" if k in dict(KERNELS) else k
            ax.plot([r[4] for r in sel], [r[6] for r in sel], "o-" if k in dict(KERNELS) else "s--", label=label)
            for r in sel:
                ax.annotate(f"{r[1] * 1000:g} mm", (r[4], r[6]), fontsize=7, textcoords="offset points", xytext=(3, 3))
        front = pareto([(r[4], r[6]) for r in pts])
        fr = sorted((pts[i] for i in front), key=lambda r: r[4])
        ax.step([r[4] for r in fr], [r[6] for r in fr], "k--", where="post", lw=0.8, label="Pareto front")
        d = [r for r in pts if (r[2], r[3]) == DEFAULT or r[2] == "axisymmetric drucker_prager"]
        ax.plot([r[4] for r in d], [r[6] for r in d], "k*", ms=12, mfc="none", label="defaults")
        ax.set_xscale("log")
        ax.set_xlabel("core-seconds")
        ax.set_ylabel("relative error")
        ax.set_title(title, fontsize=10)
        ax.legend(fontsize=7)
    fig.tight_layout()
    fig.savefig(args.out, dpi=130)
    lines = ["| case | dx (mm) | kernel, law or model | h/dx | core-seconds | value | error | error vs finest | on front |",
             "|---|---|---|---|---|---|---|---|---|"]
    for case in ("column", "silo", "thesis"):
        pts = [r for r in rows if r[0] == case]
        front = set(pareto([(r[4], r[6]) for r in pts]))
        for i, r in enumerate(pts):
            e2 = "" if r[7] is None else f"{r[7]:.3f}"
            unit = "m" if case == "column" else "kg/s/m" if case == "silo" else "kg/s"
            lines.append(f"| {case} | {r[1] * 1000:g} | {r[2]} | {r[3]} | {r[4]:.2f} | {r[5]:.4g} {unit} | "
                         f"{r[6]:.3f} | {e2} | {'yes' if i in front else ''} |")
    table = "\n".join(lines)
    print(table)
    if args.table:
        with open(args.table, "w") as f:
            f.write(table + "\n")
    if args.doc:
        text = open(args.doc, encoding="utf-8").read()
        begin, end = "<!-- pareto:begin -->", "<!-- pareto:end -->"
        if begin in text and end in text:
            head, rest = text.split(begin, 1)
            open(args.doc, "w", encoding="utf-8").write(head + begin + "\n" + table + "\n" + end + rest.split(end, 1)[1])
            print(f"wrote the table into {args.doc}")
    print(f"wrote {args.out}")


if __name__ == "__main__":
    sys.exit(main())
