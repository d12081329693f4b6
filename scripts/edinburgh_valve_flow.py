#!/usr/bin/env python3
"""The Edinburgh silo as tested (inputs/edinburgh-3d-valve.opts: the half model, the slide valve
leaving 110 mm of the 480 mm outlet open) over the first part of its discharge: W in windows after
opening against Beverloo on the open segment's hydraulic diameter, and what it costs per simulated
second, projected to the real test's 1.5 h of discharge.

Runs the input on 2 ranks to --until s (the outlet opens at 0.3 s), checkpointing every 10 wall
minutes into --run; W is taken over windows between fixed times after opening (EDGES), and from
the last of them to the end of a run stopped between two; a run cut off, or one to be taken further, continues from its newest
checkpoint with --resume (the table then sums the wall time of the parts). Extra options for the
run follow --options (as one string). Prints the table and writes it into doc/silo.md between
<!-- edinburgh_valve_flow:begin --> and <!-- edinburgh_valve_flow:end -->. On 2 idle cores the
settling to the opening takes about 6 minutes and each simulated second of flow about half an hour.

  python3 scripts/edinburgh_valve_flow.py [--until 1.2] [--run out/edinburgh-valve-flow] [--resume]
                                          [--options "..."] [--analyse-only]
"""
import argparse
import os
import re
import sys

sys.path.insert(0, os.path.dirname(__file__))
from compare_laws import ROOT, run_input, write_tables  # noqa: E402
import run_output  # noqa: E402

OPEN = 0.3                                          # s: the input opens the valve then
EDGES = (0.3, 0.6, 0.9, 2.0, 3.0, 4.0, 5.0, 10.0, 20.0, 30.0)  # s after opening: W's windows run between these
REAL_TEST_S = 5400.0                                # the real test's discharge, 1.5 h


def main():
    ap = argparse.ArgumentParser(description=__doc__, formatter_class=argparse.RawDescriptionHelpFormatter)
    ap.add_argument("--binary", default=os.path.join(ROOT, "build", "gransph"))
    ap.add_argument("--until", type=float, default=1.2, help="simulated s to run to")
    ap.add_argument("--run", default=os.path.join(ROOT, "out", "edinburgh-valve-flow"))
    ap.add_argument("--resume", action="store_true", help="continue the run from its newest checkpoint")
    ap.add_argument("--options", default="", help="more options for the run, as one string")
    ap.add_argument("--analyse-only", action="store_true", help="read the run, run nothing")
    ap.add_argument("--doc", default=os.path.join(ROOT, "doc", "silo.md"))
    a = ap.parse_args()
    if not a.analyse_only and run_output.reached(a.run) < a.until - 1e-9:
        run_input(a.binary, "edinburgh-3d-valve", a.run, ["-checkpoint_every_wall_minutes", "10"] + a.options.split(),
                  a.until, a.resume)
    s = run_output.summary(a.run)
    log = open(a.run + ".log").read() if os.path.exists(a.run + ".log") else ""
    levels = re.search(r"material particles per level ([0-9 /]+), walls ([0-9 /]+)", log)
    # A resumed run's summary counts only its last part: the wall time is the sum of the parts' done lines.
    wall = sum(float(w) for w in re.findall(r"^done: .*?, wall ([0-9.]+) s", log, re.M)) or float(s["wall_seconds"])
    simulated = float(s["simulated_time_s"])
    bev = float(s["beverloo_kg_s"])
    after = simulated - OPEN
    edges = [e for e in EDGES if e <= after + 1e-9]
    windows = list(zip(edges, edges[1:]))
    # A run stopped between edges (one taken on in segments) adds the window from the last edge
    # to its end, where that holds at least half a second of discharge.
    if edges and after - edges[-1] >= 0.5:
        windows.append((edges[-1], round(after, 2)))
    rates = [run_output.discharge_rate(a.run, *w) for w in windows]
    per_second = wall / max(simulated, 1e-9)
    rows = ["| particles at the start (material per level; walls) | simulated to | wall time (2 ranks) | "
            "wall per simulated second | " + " | ".join("W, %g–%g s after opening" % w for w in windows) +
            " | discharged | the real test's 1.5 h at this cost |",
            "|---|---|---|---|" + "---|" * len(windows) + "---|---|"]
    rows.append("| %s | %.2f s | %.0f s | %.0f s | %s | %.1f kg | %.0f core-hours |" % (
        ("%s; %s" % (levels.group(1).strip(), levels.group(2).strip())) if levels else "?", simulated, wall,
        per_second, " | ".join("%.1f kg/s (%.2f × Beverloo)" % (w, w / bev) for w in rates),
        float(s["discharged_mass_kg"]), 2 * per_second * REAL_TEST_S / 3600))
    extra = (" With `%s`." % a.options) if a.options else ""
    test_mean = float(s["initial_mass_kg"]) / REAL_TEST_S
    table = ("Beverloo on the open segment's hydraulic diameter: %.1f kg/s (the whole silo's, as the half "
             "model reports its discharge); the test itself emptied the bed's %.0f t in about 1.5 h "
             "(as the thesis reports the experiment), %.1f kg/s on average over the whole discharge, its slower end "
             "included. From the input as it is%s, on 2 ranks, to t = %.2f s (the valve opens at 0.3 s); the "
             "wall per simulated second is over the whole run, settling included.\n\n"
             % (bev, float(s["initial_mass_kg"]) / 1000, test_mean, extra, simulated)) + "\n".join(rows) + "\n"
    print(table)
    write_tables(a.doc, "edinburgh_valve_flow", table)


if __name__ == "__main__":
    main()
