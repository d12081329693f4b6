#!/usr/bin/env python3
"""Closed 3D silos at rest (doc/stability.md case 7): the thesis silo as a quarter model at 30 cm,
a cylinder and a 30-degree conical hopper on fitted walls and a box on lattice walls (fitted
walls are not offered for a box), relaxed and then 10,000 steps undamped at alpha = 0.1. What
the walls issue asks: the kinetic energy decays, and no stress changes by more than 1% of the
particle's sigma_v (run_output.stress_change). For each geometry: as relaxed by default; with
hourglass control (elastic only; alpha_hg 0.2 on fitted walls, 0.5 on the lattice, the values
doc/stability.md found to hold them); the same relaxed to a tighter force balance
(-relax_force_rtol 2e-5, against the default 1e-3); and that with the force correction.
Runs on 2 ranks, prints the table and writes it into doc/stability.md between
<!-- silo_at_rest:begin --> and <!-- silo_at_rest:end --> (all runs only).

  python3 scripts/silo_at_rest.py [--binary build/gransph]
"""
import os
import sys

sys.path.insert(0, os.path.dirname(__file__))
import compare_walls  # noqa: E402
from compare_laws import compare_arguments, write_tables  # noqa: E402

GEOMETRIES = [("cylinder, fitted walls", ["-silo_build", "fitted"], "0.2"),
              ("30° cone, fitted walls", ["-silo_build", "fitted", "-silo_bottom", "hopper",
                                          "-silo_hopper_half_angle", "30"], "0.2"),
              ("box 3.8 × 3.8 m, lattice walls", ["-silo_build", "lattice", "-silo_shape", "box",
                                                  "-silo_depth", "3.8"], "0.5")]
TIGHT = ["-relax_force_rtol", "2e-5"]


def variants():
    rows = []
    for name, geometry, alpha in GEOMETRIES:
        hourglass = ["-viscosity_hourglass", alpha, "-viscosity_hourglass_elastic"]
        rows += [("%s, as relaxed by default" % name, geometry),
                 ("%s, α_hg = %s elastic only" % (name, alpha), geometry + hourglass),
                 ("%s, α_hg = %s, relaxed to 2e-5" % (name, alpha), geometry + hourglass + TIGHT),
                 ("%s, α_hg = %s, relaxed to 2e-5, force correction" % (name, alpha),
                  geometry + hourglass + TIGHT + ["-kernel_force_correction"])]
    return rows


def main():
    a, env, _ = compare_arguments(__doc__, ["rest"], "silo-at-rest", doc_name="stability.md")
    rows = compare_walls.rest_rows(a, env, variants(), "silo, variant")
    table = "\n".join(rows) + "\n"
    print(table)
    write_tables(a.doc, "silo_at_rest", table)


if __name__ == "__main__":
    main()
