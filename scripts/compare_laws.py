#!/usr/bin/env python3
"""The Bui et al. (2008) column collapse with each constitutive law, against Lube's scaling.

Runs the plane-strain column of inputs/column-bui2008.opts (geometry, elastic constants, floor,
stop rule) on 2 ranks with each law at each spacing, measures the deposit with
scripts/column_profile.py, prints a table and writes it into doc/validation.md between the
markers <!-- compare_laws:begin --> and <!-- compare_laws:end -->.

The laws share the static cone of the Drucker-Prager plane-strain fit to phi = 19.8 deg
(c1 = 0.5758, q = c1 p): the viscoplastic law takes the same c1; mu(I) takes
mu_s = c1 / sqrt(3) (sqrt(J2) = mu p is q = sqrt(3) mu p), mu_2 = mu_s + 0.26 and I_0 = 0.279
(the spread and I_0 of Jop et al.'s glass beads), grain diameter 1.5 mm and grain density
2650 kg/m^3 (assumed for the rods, not fitted).

  python3 scripts/compare_laws.py [--spacings 0.005 0.002] [--binary build/gransph]
"""
import argparse
import math
import os
import re
import subprocess
import sys

sys.path.insert(0, os.path.dirname(__file__))
from column_profile import deposit_profile  # noqa: E402

ROOT = os.path.join(os.path.dirname(os.path.abspath(__file__)), "..")
COLUMN = ("-scene_type column -scene_dim 2 -column_length 0.2 -column_height 0.1 -column_domain_length 0.6 "
          "-material_density 2650 -material_shear_modulus 323077 -material_poisson_ratio 0.3 -scene_geostatic "
          "-wall_condition no_slip -viscosity_alpha 0.1 -time_end 1.5 -stop_at_rest -stop_min_time 0.3 "
          "-stop_rest_ratio 1e-3 -output_series_every 20 -output_progress_every 1000000").split()
C1 = 3.0 * math.sqrt(3.0) * math.tan(math.radians(19.8)) / math.sqrt(9.0 + 12.0 * math.tan(math.radians(19.8)) ** 2)
MU_S = C1 / math.sqrt(3.0)
LAWS = [
    ("drucker_prager", "c1 = %.4f" % C1, ["-material_model", "drucker_prager", "-material_dp_c1", repr(C1)]),
    ("viscoplastic_drucker_prager", "c1 = %.4f, fluidity 1000 1/s, N = 1" % C1,
     ["-material_model", "viscoplastic_drucker_prager", "-material_vp_c1", repr(C1), "-material_vp_fluidity", "1000"]),
    ("viscoplastic_drucker_prager", "c1 = %.4f, fluidity 100 1/s, N = 1" % C1,
     ["-material_model", "viscoplastic_drucker_prager", "-material_vp_c1", repr(C1), "-material_vp_fluidity", "100"]),
    ("mu_i", "mu_s = %.4f, mu_2 = %.4f, I_0 = 0.279, d = 1.5 mm" % (MU_S, MU_S + 0.26),
     ["-material_model", "mu_i", "-material_mui_mu_s", repr(MU_S), "-material_mui_mu_2", repr(MU_S + 0.26),
      "-material_mui_i0", "0.279", "-material_mui_grain_diameter", "0.0015", "-material_mui_grain_density", "2650"]),
]


def main():
    ap = argparse.ArgumentParser(description=__doc__, formatter_class=argparse.RawDescriptionHelpFormatter)
    ap.add_argument("--spacings", type=float, nargs="+", default=[0.005, 0.002])
    ap.add_argument("--binary", default=os.path.join(ROOT, "build", "gransph"))
    ap.add_argument("--work", default=os.path.join(ROOT, "out", "compare-laws"))
    ap.add_argument("--doc", default=os.path.join(ROOT, "doc", "validation.md"))
    a = ap.parse_args()
    env = dict(os.environ, OMPI_ALLOW_RUN_AS_ROOT="1", OMPI_ALLOW_RUN_AS_ROOT_CONFIRM="1",
               OMPI_MCA_rmaps_base_oversubscribe="1")
    lube = 0.2 * (1.0 + 1.2 * 0.5)
    rows = ["| law | parameters | spacing | steps to rest | wall time (2 ranks) | height at the wall | "
            "toe (> 2 layers) | (L_toe − L0)/L0 | connected front |",
            "|---|---|---|---|---|---|---|---|---|"]
    for dx in a.spacings:
        for k, (law, text, opts) in enumerate(LAWS):
            out = os.path.join(a.work, "%s-%d-dx%g" % (law, k, dx))
            cmd = ["mpiexec", "-n", "2", a.binary] + COLUMN + ["-particle_spacing", repr(dx), "-output_dir", out] + opts
            log = subprocess.run(cmd, env=env, capture_output=True, text=True)
            if log.returncode != 0:
                sys.exit("run failed: %s\n%s" % (" ".join(cmd), log.stderr))
            done = [line for line in log.stdout.splitlines() if line.startswith("done:")][0]
            steps = int(re.search(r"after (\d+) steps", done).group(1))
            t_end = float(re.search(r"t = ([0-9.e+-]+) s", done).group(1))
            wall = float(re.search(r"wall ([0-9.]+) s", done).group(1))
            front, toe, height, L0, _, _ = deposit_profile(out, dx)
            rows.append("| `%s` | %s | %g mm | %d (%.2f s) | %.1f s | %.4f m | %.3f m | %.2f | %.3f m |" % (
                law, text, dx * 1000, steps, t_end, wall, height, toe, (toe - L0) / L0, front))
            print(rows[-1], flush=True)
    table = "\n".join(rows) + "\n\nLube et al. (2005): (L∞ − L0)/L0 ≈ 1.2 a = 0.60, L∞ ≈ %.2f m.\n" % lube
    text = open(a.doc, encoding="utf-8").read()
    begin, end = "<!-- compare_laws:begin -->", "<!-- compare_laws:end -->"
    if begin in text and end in text:
        head, rest = text.split(begin, 1)
        text = head + begin + "\n" + table + end + rest.split(end, 1)[1]
        open(a.doc, "w", encoding="utf-8").write(text)
        print("wrote the table into", a.doc)


if __name__ == "__main__":
    main()
