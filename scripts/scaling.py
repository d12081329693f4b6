#!/usr/bin/env python3
"""Strong scaling on this machine: a 3D pellet column (>= 200k particles) on 1 and 2 ranks.

Runs, with one binary, alternately and --rounds times each: 1 rank; 2 ranks with the halo
exchanges of the pair passes overlapped with their interior particles (-decomp_overlap); 2 ranks
without (the default). Prints particle-steps per second per core,
parallel efficiency (against the 1-rank median) and the share of halo exchange and migration in
the phases' time, and writes the table into doc/performance.md between <!-- scaling:begin -->
and <!-- scaling:end --> (with --doc; about 4 minutes on 2 idle cores). With --check N it also
runs 1..N ranks (oversubscribed) on a small case and checks that the final particle states are
identical to the 1-rank run. With --edinburgh it also runs the 3D Edinburgh quarter in flow
(inputs/edinburgh-3d.opts, refined, multi-rate; 2 ranks, from a checkpoint at t = 0.35 s to
0.45 s) overlapped and not, alternately, and checks that the two end with the same particles
(about 3 more minutes).

    scripts/scaling.py [--steps 20] [--rounds 2] [--check 8] [--edinburgh] [--doc doc/performance.md]
"""
import argparse
import csv
import datetime
import os
import re
import statistics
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


def edinburgh_rows(exe, rounds, settle=0.35, flow=0.1):
    """The 3D Edinburgh quarter in flow from a checkpoint, overlapped and not: table rows."""
    import glob
    inp = ["-options_file", os.path.join(ROOT, "inputs", "edinburgh-3d.opts"), "-checkpoint_every_wall_minutes", "0",
           "-silo_particles_interval", "0"]
    configs = [("overlapped (-decomp_overlap)", ["-decomp_overlap"]), ("not overlapped (the default)", [])]
    walls, halo, finals = {c: [] for c, _ in configs}, {}, {}
    with tempfile.TemporaryDirectory() as work:
        start = os.path.join(work, "settle")
        out = subprocess.run(["mpiexec", "-n", "2", exe] + inp + ["-time_end", str(settle), "-output_dir", start],
                             env=ENV, capture_output=True, text=True)
        if out.returncode != 0:
            sys.exit(out.stdout[-2000:] + out.stderr[-2000:])
        checkpoint = sorted(glob.glob(os.path.join(start, "checkpoint_*.h5")))[-1]
        for k in range(rounds):
            for label, extra in configs:
                d = os.path.join(work, "flow")
                out = subprocess.run(["mpiexec", "-n", "2", exe] + inp + extra +
                                     ["-restart", checkpoint, "-time_end", str(settle + flow), "-checkpoint_at_end", "0",
                                      "-output_dir", d, "-log_view"], env=ENV, capture_output=True, text=True)
                if out.returncode != 0:
                    sys.exit(out.stdout[-2000:] + out.stderr[-2000:])
                summary = dict(l.strip().split(": ", 1) for l in open(os.path.join(d, "summary.txt")) if ": " in l)
                walls[label].append(float(summary["wall_seconds"]))
                halo[label] = next((float(l.split()[3]) for l in out.stdout.splitlines()
                                    if l.startswith("HaloExchange")), 0.0)
                finals[label] = state(os.path.join(d, "particles_final.csv"))
                print(f"Edinburgh 3D, round {k + 1}, {label}: {walls[label][-1]:.1f} s", flush=True)
    first = statistics.median(walls[configs[0][0]])
    same = finals[configs[0][0]] == finals[configs[1][0]]
    rows = ["| 3D Edinburgh quarter in flow, t = %g to %g s, 2 ranks | wall time (s) | ratio to the first row (medians) "
            "| halo exchange (s, the slower rank, last round) |" % (settle, settle + flow), "|---|---|---|---|"]
    for label, _ in configs:
        rows.append("| %s | %s | %.2f | %.2f |" % (label, ", ".join("%.1f" % w for w in walls[label]),
                                                   first / statistics.median(walls[label]), halo[label]))
    rows += ["", "The two end with %s particles (`particles_final.csv`, rank column aside)."
             % ("the same" if same else "DIFFERENT")]
    return rows


CONFIGS = [("1 rank", 1, []), ("2 ranks, overlapped (-decomp_overlap)", 2, ["-decomp_overlap"]),
           ("2 ranks, not overlapped (the default)", 2, [])]


def main():
    ap = argparse.ArgumentParser(description=__doc__, formatter_class=argparse.RawDescriptionHelpFormatter)
    ap.add_argument("--steps", type=int, default=20)
    ap.add_argument("--rounds", type=int, default=2)
    ap.add_argument("--check", type=int, default=0, help="check rank invariance up to this many ranks")
    ap.add_argument("--build", default=os.path.join(ROOT, "build"))
    ap.add_argument("--edinburgh", action="store_true", help="also the 3D Edinburgh quarter in flow")
    ap.add_argument("--doc", help="write the table into this file (doc/performance.md)")
    a = ap.parse_args()
    sys.path.insert(0, os.path.dirname(os.path.abspath(__file__)))
    from bench import machine_text
    from compare_laws import write_tables
    exe = os.path.join(a.build, "gransph")
    runs = {label: [] for label, _, _ in CONFIGS}
    particles = 0
    for k in range(a.rounds):
        for label, ranks, extra in CONFIGS:
            with tempfile.TemporaryDirectory() as work:
                s, ev = run(exe, ranks, BIG + extra, a.steps, work)
            particles = int(s["n_material"])
            rate = float(s["particle_steps_per_core_second"])
            halo = (ev.get("HaloExchange", 0) + ev.get("Migration", 0)) / max(1e-12, sum(ev.values()))
            runs[label].append((rate, halo, ev.get("HaloExchange", 0.0)))
            print(f"round {k + 1}, {label}: {rate:.4g} particle-steps/s/core, halo share {halo:.1%}", flush=True)
    base = statistics.median(r for r, _, _ in runs[CONFIGS[0][0]])
    rows = ["| %s material particles, %d steps | particle-steps/s/core | efficiency (medians) | "
            "halo exchange + migration share | halo exchange (s, the slower rank) |" % (f"{particles:,}", a.steps),
            "|---|---|---|---|---|"]
    for label, _, _ in CONFIGS:
        rates = [r for r, _, _ in runs[label]]
        rows.append("| %s | %s | %.1f%% | %s | %s |" % (
            label, ", ".join("%.3g" % r for r in rates), 100.0 * statistics.median(rates) / base,
            ", ".join("%.1f%%" % (100.0 * h) for _, h, _ in runs[label]),
            ", ".join("%.2f" % t for _, _, t in runs[label])))
    if a.edinburgh:
        rows += [""] + edinburgh_rows(exe, a.rounds)
    rows += ["", "Measured by `scripts/scaling.py --rounds %d --steps %d%s` on %s, %s; one binary, the "
             "configurations alternate, one sitting; the shares are of the phases' (`-log_view` events') time."
             % (a.rounds, a.steps, " --edinburgh" if a.edinburgh else "", machine_text(exe),
                datetime.date.today().isoformat())]
    table = "\n".join(rows) + "\n"
    print(table)
    if a.doc:
        write_tables(a.doc, "scaling", table)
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
