#!/usr/bin/env python3
"""The sheet ahead of the Bui et al. (2008) column's deposit (inputs/column-bui2008.opts, plane
strain) at 5, 2 and 1 mm, run to rest on 2 ranks, as the input has it (its no-slip floor grips
loose material only through the artificial viscosity) and with -wall_loose_friction 0.36 (tan of
the rods' 19.8 degrees: the floor brakes loose material as a Coulomb floor would): how far it
reaches and how much mass it holds. For each run: the connected front, the 2-layer toe (which
shrinks with the spacing: part of the front's "growth" is the measure), the toe at a fixed 10 mm
thickness, the reach of 95% and 99% of the mass (scripts/column_profile.py), and the share of the
mass beyond the 10 mm toe of the finest run as the input has it. Reference: Lube et al. (2005),
(L - L0)/L0 = 1.2 a = 0.6 for a = 0.5, L = 0.32 m.
A second table gives the state of the particles at rest in the last 5 cm of the deposit before
its 10 mm toe and in the sheet beyond it (medians): height over the spacing, density, pressure
against the one-layer rho g dx / 2, plastic strain and the height they started from (the level
marker). A third follows the sheet's particles (those beyond the run's own 10 mm toe at the end)
through snapshots every 0.02 s while they slide: their median speed at its peak, the share of
them loose (below -material_loose_density, so carrying no stress) from that peak until the median
speed falls below 0.05 m/s, and their mean deceleration over that span in units of g (a Coulomb
slide at tan 19.8 deg: 0.36). Prints the tables and writes them into doc/validation.md between
<!-- column_sheet:begin --> and <!-- column_sheet:end -->, <!-- column_sheet_state:begin --> and
<!-- column_sheet_state:end -->, <!-- column_sheet_motion:begin --> and <!-- column_sheet_motion:end -->.

  python3 scripts/column_sheet.py [--cases 2mm 2mm-loose ...]
"""
import csv
import os
import statistics
import sys

sys.path.insert(0, os.path.dirname(__file__))
from column_profile import deposit_points, deposit_profile, mass_reach, read_summary, toe_at  # noqa: E402
from compare_laws import ROOT, compare_arguments, done_figures, finish_table, run  # noqa: E402
import run_output  # noqa: E402

LOOSE_MU = 0.36  # tan 19.8 deg, the rods' friction
FLOORS = {"": ("the input's", []), "-loose": ("-wall_loose_friction %g" % LOOSE_MU,
                                              ["-wall_loose_friction", str(LOOSE_MU)])}
CASES = {"%dmm%s" % (mm, f): (mm / 1000.0, f) for f in FLOORS for mm in (5, 2, 1)}
L0 = 0.2
RHO, G = 2650.0, 9.81  # the input's density and gravity
LOOSE = 0.99            # the input's -material_loose_density (the default)
SNAPSHOT_EVERY = 0.02   # s


def sheet_motion(out, ids):
    """The sheet's particles (global ids `ids`) through the run's snapshots: their median speed at
    its peak and when, the mean share of them loose from then until the median speed falls below
    0.05 m/s, and the mean deceleration over that span in units of g."""
    import numpy as np
    track = []
    for snap in run_output.read_snapshots(out):
        mine = np.isin(snap["gid"], ids) & (snap["kind"] == 0)
        speed = np.hypot(snap["velocity"][mine, 0], snap["velocity"][mine, 1])
        track.append((snap["time"], float(np.median(speed)), float(np.mean(snap["density"][mine] < LOOSE * RHO))))
    peak = max(range(len(track)), key=lambda k: track[k][1])
    stop = next((k for k in range(peak, len(track)) if track[k][1] < 0.05), len(track) - 1)
    span = track[peak:stop + 1]
    t0, v0, _ = track[peak]
    t1, v1, _ = track[stop]
    return v0, t0, statistics.mean(r[2] for r in span), (v0 - v1) / max(t1 - t0, 1e-9) / G


def state_row(dx, label, band):
    """Medians of the particles of `band` (rows of particles_final.csv) as a table row."""
    def med(key):
        return statistics.median(float(r[key]) for r in band)
    return "| %g mm | %s | %d | %.2f | %.4f | %.1f Pa (%.0f) | %.2f | %.3f m |" % (
        dx * 1000, label, len(band), med("y") / dx, med("rho") / RHO, med("pressure"), RHO * G * dx / 2,
        med("plastic_strain"), med("marker"))


def main():
    a, env, _ = compare_arguments(__doc__, list(CASES), "column-sheet")
    results = []
    for name in a.cases:
        dx, floor = CASES[name]
        out = os.path.join(a.work, name)
        stdout = run(a.binary, ["-options_file", os.path.join(ROOT, "inputs", "column-bui2008.opts"),
                                "-particle_spacing", str(dx), "-output_dir", out, "-output_progress_every", "1000000",
                                "-snapshot_every_time", str(SNAPSHOT_EVERY)] + FLOORS[floor][1], env)
        done, steps, wall = done_figures(stdout)
        if "at rest" not in done:
            sys.exit("%s did not come to rest: %s" % (name, done))
        summary = read_summary(out)
        front, toe2, _, _, _, _ = deposit_profile(out, dx)
        toe10 = toe_at(deposit_points(out, summary), dx, 0.01)
        r95, r99 = (mass_reach(out, summary, q) for q in (0.95, 0.99))
        results.append((name, dx, out, front, toe2, toe10, r95, r99, steps, wall))
    # The mass beyond the finest run's 10 mm toe (the input's floor), in every run.
    plain = [r for r in results if not CASES[r[0]][1]] or results
    edge = min(plain, key=lambda r: r[1])[5]
    rows = ["| floor for loose material | spacing | front | toe, 2 layers | toe, 10 mm | 95%% of the mass | "
            "99%% of the mass | mass beyond %.3f m | steps | wall time |" % edge,
            "|---|---|---|---|---|---|---|---|---|---|"]
    state = ["| floor for loose material | spacing | where | particles | height / dx | density / rho0 | "
             "pressure (rho g dx / 2) | plastic strain | started at height |", "|---|---|---|---|---|---|---|---|---|"]
    motion = ["| floor for loose material | spacing | sheet particles | peak median speed (at) | loose while sliding | "
              "deceleration / g (Coulomb at tan 19.8 deg: 0.36) |", "|---|---|---|---|---|---|"]
    for name, dx, out, front, toe2, toe10, r95, r99, steps, wall in results:
        floor = FLOORS[CASES[name][1]][0]
        material = [r for r in csv.DictReader(open(os.path.join(out, "particles_final.csv"))) if r["kind"] == "0"]
        for label, lo, hi in (("deposit, 5 cm before its 10 mm toe", toe10 - 0.05, toe10),
                              ("sheet, beyond the 10 mm toe", toe10, float("inf"))):
            band = [r for r in material if lo <= float(r["x"]) < hi]
            if band:
                state.append("| %s %s" % (floor, state_row(dx, label, band)))
        total = sum(float(r["mass"]) for r in material)
        beyond = sum(float(r["mass"]) for r in material if float(r["x"]) > edge)
        rows.append("| %s | %g mm | %.3f m | %.3f m | %.3f m | %.3f m | %.3f m | %.2f%% | %d | %.0f s |" % (
            floor, dx * 1000, front, toe2, toe10, r95, r99, 100.0 * beyond / total, steps, wall))
        print(rows[-1], flush=True)
        sheet = [int(r["gid"]) for r in material if float(r["x"]) > toe10]
        if sheet:
            v0, t0, loose, decel = sheet_motion(out, sheet)
            motion.append("| %s | %g mm | %d | %.2f m/s (%.2f s) | %.0f%% | %.2f |" % (
                floor, dx * 1000, len(sheet), v0, t0, 100.0 * loose, decel))
    finish_table(a, CASES, "column_sheet", rows)
    finish_table(a, CASES, "column_sheet_state", state)
    finish_table(a, CASES, "column_sheet_motion", motion)

if __name__ == "__main__":
    main()
