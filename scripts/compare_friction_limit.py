#!/usr/bin/env python3
"""Coulomb walls bounded as a whole against bounded pair by pair (-wall_friction_limit total|pair),
each case against an independent reference:
  rest   silos relaxed to rest: the vertical stress against Janssen's curve and the wall shear
         tau_w/sigma_n from the layer balance against mu_w (scripts/plot_janssen.py), and at each
         material particle a wall pushes on, the walls' tangential force over mu_w times their
         normal force (the relaxation's own line); the plane-strain slot
         (inputs/silo-plane-strain-wall-slip.opts), the thesis silo (inputs/thesis-silo-3d.opts)
         axisymmetric at 7.5 cm and in quarter 3D at 30 cm, each as the input relaxes it (walls
         that slide, shear-free pairs) and loaded at once on walls at rest with the default pairs;
  flow   the main job (inputs/thesis-silo-3d.opts) discharging: the steady W (10% to 50% out)
         against Beverloo; the Bui et al. (2008) column at 2 mm on a Coulomb floor (mu 0.36 =
         tan 19.8 deg) under its no-slip back wall: the front, the 10 mm toe and the reach of 99%
         of the mass against Lube et al.'s L = 0.32 m (scripts/column_profile.py).
Runs on 2 ranks, prints the table and writes it into doc/relaxation.md between the markers
<!-- friction_limit:begin --> and <!-- friction_limit:end --> (all cases only).

  python3 scripts/compare_friction_limit.py [--cases rest flow]
"""
import os
import re
import subprocess
import sys

sys.path.insert(0, os.path.dirname(__file__))
from column_profile import deposit_points, deposit_profile, mass_reach, read_summary, toe_at  # noqa: E402
from compare_laws import ROOT, compare_arguments, done_figures, finish_table, run  # noqa: E402
import run_output  # noqa: E402

LIMITS = ["total", "pair"]
AT_ONCE = ["-wall_pair_shear_free", "false", "-relax_wall_slip", "0"]
THESIS = os.path.join(ROOT, "inputs", "thesis-silo-3d.opts")
# (name, input, extra options, plot_janssen.py geometry)
REST = [
    ("slot W 0.4 m, 2 cm, the input's walls (slide, shear-free pairs)",
     os.path.join(ROOT, "inputs", "silo-plane-strain-wall-slip.opts"), [],
     ["--diameter", "0.4", "--fill", "1.2", "--spacing", "0.02"]),
    ("thesis silo, axisymmetric, 7.5 cm, the main job's relaxation", THESIS, [],
     ["--diameter", "3.8", "--fill", "8.2", "--spacing", "0.075", "--axisymmetric"]),
    ("same, loaded at once on walls at rest, default pairs", THESIS, AT_ONCE,
     ["--diameter", "3.8", "--fill", "8.2", "--spacing", "0.075", "--axisymmetric"]),
    ("thesis silo, quarter 3D, 30 cm, the input's relaxation", THESIS,
     ["-model", "quarter", "-particle_spacing", "0.3"], ["--diameter", "3.8", "--fill", "8.2", "--spacing", "0.3"]),
    ("same, loaded at once on walls at rest, default pairs", THESIS,
     ["-model", "quarter", "-particle_spacing", "0.3"] + AT_ONCE,
     ["--diameter", "3.8", "--fill", "8.2", "--spacing", "0.3"]),
]
CONTACTS = re.compile(r"Coulomb walls push on (\d+) particles: wall shear / \(mu_w x normal force\) at most "
                      r"([0-9.]+), above 1.02 at ([0-9.]+)%, at or above 0.9 \(mobilised\) at ([0-9.]+)%")


def rest_rows(a, env, py):
    rows = ["| silo at rest | bound | iterations | worst \\|σ_v/Janssen − 1\\| | τ_w/σ_n, layer balance, mean (max) "
            "| contacts: wall shear / (μ_w × normal force) at most | above 1.02 | at or above 0.9 |",
            "|---|---|---|---|---|---|---|---|"]
    for k, (name, opts, extra, geometry) in enumerate(REST):
        mu = "0.49"
        for limit in LIMITS:
            out = os.path.join(a.work, "rest-%d-%s" % (k, limit))
            stdout = run(a.binary, ["-options_file", opts, "-output_dir", out, "-time_max_steps", "1",
                                    "-wall_friction_limit", limit] + extra, env)
            iterations = re.search(r"relaxation converged in (\d+) iterations", stdout).group(1)
            contacts = CONTACTS.search(stdout)
            plot = subprocess.run([py, os.path.join(ROOT, "scripts", "plot_janssen.py"), out, "--mu", mu] + geometry,
                                  capture_output=True, text=True, check=True).stdout
            worst = float(re.search(r"below one diameter of depth: ([0-9.]+)", plot).group(1))
            tau = re.search(r"below one diameter: mean ([0-9.]+), max ([0-9.]+)", plot)
            rows.append("| %s | %s | %s | %.1f%% | %s (%s) | %s | %s%% | %s%% |" % (
                name if limit == LIMITS[0] else "", limit, f"{int(iterations):,}", 100 * worst, tau.group(1),
                tau.group(2), contacts.group(2), contacts.group(3), contacts.group(4)))
            print(rows[-1], flush=True)
    return rows


def flow_rows(a, env):
    rows = ["| flow | bound | figure | reference | wall time |", "|---|---|---|---|---|"]
    for limit in LIMITS:
        out = os.path.join(a.work, "main-job-%s" % limit)
        stdout = run(a.binary, ["-options_file", THESIS, "-output_dir", out, "-silo_particles_interval", "0",
                                "-wall_friction_limit", limit], env)
        s = run_output.summary(out)
        w, beverloo = float(s["steady_flow_rate_kg_s"]), float(s["beverloo_kg_s"])
        rows.append("| %s | %s | steady W %.2f t/s (%.3f of Beverloo) | Beverloo %.2f t/s | %.0f s |" % (
            "main job (thesis silo, axisymmetric, 7.5 cm)" if limit == LIMITS[0] else "", limit, w / 1000,
            w / beverloo, beverloo / 1000, done_figures(stdout)[2]))
        print(rows[-1], flush=True)
    dx = 0.002
    for limit in LIMITS:
        out = os.path.join(a.work, "column-%s" % limit)
        stdout = run(a.binary, ["-options_file", os.path.join(ROOT, "inputs", "column-bui2008.opts"),
                                "-particle_spacing", str(dx), "-wall_floor_condition", "coulomb",
                                "-wall_floor_friction", "0.36", "-wall_friction_limit", limit, "-output_dir", out,
                                "-output_progress_every", "1000000"], env)
        done, _, wall = done_figures(stdout)
        if "at rest" not in done:
            sys.exit("the column (%s) did not come to rest: %s" % (limit, done))
        summary = read_summary(out)
        front = deposit_profile(out, dx)[0]
        toe10 = toe_at(deposit_points(out, summary), dx, 0.01)
        r99 = mass_reach(out, summary, 0.99)
        rows.append("| %s | %s | front %.3f m, 10 mm toe %.3f m, 99%% of the mass within %.3f m | Lube et al.: "
                    "0.32 m | %.0f s |" % ("Bui column, 2 mm, Coulomb floor μ 0.36, no-slip back wall"
                                         if limit == LIMITS[0] else "", limit, front, toe10, r99, wall))
        print(rows[-1], flush=True)
    return rows


def main():
    a, env, py = compare_arguments(__doc__, ["rest", "flow"], "friction-limit", doc_name="relaxation.md")
    rows = []
    if "rest" in a.cases:
        rows += rest_rows(a, env, py) + [""]
    if "flow" in a.cases:
        rows += flow_rows(a, env)
    finish_table(a, ["rest", "flow"], "friction_limit", rows)


if __name__ == "__main__":
    main()
