#!/usr/bin/env python3
"""The hopper its own wall friction (-wall_hopper_condition, -wall_hopper_friction): which walls
set the flow pattern. The conical hopper of inputs/silo-hopper-regime.opts at half-angle 45 deg
(axisymmetric, 5 cm, material friction angle delta = 30 deg), with its vertical walls and its
hopper each smooth (phi_w = 5 deg) or rough (20 deg), discharged on 2 ranks and classified as
scripts/hopper_regime.py does (R: wall / axis speed in the hopper; D: level-marker drop at the
wall / surface drop). Reference: Jenike's conical mass-flow limit (Leung et al. 2019, Eqs. 5-6),
which depends on the hopper's wall friction alone: theta_c = 52.5 deg for 5 deg (mass flow at
45 deg), 28.4 deg for 20 deg (funnel flow).
Prints the table and writes it into doc/silo.md between <!-- hopper_walls:begin --> and
<!-- hopper_walls:end -->.

  python3 scripts/hopper_walls.py     # about 4 min on 2 cores
"""
import math
import os
import sys

sys.path.insert(0, os.path.dirname(__file__))
from compare_laws import ROOT, compare_arguments, finish_table, run  # noqa: E402
from hopper_regime import INPUT, MODELS, OPEN, classify, jenike_expects  # noqa: E402

THETA = 45.0
# (vertical walls' phi_w, hopper's phi_w), degrees
CASES = {"smooth": (5.0, 5.0), "rough-hopper": (5.0, 20.0), "smooth-hopper": (20.0, 5.0), "rough": (20.0, 20.0)}


def main():
    a, env, _ = compare_arguments(__doc__, list(CASES), "hopper-walls", doc_name="silo.md")
    _, extra, duration, interval = MODELS["cone"]
    rows = ["| vertical walls φ_w (μ_w) | hopper φ_w (μ_w) | Jenike's limit θ_c (hopper) | Jenike expects at 45° "
            "| R (wall / axis speed) | D (wall drop / surface drop) | regime | agrees |",
            "|---|---|---|---|---|---|---|---|"]
    for name in a.cases:
        walls, hopper = CASES[name]
        mu_walls, mu_hopper = (math.tan(math.radians(p)) for p in (walls, hopper))
        out = os.path.join(a.work, name)
        run(a.binary, ["-options_file", INPUT] + extra + [
            "-silo_hopper_half_angle", str(THETA), "-wall_friction", "%.4f" % mu_walls,
            "-wall_hopper_condition", "coulomb", "-wall_hopper_friction", "%.4f" % mu_hopper,
            "-silo_particles_interval", str(interval), "-time_end", str(OPEN + duration + 0.01), "-output_dir", out],
            env)
        R, D, regime, _ = classify(out, "cone", THETA)
        limit, _, expected = jenike_expects("cone", THETA, hopper)
        ok = "—" if expected == "either" or regime in ("transitional", "no data") else (
            "yes" if expected == regime else "**no**")
        rows.append("| %g° (%.3f) | %g° (%.3f) | %.1f° | %s | %.2f | %.2f | %s | %s |" % (
            walls, mu_walls, hopper, mu_hopper, limit, expected, R, D, regime, ok))
        print(rows[-1], flush=True)
    finish_table(a, list(CASES), "hopper_walls", rows)


if __name__ == "__main__":
    main()
