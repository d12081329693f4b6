#!/usr/bin/env python3
"""Janssen in 3D with K fixed in advance, against resolution: the elastic bed of
`Relaxation.JanssenWithKFixedInAdvance*` (a 2 m cylinder filled to 6 m, mu_w = 0.3, c1 = 1.2,
pellet density and stiffness, relaxed from a stress-free start with the walls sliding up by a
quarter of the settlement and shear-free wall pairs, to |F|/|mg| < 2e-4 and the default kinetic
energy tolerance KE/MgH < 1e-10: the tests' 1e-12 is not reached in 3D at 6.7 cm within 10^5
iterations, where a slow mode keeps 1.2e-11), whose bed stays elastic, so that its
lateral ratio is K = nu / (1 - nu) = 0.667 before any run. Relaxes it axisymmetric at 10 cm (the
reference model) and as a quarter 3D model at 10, 6.7 and 5 cm (alpha = 1 during relaxation, as
the 3D rough cylinders of the tests), on the lattice build and on fitted walls with the material
packed against them (-silo_build fitted -silo_packing_iterations 100), each without and with the
force correction (-kernel_force_correction), on 2 ranks, and compares each layer's mean vertical stress
below one diameter of depth with Janssen's, K fixed in advance and K measured (the layers and
measures of scripts/plot_janssen.py). Prints the table and writes it into doc/validation.md between
<!-- janssen_3d:begin --> and <!-- janssen_3d:end -->. About 15 minutes on 2 cores.

  python3 scripts/janssen_3d.py [--binary build/gransph] [--cases axi-10,quarter-10,...]
"""
import argparse
import os
import re
import sys
import tempfile

sys.path.insert(0, os.path.dirname(__file__))
from compare_laws import ROOT, mpi_env, write_tables, run as run_two_ranks  # noqa: E402
import plot_janssen  # noqa: E402

DIAMETER, FILL, MU_W, NU = 2.0, 6.0, 0.3, 0.4
BED = ["-scene_type", "silo", "-scene_dim", "3", "-silo_shape", "cylinder", "-silo_diameter", str(DIAMETER),
       "-silo_height", "6.3", "-silo_fill_height", str(FILL), "-silo_outlet_width", "0.4",
       "-wall_condition", "coulomb", "-wall_friction", str(MU_W), "-wall_pair_shear_free",
       "-material_dp_c1", "1.2", "-relax", "-relax_wall_slip", "0.25", "-relax_force_rtol", "2e-4",
       "-relax_monitor_every", "0", "-time_max_steps", "1",
       "-checkpoint_at_end", "0"]
# name, label, model, spacing, extra options
CASES = [("axi-10", "axisymmetric, 10 cm", "axisymmetric", 0.1, []),
         ("quarter-10", "quarter 3D, 10 cm, α = 1 while relaxing", "quarter", 0.1, ["-relax_viscosity_alpha", "1"]),
         ("quarter-6.7", "quarter 3D, 6.7 cm, α = 1 while relaxing", "quarter", 0.2 / 3, ["-relax_viscosity_alpha", "1"]),
         ("quarter-5", "quarter 3D, 5 cm, α = 1 while relaxing", "quarter", 0.05, ["-relax_viscosity_alpha", "1"])]
# The same quarters on fitted walls with the material packed against them (doc/silo.md).
PACKED = ["-relax_viscosity_alpha", "1", "-silo_build", "fitted", "-silo_packing_iterations", "100"]
CASES += [("packed-%s" % cm, "quarter 3D, %s cm, α = 1 while relaxing, fitted walls, packed 100" % cm, "quarter", dx, PACKED)
          for cm, dx in (("10", 0.1), ("6.7", 0.2 / 3), ("5", 0.05))]
# Each of them again with the force correction (doc/engine.md), which takes the lattice's 2-3%
# excess of the weight out of a bed at rest (doc/validation.md, frictionless columns).
CORRECTED = ["-kernel_force_correction"]
CASES += [(name + "-corrected", label + ", force correction", model, dx, extra + CORRECTED)
          for name, label, model, dx, extra in list(CASES)]


def main():
    ap = argparse.ArgumentParser(description=__doc__, formatter_class=argparse.RawDescriptionHelpFormatter)
    ap.add_argument("--binary", default=os.path.join(ROOT, "build", "gransph"))
    ap.add_argument("--cases", default=",".join(c[0] for c in CASES))
    ap.add_argument("--doc", default=os.path.join(ROOT, "doc", "validation.md"))
    a = ap.parse_args()
    chosen = a.cases.split(",")
    k0 = NU / (1 - NU)
    rows = ["| model | material particles | iterations | wall time (2 ranks) | K measured | "
            "worst \\|σ_v/Janssen − 1\\|, K = ν/(1 − ν) = %.3f fixed in advance | the same, K measured | "
            "τ_w/σ_n from the layer balance, mean (max); μ_w = %g |" % (k0, MU_W),
            "|---|---|---|---|---|---|---|---|"]
    with tempfile.TemporaryDirectory() as work:
        for name, label, model, dx, extra in CASES:
            if name not in chosen:
                continue
            out = os.path.join(work, name)
            log = run_two_ranks(a.binary, BED + ["-model", model, "-particle_spacing", repr(dx), "-output_dir", out] +
                                extra, mpi_env())
            f = plot_janssen.layer_fit(out, DIAMETER, FILL, MU_W, dx, axisymmetric=model == "axisymmetric",
                                       k_fixed=k0)
            done = re.search(r"relaxation converged in (\d+) iterations, .*?wall ([0-9.]+) s", log)
            material = re.search(r"scene, (\d+) material", log)
            mus = plot_janssen.wall_friction(f)
            rows.append("| %s | %s | %s | %s | %.3f | **%.1f%%** | %.1f%% | %.3f (%.3f) |" % (
                label, material.group(1) if material else "?", done.group(1) if done else "?",
                "%s s" % done.group(2) if done else "?", f["K"], 100 * f["worst_fixed"], 100 * f["worst"],
                sum(mus) / len(mus), max(mus)))
            print(rows[-1], flush=True)
    table = "\n".join(rows) + "\n"
    print(table)
    if set(chosen) == {c[0] for c in CASES}:
        write_tables(a.doc, "janssen_3d", table)


if __name__ == "__main__":
    main()
