#!/usr/bin/env python3
"""The Edinburgh silo in 3D (inputs/edinburgh-3d.opts, the quarter with refinement zones): what
a simulated second of its discharge costs. Runs the input on 2 ranks to --settle s (the outlet
opens at 0.3 s) with a checkpoint, then from that checkpoint --flow s of the discharge in each
configuration, alternately and --rounds times:
  - neighbour lists with a skin of 0.15 of the support and no pair lists (the defaults);
  - a skin of 0.3 with pair lists of skin 0.05 (as inputs/edinburgh-axi.opts), the zones' skins
    the bulk's;
  - the same with the zones' own skins of the input (-refine_neighbour_skin 0.6,1.5).
With --baseline BINARY the input's configuration also runs on that binary (an earlier build),
alternating with the others, as a third row.
Reports the particles per level, the wall time of the flowing segment, its cost per simulated
second, the whole discharge projected from it (the axisymmetric run's 325 s, doc/silo.md), the
rebuilds and the discharged mass (which the two must share to within the rounding's spread).
Prints the table and writes it into doc/silo.md between <!-- edinburgh_3d_cost:begin --> and
<!-- edinburgh_3d_cost:end -->. Run it on an idle machine (about 15 minutes with the defaults).

  python3 scripts/edinburgh_3d_cost.py [--binary build/gransph] [--baseline BINARY [--baseline-name N]] [--rounds 1] [--settle 0.35]
                                       [--flow 0.5]
"""
import argparse
import glob
import os
import re
import statistics
import sys
import tempfile

sys.path.insert(0, os.path.dirname(__file__))
from compare_laws import ROOT, mpi_env, write_tables, run as run_two_ranks  # noqa: E402
import run_output  # noqa: E402

DISCHARGE_S = 325.0  # simulated seconds the axisymmetric input took to empty (doc/silo.md)
CONFIGS = [("neighbour skin 0.15, no pair lists (the defaults)",
            ["-neighbour_skin", "0.15", "-neighbour_pair_skin", "0", "-refine_neighbour_skin", "0.15,0.15"]),
           ("neighbour skin 0.3, pair skin 0.05, the zones' skins the bulk's",
            ["-refine_neighbour_skin", "0.3,0.3"]),
           ("neighbour skin 0.3, pair skin 0.05, zones' skins 0.6 and 1.5 (the input)", [])]


def run(binary, opts):
    return run_two_ranks(binary, ["-options_file", os.path.join(ROOT, "inputs", "edinburgh-3d.opts"),
                                  "-checkpoint_every_wall_minutes", "0", "-silo_particles_interval", "0"] + opts,
                         mpi_env())


def main():
    ap = argparse.ArgumentParser(description=__doc__, formatter_class=argparse.RawDescriptionHelpFormatter)
    ap.add_argument("--binary", default=os.path.join(ROOT, "build", "gransph"))
    ap.add_argument("--baseline", help="an earlier build's gransph, run on the input's configuration too")
    ap.add_argument("--baseline-name", help="what the table calls the baseline (a commit); default its path")
    ap.add_argument("--rounds", type=int, default=1)
    ap.add_argument("--settle", type=float, default=0.35, help="simulated s before the measured segment")
    ap.add_argument("--flow", type=float, default=0.5, help="simulated s of the measured segment")
    ap.add_argument("--doc", default=os.path.join(ROOT, "doc", "silo.md"))
    a = ap.parse_args()
    with tempfile.TemporaryDirectory() as work:
        start = os.path.join(work, "settle")
        log = run(a.binary, ["-time_end", str(a.settle), "-output_dir", start])
        levels = re.search(r"material particles per level ([0-9 /]+), walls ([0-9 /]+)", log)
        checkpoint = sorted(glob.glob(os.path.join(start, "checkpoint_*.h5")))[-1]
        s0 = run_output.summary(start)
        print("settled to t = %s s in %s s" % (s0["simulated_time_s"], s0["wall_seconds"]), flush=True)
        configs = [(label, opts, a.binary) for label, opts in CONFIGS]
        if a.baseline:
            configs.append(("%s, baseline binary (%s)" % (CONFIGS[-1][0], a.baseline_name or a.baseline),
                            CONFIGS[-1][1], a.baseline))
        results = {label: [] for label, _, _ in configs}
        for k in range(a.rounds):
            for n, (label, opts, binary) in enumerate(configs):
                out_dir = os.path.join(work, "c%d-r%d" % (n, k))
                run(binary, opts + ["-restart", checkpoint, "-time_end", str(a.settle + a.flow),
                                    "-checkpoint_at_end", "0", "-output_dir", out_dir])
                s = run_output.summary(out_dir)
                results[label].append(s)
                print("%s, round %d: %s s" % (label, k + 1, s["wall_seconds"]), flush=True)
    first = statistics.median(float(s["wall_seconds"]) for s in results[CONFIGS[0][0]])
    rows = ["| configuration | wall time of t = %g to %g s, %d round(s) (s) | wall per simulated second | "
            "speed against the first row | the discharge (%g s) projected on 2 cores | neighbour rebuilds | "
            "discharged by t = %g s (kg) |" % (a.settle, a.settle + a.flow, a.rounds, DISCHARGE_S, a.settle + a.flow),
            "|---|---|---|---|---|---|---|"]
    for label, _, _ in configs:
        walls = [float(s["wall_seconds"]) for s in results[label]]
        per_second = statistics.median(walls) / a.flow
        rows.append("| %s | %s | %.0f s | %.2f | %.0f h (%.0f core-hours) | %s | %s |" % (
            label, ", ".join("%.0f" % w for w in walls), per_second, first / statistics.median(walls),
            per_second * DISCHARGE_S / 3600, 2 * per_second * DISCHARGE_S / 3600,
            results[label][0]["neighbour_rebuilds"], results[label][0]["discharged_mass_kg"]))
    head = ("Quarter model, 2 ranks; material particles per level at the start %s, walls %s.\n\n" % (
        levels.group(1).strip(), levels.group(2).strip()) if levels else "")
    table = head + "\n".join(rows) + "\n"
    print(table)
    write_tables(a.doc, "edinburgh_3d_cost", table)


if __name__ == "__main__":
    main()
