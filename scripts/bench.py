#!/usr/bin/env python3
"""Throughput benchmark: fixed 3D and plane-strain cases for a set number of steps.

Prints, per case: material particles, mean neighbours, particle-steps per second per core,
pair interactions per second per core (particle-steps times the mean number of neighbours
within the kernel's support: each pair counted from both of its particles, as the pair passes
visit it, so a code that visits each pair once does half as many for the same work),
the share of time per phase (PETSc -log_view events), and memory per particle: the peak
resident size over the particles held, the same less the process's size before the scene
(libraries, MPI, PETSc), and what the main structures hold. The runs write no checkpoint at
their end (-checkpoint_at_end 0): its first write maps HDF5's and MPI-IO's code and state,
about 4.5 MB whatever the size (4.2 MB at 100k particles, 4.8 MB at 284k), which is not memory
per particle and is not a step.
Run it on an otherwise idle machine; compare figures from one run, not across machines.

    scripts/bench.py [--ranks N] [--quick] [--build build] [--doc doc/performance.md --marker bench_now]
    scripts/bench.py --baseline OLD_BUILD [--rounds 2] [--doc doc/performance.md [--marker bench]]

With --baseline the two binaries run alternately, --rounds times each, case by case, and a table
of both throughputs and their ratio is printed; with --doc it is also written into that file
between <!-- bench:begin --> and <!-- bench:end -->, with the machine it was measured on.
"""
import argparse
import datetime
import os
import platform
import re
import statistics
import subprocess
import sys
import tempfile

ROOT = os.path.dirname(os.path.dirname(os.path.abspath(__file__)))

PELLETS = ["-material_density", "2260", "-material_shear_modulus", "2e6", "-material_poisson_ratio",
           "0.4", "-material_dp_c1", "1.05", "-material_dp_c2", "0"]
BUI = ["-material_density", "2650", "-material_shear_modulus", "323077", "-material_poisson_ratio", "0.3",
       "-material_friction_angle", "19.8", "-material_dp_fit", "plane_strain"]

# name, options, steps (full), steps (quick)
CASES = [
    ("3D pellets column, Wendland C2 h=1.3dx (default)",
     ["-scene_dim", "3", "-column_length", "0.8", "-column_height", "0.4", "-column_width", "0.4",
      "-column_domain_length", "1.2", "-particle_spacing", "0.0085", "-scene_geostatic"] + PELLETS, 20, 5),
    ("plane strain Bui 2008 column, dx 2 mm, Wendland C2 h=1.2dx",
     ["-scene_dim", "2", "-column_length", "0.2", "-column_height", "0.1", "-column_domain_length", "0.6",
      "-particle_spacing", "0.002", "-kernel_h_ratio", "1.2", "-scene_geostatic"] + BUI, 400, 100),
    ("plane strain Bui 2008 column, dx 2 mm, cubic spline h=1.2dx",
     ["-scene_dim", "2", "-column_length", "0.2", "-column_height", "0.1", "-column_domain_length", "0.6",
      "-particle_spacing", "0.002", "-kernel_type", "cubic", "-kernel_h_ratio", "1.2", "-scene_geostatic"] + BUI,
     400, 100),
    ("3D pellets column, thesis settings: quintic h=2dx",
     ["-scene_dim", "3", "-column_length", "0.4", "-column_height", "0.2", "-column_width", "0.2",
      "-column_domain_length", "0.6", "-particle_spacing", "0.01", "-kernel_type", "quintic",
      "-kernel_h_ratio", "2.0", "-scene_geostatic"] + PELLETS, 5, 2),
]

EVENTS = ["NeighbourSearch", "PairsInRange", "HaloExchange", "Migration", "WallExtrapolate", "RatesLoop", "StressPlastic",
          "ForceLoop", "Integrate", "Rebalance"]


def run_case(exe, ranks, opts, steps, work):
    env = dict(os.environ, OMPI_ALLOW_RUN_AS_ROOT="1", OMPI_ALLOW_RUN_AS_ROOT_CONFIRM="1",
               OMPI_MCA_rmaps_base_oversubscribe="1")
    cmd = ["mpiexec", "-n", str(ranks), exe, "-scene_type", "column", "-wall_condition", "free_slip",
           "-time_max_steps", str(steps), "-output_dir", work, "-output_progress_every", "100000",
           "-output_series_every", "100000", "-checkpoint_at_end", "0", "-log_view"] + opts
    out = subprocess.run(cmd, env=env, capture_output=True, text=True)
    if out.returncode != 0:
        sys.exit("case failed:\n" + out.stdout[-2000:] + out.stderr[-2000:])
    summary = {}
    with open(os.path.join(work, "summary.txt")) as f:
        for line in f:
            k, _, v = line.partition(":")
            summary[k.strip()] = v.strip()
    times = {}
    total = None
    for line in out.stdout.splitlines():
        m = re.match(r"Time \(sec\):\s+([0-9.e+-]+)", line)
        if m:
            total = float(m.group(1))
        parts = line.split()
        if parts and parts[0] in EVENTS and len(parts) > 3:
            times[parts[0]] = float(parts[3])
    return summary, times, total


def shares_text(times):
    step_time = sum(times.values()) or 1.0
    return " ".join(f"{k}={100 * v / step_time:.0f}%" for k, v in sorted(times.items(), key=lambda kv: -kv[1])
                    if v / step_time >= 0.01)


def machine_text(exe):
    """CPU model, its vector extensions and the compiler the binary was configured with."""
    cpu, flags = platform.processor() or "unknown CPU", set()
    try:
        for line in open("/proc/cpuinfo"):
            if line.startswith("model name"):
                cpu = line.split(":", 1)[1].strip()
            elif line.startswith("flags"):
                flags = set(line.split(":", 1)[1].split())
                break
    except OSError:
        pass
    vectors = "AVX-512" if "avx512f" in flags else "AVX2" if "avx2" in flags else "no AVX2"
    compiler = "unknown compiler"
    cache = os.path.join(os.path.dirname(exe), "CMakeCache.txt")
    if os.path.exists(cache):
        m = re.search(r"^CMAKE_CXX_COMPILER:\w+=(.*)$", open(cache).read(), re.M)
        if m:
            out = subprocess.run([m.group(1), "--version"], capture_output=True, text=True).stdout
            compiler = out.splitlines()[0] if out else m.group(1)
    return f"{cpu}, {vectors}, {os.cpu_count()} cores; {compiler}"


def version(exe):
    out = subprocess.run([exe, "-version"], capture_output=True, text=True).stdout.split()
    return out[2].strip("()") if len(out) > 2 else exe


def write_doc(doc, table, marker="bench"):
    text = open(doc, encoding="utf-8").read()
    begin, end = f"<!-- {marker}:begin -->", f"<!-- {marker}:end -->"
    if begin not in text or end not in text:
        sys.exit(f"{doc} has no {begin} ... {end} markers")
    head, rest = text.split(begin, 1)
    open(doc, "w", encoding="utf-8").write(head + begin + "\n" + table + end + rest.split(end, 1)[1])
    print("wrote the table into", doc)


def compare(a, exe, baseline):
    """Both binaries, alternately, a.rounds times each, case by case."""
    rows = ["| case | material particles | mean neighbours | baseline, particle-steps/s/core | this build | "
            "ratio (medians) | marginal bytes/particle, baseline / this build | phases, this build |",
            "|---|---|---|---|---|---|---|---|"]
    for name, opts, steps, quick in CASES:
        runs = {"baseline": [], "new": []}
        for _ in range(a.rounds):
            for which, binary in (("baseline", baseline), ("new", exe)):
                with tempfile.TemporaryDirectory() as work:
                    s, times, _ = run_case(binary, a.ranks, opts, quick if a.quick else steps, work)
                runs[which].append((float(s["particle_steps_per_core_second"]), s, times))
        base = [r[0] for r in runs["baseline"]]
        new = [r[0] for r in runs["new"]]
        s, times = runs["new"][-1][1], runs["new"][-1][2]
        marginal = [float(runs[w][-1][1].get("marginal_memory_bytes_per_particle", "nan")) for w in ("baseline", "new")]
        row = (f"| {name} | {int(s['n_material']):,} | {float(s['mean_neighbours']):.1f} | "
               f"{', '.join(f'{v:.3g}' for v in base)} | {', '.join(f'{v:.3g}' for v in new)} | "
               f"{statistics.median(new) / statistics.median(base):.2f} | {marginal[0]:.0f} / {marginal[1]:.0f} | "
               f"{shares_text(times)} |")
        rows.append(row)
        print(row, flush=True)
    when = datetime.date.today().isoformat()
    names = [a.baseline_name or version(baseline), version(exe)]
    table = ("\n".join(rows) + "\n\n" +
             f"Baseline {names[0]}, this build {names[1]}. Measured {when} on {a.ranks} rank(s) by "
             f"`scripts/bench.py --baseline DIR --rounds {a.rounds}` ({machine_text(exe)}); the two binaries "
             f"alternate, case by case.\n")
    if a.doc:
        write_doc(a.doc, table, a.marker)


def main():
    ap = argparse.ArgumentParser(description=__doc__, formatter_class=argparse.RawDescriptionHelpFormatter)
    ap.add_argument("--ranks", type=int, default=1)
    ap.add_argument("--quick", action="store_true", help="fewer steps (a smoke run, not a measurement)")
    ap.add_argument("--build", default=os.path.join(ROOT, "build"))
    ap.add_argument("--baseline", help="a second build folder to compare with, run alternately")
    ap.add_argument("--rounds", type=int, default=2, help="runs of each binary per case with --baseline")
    ap.add_argument("--doc", help="write the table (with --baseline: the comparison) into this file")
    ap.add_argument("--baseline-name", help="what to call the baseline (default: the commit its -version prints)")
    ap.add_argument("--marker", default="bench",
                    help="with --doc: the table goes between <!-- MARKER:begin --> and <!-- MARKER:end -->")
    a = ap.parse_args()
    exe = os.path.join(a.build, "gransph")
    print(f"gransph benchmark, {a.ranks} rank(s)")
    if a.baseline:
        baseline = os.path.join(a.baseline, "gransph")
        if not os.access(baseline, os.X_OK):
            sys.exit(f"--baseline {a.baseline}: no gransph binary there (build the commit to compare with into it)")
        compare(a, exe, baseline)
        return
    print(f"{'case':58s} {'particles':>9s} {'neigh':>6s} {'p-steps/s/core':>15s} {'pairs/s/core':>13s} "
          f"{'B/particle':>10s} {'marginal':>8s}  phase shares")
    breakdowns = []
    rows = ["| case | material particles | mean neighbours | particle-steps/s/core | pair interactions/s/core | "
            "bytes/particle: peak, marginal | phases |", "|---|---|---|---|---|---|---|"]
    for name, opts, steps, quick in CASES:
        with tempfile.TemporaryDirectory() as work:
            s, times, total = run_case(exe, a.ranks, opts, quick if a.quick else steps, work)
        peak, marginal = (float(s.get(k, "nan")) for k in ("peak_memory_bytes_per_particle",
                                                            "marginal_memory_bytes_per_particle"))
        rate = float(s['particle_steps_per_core_second'])
        pairs = rate * float(s['mean_neighbours'])
        print(f"{name:58s} {int(s['n_material']):9d} {float(s['mean_neighbours']):6.1f} "
              f"{rate:15.4g} {pairs:13.4g} {peak:10.0f} {marginal:8.0f}  {shares_text(times)}", flush=True)
        rows.append(f"| {name} | {int(s['n_material']):,} | {float(s['mean_neighbours']):.1f} | "
                    f"{rate:.3g} | {pairs:.3g} | {peak:,.0f}, {marginal:,.0f} | {shares_text(times)} |")
        parts = {k: float(s.get("memory_bytes_per_particle_" + k, "nan")) for k in ("state", "neighbour_lists", "cells", "pair_passes")}
        breakdowns.append((name, parts))
    print("\nbytes per particle held in the main structures:")
    rows += ["", "| case, bytes per particle held | particle state | neighbour lists | cell index | pair passes |",
             "|---|---|---|---|---|"]
    for name, parts in breakdowns:
        print(f"{name:58s} " + " ".join(f"{k}={v:.0f}" for k, v in parts.items()))
        rows.append(f"| {name} | " + " | ".join(f"{v:.1f}" for v in parts.values()) + " |")
    if a.doc:
        when = datetime.date.today().isoformat()
        write_doc(a.doc, "\n".join(rows) + "\n\n" + f"Build {version(exe)}. Measured {when} on {a.ranks} rank(s) by "
                  f"`scripts/bench.py` ({machine_text(exe)}).\n", a.marker)


if __name__ == "__main__":
    main()
