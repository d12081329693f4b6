#!/usr/bin/env python3
"""Strong scaling on this machine: a 3D pellet column (>= 200k particles) on 1 and 2 ranks.

Prints particle-steps per second per core, parallel efficiency and the share of halo exchange
in the step time. With --check N it also runs 1..N ranks (oversubscribed) on a small case and
checks that the final particle states are identical to the 1-rank run.

    scripts/scaling.py [--steps 20] [--check 8]
"""
import argparse
import csv
import os
import re
import subprocess
import sys
import tempfile

ROOT = os.path.dirname(os.path.dirname(os.path.abspath(__file__)))
ENV = dict(os.environ, OMPI_ALLOW_RUN_AS_ROOT="1", OMPI_ALLOW_RUN_AS_ROOT_CONFIRM="1",
           OMPI_MCA_rmaps_base_oversubscribe="1")
BIG = ["-scene_dim", "3", "-column_length", "0.8", "-column_height", "0.4", "-column_width", "0.4",
       "-column_domain_length", "1.2", "-particle_spacing", "0.0085", "-scene_geostatic",
       "-wall_condition", "free_slip", "-material_dp_c1", "1.05"]
SMALL = ["-options_file", os.path.join(ROOT, "inputs", "column-bui2008.opts"), "-particle_spacing", "0.005"]


def run(exe, ranks, opts, steps, work):
    # The case's options first: later options (these overrides) win over an -options_file.
    cmd = ["mpiexec", "-n", str(ranks), exe] + opts + ["-time_max_steps", str(steps), "-output_dir", work,
           "-output_progress_every", "100000", "-output_series_every", "100000", "-log_view"]
    out = subprocess.run(cmd, env=ENV, capture_output=True, text=True)
    if out.returncode != 0:
        sys.exit(out.stdout[-2000:] + out.stderr[-2000:])
    summary = dict(l.strip().split(": ", 1) for l in open(os.path.join(work, "summary.txt")) if ": " in l)
    events = {}
    for line in out.stdout.splitlines():
        p = line.split()
        if len(p) > 3 and p[0] in ("HaloExchange", "Migration", "NeighbourSearch", "WallExtrapolate", "RatesLoop",
                                   "StressPlastic", "ForceLoop", "Integrate"):
            events[p[0]] = float(p[3])
    return summary, events


def state(path):
    rows = list(csv.reader(open(path)))
    return [r[:-1] for r in rows]  # drop the rank column


def main():
    ap = argparse.ArgumentParser(description=__doc__, formatter_class=argparse.RawDescriptionHelpFormatter)
    ap.add_argument("--steps", type=int, default=20)
    ap.add_argument("--check", type=int, default=0, help="check rank invariance up to this many ranks")
    ap.add_argument("--build", default=os.path.join(ROOT, "build"))
    a = ap.parse_args()
    exe = os.path.join(a.build, "gransph")
    base = None
    print(f"{'ranks':>5s} {'particles':>9s} {'p-steps/s/core':>15s} {'efficiency':>10s} {'halo share':>10s}")
    for ranks in (1, 2):
        with tempfile.TemporaryDirectory() as work:
            s, ev = run(exe, ranks, BIG, a.steps, work)
        rate = float(s["particle_steps_per_core_second"])
        base = base or rate
        halo = (ev.get("HaloExchange", 0) + ev.get("Migration", 0)) / max(1e-12, sum(ev.values()))
        print(f"{ranks:5d} {int(s['n_material']):9d} {rate:15.4g} {rate / base:10.1%} {halo:10.1%}")
    if a.check:
        with tempfile.TemporaryDirectory() as work:
            ref = None
            for ranks in range(1, a.check + 1):
                d = os.path.join(work, str(ranks))
                run(exe, ranks, SMALL, 300, d)
                st = state(os.path.join(d, "particles_final.csv"))
                ref = ref or st
                print(f"{ranks} ranks: final state {'identical to' if st == ref else 'DIFFERS from'} 1 rank")


if __name__ == "__main__":
    main()
