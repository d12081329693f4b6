#!/usr/bin/env python3
"""How wide the easing band of the refinement zones should be (-refine_band, doc/adaptive.md).

Inside each zone's edge the smoothing length eases from the coarser level's to the zone's own over
a band `b` kernel supports of the coarser level wide (default 2). In the band a fine particle has
up to the coarse h, so up to 2^D times the neighbours of its own level: in the Edinburgh inputs,
whose zones are a few bands wide, that is most of the refined particles. A narrower band makes the
pair passes cheaper and puts back the error at rest that the band was there to ease. Four cases,
each for bands 2 (the default), 1 and 0.5:

- rest: the frictionless column at rest with a refined zone in its middle (the ctests
  Refinement.AWiderBandEasesTheEdgeStressAtRest*, plane strain and 3D, band 0 too),
  |sigma_v / (rho0 g depth) - 1| over its interior particles, against the weight above them;
- cost: the Edinburgh 3D quarter (inputs/edinburgh-3d.opts, 80 settling cycles) and the valve half
  model (inputs/edinburgh-3d-valve.opts, 8 cycles) on 2 ranks: wall time (set-up included) and
  mean neighbours;
- axi: inputs/edinburgh-axi.opts, W 2 to 30 s after opening, as an ensemble of three bulk spacings
  0.5% apart (a single run's W wanders by several percent), against Beverloo (no wall times:
  a study of W, whose nine runs may share the cores with other work);
- 3d: inputs/edinburgh-3d.opts to 4.3 s, W 1 to 4 s after opening (the window of
  scripts/edinburgh_3d_flow.py's first column), one run each, with its cost in flow.

Prints the tables and writes them into doc/adaptive.md between <!-- refine_band_study:begin -->
and <!-- refine_band_study:end --> (only when every case ran). About 65 minutes on 2 idle cores
(the 3D runs 32 of them); --reuse reads runs already in --work that got to the end with the same
options. Wall times are only comparable within one sitting on idle cores.

  python3 scripts/refine_band_study.py [--cases rest cost axi 3d] [--reuse]
"""
import os
import re
import statistics
import subprocess
import sys

sys.path.insert(0, os.path.dirname(__file__))
from compare_laws import ROOT, compare_arguments, finish_table, run_unless_reused  # noqa: E402
import run_output  # noqa: E402

BANDS = [2.0, 1.0, 0.5]
QUIET = ["-silo_particles_interval", "0", "-checkpoint_every_wall_minutes", "0", "-output_progress_every", "1000000"]
AXI_SPACINGS = [0.0955, 0.096, 0.0965]
AXI_WINDOW, AXI_END = (2.0, 30.0), 30.3
QUARTER_WINDOW, QUARTER_END = (1.0, 4.0), 4.3
QUARTER_BANDS = BANDS  # the 3D quarter's flow costs 8-13 minutes a run
COST_RUNS = [("3D quarter, `edinburgh-3d`, 80 cycles", "edinburgh-3d", 80),
             ("valve half model, `edinburgh-3d-valve`, 8 cycles", "edinburgh-3d-valve", 8)]
REST_TESTS = "Refinement.AWiderBandEasesTheEdgeStressAtRestPlaneStrain:Refinement.DISABLED_AWiderBandEasesTheEdgeStressAtRest3D"
REST_LINE = re.compile(r"refined column at rest \((plane strain|3D), band ([0-9.]+)\): (\d+) coarse and (\d+) fine .*"
                       r"median ([0-9.]+), 90% ([0-9.]+), worst ([0-9.]+), worst layer mean ([0-9.]+); max speed ([0-9.e+-]+)")


def band_run(a, env, name, tag, band, extra, time_end):
    """Runs inputs/NAME.opts with -refine_band `band` and `extra` into --work/TAG (or reuses it):
    (its folder, its summary)."""
    out = os.path.join(a.work, tag)
    args = ["-options_file", os.path.join(ROOT, "inputs", name + ".opts"), "-output_dir", out] + QUIET + extra
    run_unless_reused(a, env, out, args + ["-refine_band", repr(band)], time_end)
    return out, run_output.summary(out)


def rest_rows(a):
    binary = os.path.join(os.path.dirname(a.binary), "tests", "test_refinement")
    log = subprocess.run([binary, "--gtest_filter=" + REST_TESTS, "--gtest_also_run_disabled_tests"],
                         capture_output=True, text=True)
    if log.returncode != 0:
        sys.exit("the band tests failed:\n" + log.stdout[-3000:])
    rows = ["| column at rest | band (coarse supports) | interior particles (coarse / fine) | median | 90% | worst | "
            "worst layer mean | max speed (m/s) |", "|---|---|---|---|---|---|---|---|"]
    for m in REST_LINE.finditer(log.stdout):
        geo, band, coarse, fine, med, p90, worst, layer, speed = m.groups()
        rows.append("| %s | %s | %s / %s | %.1f%% | %.1f%% | %.1f%% | %.1f%% | %.2g |" % (
            geo, band, coarse, fine, 100 * float(med), 100 * float(p90), 100 * float(worst), 100 * float(layer), float(speed)))
    return rows


def cost_rows(a, env):
    rows = ["| settling run | band | wall time (2 ranks, set-up included) | against band 2 | mean neighbours |",
            "|---|---|---|---|---|"]
    for label, name, cycles in COST_RUNS:
        base = None
        for band in BANDS:
            _, s = band_run(a, env, name, "cost-%s-band%g" % (name, band), band, ["-time_max_steps", str(cycles)], 0.0)
            wall = float(s["wall_seconds"])
            base = base or wall
            rows.append("| %s | %g | %.1f s | %.2f | %.0f |" % (label, band, wall, wall / base, float(s["mean_neighbours"])))
            print(rows[-1], flush=True)
    return rows


def axi_rows(a, env):
    rows = ["| axisymmetric input | band | W, %g to %g s after opening, each run (kg/s) | mean | spread | W / W(band 2) | "
            "W / Beverloo | mean neighbours |" % AXI_WINDOW, "|---|---|---|---|---|---|---|---|"]
    base = None
    for band in BANDS:
        ws, walls, neigh = [], [], []
        for dx in AXI_SPACINGS:
            out, s = band_run(a, env, "edinburgh-axi", "axi-band%g-%g" % (band, dx), band,
                              ["-particle_spacing", repr(dx), "-time_end", repr(AXI_END)], AXI_END)
            ws.append(run_output.discharge_rate(out, *AXI_WINDOW))
            walls.append(float(s["wall_seconds"]))
            neigh.append(float(s["mean_neighbours"]))
            beverloo = float(s["beverloo_kg_s"])
            print("axi band %g dx %g: W %.4g kg/s, wall %.0f s" % (band, dx, ws[-1], walls[-1]), flush=True)
        mean = statistics.mean(ws)
        base = base or mean
        rows.append("| bulk %s cm | %g | %s | %.0f | %.1f%% | %.3f | %.3f | %.1f |" % (
            ", ".join("%g" % (100 * dx) for dx in AXI_SPACINGS), band, ", ".join("%.0f" % w for w in ws), mean,
            100 * (max(ws) - min(ws)) / mean, mean / base, mean / beverloo, statistics.mean(neigh)))
    return rows


def quarter_rows(a, env):
    rows = ["| 3D quarter input | band | W, %g to %g s after opening | W / W(band 2) | W / Beverloo | wall time | "
            "wall per simulated second | mean neighbours |" % QUARTER_WINDOW, "|---|---|---|---|---|---|---|---|"]
    base = None
    for band in QUARTER_BANDS:
        out, s = band_run(a, env, "edinburgh-3d", "quarter-band%g" % band, band, ["-time_end", repr(QUARTER_END)],
                          QUARTER_END)
        w = run_output.discharge_rate(out, *QUARTER_WINDOW)
        wall = float(s["wall_seconds"])
        base = base or w
        rows.append("| to %g s | %g | %.0f kg/s | %.3f | %.3f | %.0f s | %.0f s | %.0f |" % (
            QUARTER_END, band, w, w / base, w / float(s["beverloo_kg_s"]), wall, wall / float(s["simulated_time_s"]),
            float(s["mean_neighbours"])))
        print(rows[-1], flush=True)
    return rows


def main():
    cases = ["rest", "cost", "axi", "3d"]
    a, env, _ = compare_arguments(__doc__, cases, "refine-band-study", lambda ap: ap.add_argument(
        "--reuse", action="store_true", help="read a run already in --work that reached the end with the same options"),
        doc_name="adaptive.md")
    builders = {"rest": lambda: rest_rows(a), "cost": lambda: cost_rows(a, env), "axi": lambda: axi_rows(a, env),
                "3d": lambda: quarter_rows(a, env)}
    tables = []
    for case in cases:
        if case in a.cases:
            tables.append("\n".join(builders[case]()))
            print(tables[-1] + "\n", flush=True)
    finish_table(a, cases, "refine_band_study", ["\n\n".join(tables)])


if __name__ == "__main__":
    main()
