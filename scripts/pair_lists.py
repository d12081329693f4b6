#!/usr/bin/env python3
"""Pair lists (-neighbour_pair_skin, doc/engine.md "Neighbours"): what they cost and save.

Runs, alternately and --rounds times each, with the same binary:
  - the default 3D case of scripts/bench.py (207,646 particles, a column at rest, 1 rank), pair
    lists off and on: particle-steps/s/core, the pair passes' time, memory per particle;
  - the axisymmetric Edinburgh silo with its zones (inputs/edinburgh-axi.opts) from the start to
    t = 6 s on 2 ranks: neighbour lists of skin 0.15 without pair lists, with pair lists, and of
    skin 0.3 (the input's) with pair lists: wall time, rebuilds, compactions.
Prints the tables and writes them into doc/performance.md between <!-- pair_lists:begin --> and
<!-- pair_lists:end -->, with the machine they were measured on. Run it on an idle machine
(about 15 minutes on 2 cores).

  python3 scripts/pair_lists.py [--build build] [--rounds 2]
"""
import argparse
import datetime
import os
import re
import statistics
import subprocess
import sys
import tempfile

sys.path.insert(0, os.path.dirname(__file__))
from bench import CASES, machine_text, run_case  # noqa: E402
from compare_laws import ROOT, mpi_env, write_tables  # noqa: E402
import run_output  # noqa: E402

PAIR_SKIN = "0.05"
SILO = [("skin 0.15, no pair lists", ["-neighbour_skin", "0.15", "-neighbour_pair_skin", "0"]),
        ("skin 0.15, pair skin 0.05", ["-neighbour_skin", "0.15", "-neighbour_pair_skin", PAIR_SKIN]),
        ("skin 0.3, pair skin 0.05", ["-neighbour_skin", "0.3", "-neighbour_pair_skin", PAIR_SKIN])]
SILO_END = "6"


def events(stdout):
    """-log_view: seconds per event (the max over ranks)."""
    times = {}
    for line in stdout.splitlines():
        parts = line.split()
        if len(parts) > 3 and re.match(r"^[A-Z][A-Za-z]+$", parts[0]) and re.match(r"^[0-9]+$", parts[1]):
            try:
                times[parts[0]] = float(parts[3])
            except ValueError:
                pass
    return times


def bench_rows(exe, rounds, work):
    name, opts, steps, _ = CASES[0]
    runs = {"0": [], PAIR_SKIN: []}
    for _ in range(rounds):
        for skin in runs:
            summary, times, _ = run_case(exe, 1, opts + ["-neighbour_pair_skin", skin], steps, work)
            runs[skin].append((summary, times))
    rows = ["| 3D default case, 1 rank | particle-steps/s/core | rates + forces passes (s, %d steps) | "
            "pair-list compaction (s) | neighbour lists, bytes/particle | marginal bytes/particle |" % steps,
            "|---|---|---|---|---|---|"]
    medians = {}
    for skin, label in (("0", "no pair lists"), (PAIR_SKIN, "pair skin " + PAIR_SKIN)):
        rate = [float(s["particle_steps_per_core_second"]) for s, _ in runs[skin]]
        passes = [t.get("RatesLoop", 0.0) + t.get("ForceLoop", 0.0) for _, t in runs[skin]]
        compact = [t.get("PairsInRange", 0.0) for _, t in runs[skin]]
        s = runs[skin][-1][0]
        medians[skin] = statistics.median(rate)
        rows.append("| %s | %s | %s | %s | %s | %s |" % (
            label, ", ".join("%.3g" % r for r in rate), ", ".join("%.2f" % p for p in passes),
            ", ".join("%.2f" % c for c in compact), s["memory_bytes_per_particle_neighbour_lists"],
            s["marginal_memory_bytes_per_particle"]))
    return rows, medians[PAIR_SKIN] / medians["0"], name


def silo_rows(exe, rounds, work):
    env = mpi_env()
    runs = {label: [] for label, _ in SILO}
    for _ in range(rounds):
        for label, opts in SILO:
            out_dir = os.path.join(work, "silo")
            cmd = ["mpiexec", "-n", "2", exe, "-options_file", os.path.join(ROOT, "inputs/edinburgh-axi.opts"),
                   "-time_end", SILO_END, "-checkpoint_every_wall_minutes", "0", "-silo_particles_interval", "0",
                   "-output_dir", out_dir, "-log_view"] + opts
            out = subprocess.run(cmd, env=env, capture_output=True, text=True)
            if out.returncode != 0:
                sys.exit("run failed: " + " ".join(cmd) + "\n" + out.stdout[-2000:] + out.stderr[-2000:])
            runs[label].append((run_output.summary(out_dir), events(out.stdout)))
    header = ("| Edinburgh axisymmetric with zones, 0 to %s s, 2 ranks | wall time (s) | ratio to the first row "
              "(medians) | neighbour search (s) | pair passes (s) | rebuilds | compactions |" % SILO_END)
    return run_output.timing_rows(header, [label for label, _ in SILO], runs, lambda s, t: (
        "%.1f" % t.get("NeighbourSearch", 0.0), "%.1f" % (t.get("RatesLoop", 0.0) + t.get("ForceLoop", 0.0)),
        s["neighbour_rebuilds"], s.get("pair_list_compactions", "0")))


def main():
    ap = argparse.ArgumentParser(description=__doc__, formatter_class=argparse.RawDescriptionHelpFormatter)
    ap.add_argument("--build", default=os.path.join(ROOT, "build"))
    ap.add_argument("--rounds", type=int, default=2)
    ap.add_argument("--doc", default=os.path.join(ROOT, "doc", "performance.md"))
    a = ap.parse_args()
    exe = os.path.join(a.build, "gransph")
    with tempfile.TemporaryDirectory() as work:
        rows, ratio, name = bench_rows(exe, a.rounds, work)
        rows += ["", "Throughput with pair lists over without, medians: %.2f (%s)." % (ratio, name), ""]
        rows += silo_rows(exe, a.rounds, work)
    rows += ["", "Measured by `scripts/pair_lists.py --rounds %d` on %s, %s; runs alternate, one sitting." % (
        a.rounds, machine_text(exe), datetime.date.today().isoformat())]
    table = "\n".join(rows) + "\n"
    print(table)
    write_tables(a.doc, "pair_lists", table)


if __name__ == "__main__":
    main()
