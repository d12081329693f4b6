#!/usr/bin/env python3
"""Ghosts only as far as pairs reach, and work from list lengths (doc/parallel.md): what they save.

Runs the two Edinburgh inputs with refinement zones on 2 ranks, alternately and --rounds times
each, with one binary, in four configurations (the first three with whole cells partitioned):
  - whole cells of ghosts and 12 units per material particle (the earlier builds:
    -decomp_halo cells -decomp_load_model kinds);
  - ghosts as far as pairs reach, work still by kind (-decomp_load_model kinds);
  - both (the defaults);
  - both, and the partition over the cells' sub-cells (-decomp_subcells, which the
    axisymmetric input sets).
The cases: inputs/edinburgh-axi.opts from the start to t = --axi-end s, and the quarter model
inputs/edinburgh-3d.opts for --steps steps from its start. Reports wall time, the ghosts held
after a rebuild (all ranks, mean over rebuilds), and -log_view's halo exchange and pair passes
(the slower rank's). Results do not depend on these options (every configuration's particles
are compared, less their rank column, and must be equal). Prints the table and writes it into
doc/parallel.md between <!-- halo_balance:begin --> and <!-- halo_balance:end -->. Run it on an
idle machine (about 13 minutes on 2 cores).

  python3 scripts/halo_balance.py [--build build] [--rounds 2] [--axi-end 4] [--steps 60]
"""
import argparse
import datetime
import os
import subprocess
import sys
import tempfile

sys.path.insert(0, os.path.dirname(__file__))
from bench import machine_text  # noqa: E402
from compare_laws import ROOT, mpi_env, write_tables  # noqa: E402
from pair_lists import events  # noqa: E402
import run_output  # noqa: E402

WHOLE = ["-decomp_subcells", "false"]
CONFIGS = [("whole cells, work by kind", ["-decomp_halo", "cells", "-decomp_load_model", "kinds"] + WHOLE),
           ("reach, work by kind", ["-decomp_halo", "reach", "-decomp_load_model", "kinds"] + WHOLE),
           ("reach, work from lists (default)", ["-decomp_halo", "reach", "-decomp_load_model", "lists"] + WHOLE),
           ("reach, lists, partition by sub-cells", ["-decomp_halo", "reach", "-decomp_load_model", "lists",
                                                     "-decomp_subcells", "true"])]


def particles_without_rank(run_dir):
    """particles_final.csv's rows less the rank column, sorted: what must not depend on the options."""
    lines = open(os.path.join(run_dir, "particles_final.csv")).read().splitlines()
    rank = lines[0].split(",").index("rank")
    return sorted(",".join(f for k, f in enumerate(line.split(",")) if k != rank) for line in lines[1:])


def run(exe, opts, out_dir, env):
    cmd = ["mpiexec", "-n", "2", exe] + opts + ["-checkpoint_every_wall_minutes", "0", "-silo_particles_interval",
                                                "0", "-output_dir", out_dir, "-log_view"]
    out = subprocess.run(cmd, env=env, capture_output=True, text=True)
    if out.returncode != 0:
        sys.exit("run failed: " + " ".join(cmd) + "\n" + out.stdout[-2000:] + out.stderr[-2000:])
    return run_output.summary(out_dir), events(out.stdout), particles_without_rank(out_dir)


def case_rows(exe, title, case_opts, rounds, work):
    env = mpi_env()
    runs = {label: [] for label, _ in CONFIGS}
    reference = None
    for _ in range(rounds):
        for label, opts in CONFIGS:
            summary, times, particles = run(exe, case_opts + opts, os.path.join(work, "run"), env)
            reference = reference or particles
            if particles != reference:
                sys.exit("%s, %s: the particles differ from the first run's" % (title, label))
            runs[label].append((summary, times))
    header = ("| %s, 2 ranks | wall time (s) | ratio to the first row (medians) | ghosts held per rebuild | "
              "halo exchange (s) | rates + forces passes (s) | rebalances |" % title)
    return run_output.timing_rows(header, [label for label, _ in CONFIGS], runs, lambda s, t: (
        "%.0f" % float(s["ghosts_per_rebuild"]), "%.1f" % t.get("HaloExchange", 0.0),
        "%.1f" % (t.get("RatesLoop", 0.0) + t.get("ForceLoop", 0.0)), s["rebalances"]))


def main():
    ap = argparse.ArgumentParser(description=__doc__, formatter_class=argparse.RawDescriptionHelpFormatter)
    ap.add_argument("--build", default=os.path.join(ROOT, "build"))
    ap.add_argument("--rounds", type=int, default=2)
    ap.add_argument("--axi-end", default="4", help="simulated seconds of the axisymmetric run")
    ap.add_argument("--steps", default="60", help="steps of the 3D quarter run")
    ap.add_argument("--doc", default=os.path.join(ROOT, "doc", "parallel.md"))
    a = ap.parse_args()
    exe = os.path.join(a.build, "gransph")
    axi = ["-options_file", os.path.join(ROOT, "inputs/edinburgh-axi.opts"), "-time_end", a.axi_end]
    quarter = ["-options_file", os.path.join(ROOT, "inputs/edinburgh-3d.opts"), "-time_max_steps", a.steps]
    with tempfile.TemporaryDirectory() as work:
        rows = case_rows(exe, "Edinburgh axisymmetric with zones, 0 to %s s" % a.axi_end, axi, a.rounds, work)
        rows += [""] + case_rows(exe, "Edinburgh 3D quarter with zones, first %s steps" % a.steps, quarter,
                                 a.rounds, work)
    rows += ["", "Measured by `scripts/halo_balance.py --rounds %d` on %s, %s; runs alternate, one sitting; "
             "the particles of every run are the same (rank column aside)." % (
                 a.rounds, machine_text(exe), datetime.date.today().isoformat())]
    table = "\n".join(rows) + "\n"
    print(table)
    write_tables(a.doc, "halo_balance", table)


if __name__ == "__main__":
    main()
