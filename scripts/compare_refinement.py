#!/usr/bin/env python3
"""Refinement by zones (doc/adaptive.md) against uniform spacing, on two silos:

- thesis: the thesis silo (inputs/thesis-silo-3d.opts, axisymmetric, relaxed), W from 2 to 12 s
  after opening at uniform 10, 5 and 2.5 cm, and at 10 cm in the bulk with zones about the
  outlet refined to 5 cm and to 2.5 cm; the reference is the uniform 2.5 cm run;
- slot: the plane-strain silo (inputs/silo-plane-strain.opts, 0.2 m slot), W from 1 to 3 s
  after opening at uniform 2 and 1 cm, and at 2 cm (and 4 cm) in the bulk with zones refined to
  1 cm; the reference is the uniform 1 cm run (20 across the slot);
- thesis-multirate, slot-multirate: the finest refined input of each, with multi-rate steps
  (-time_multirate) against one rate for all (the reference).

Beverloo's W is in each table too; the wall time says what the zones save. Runs on 2 ranks,
prints the tables and writes them into doc/adaptive.md between the markers
<!-- compare_refinement_<case>:begin --> and <!-- compare_refinement_<case>:end -->.

  python3 scripts/compare_refinement.py [--cases thesis slot thesis-multirate slot-multirate]
      [--variants KEY ...]

Run it on an otherwise idle machine (the wall times are part of the result). The thesis case
takes about 30 minutes on 2 cores (most of it the uniform 2.5 cm run), the slot about 5.
"""
import os
import re
import sys

sys.path.insert(0, os.path.dirname(__file__))
from compare_laws import ROOT, RunFailed, compare_arguments, run, silo_figures, write_tables  # noqa: E402

# Per case: input, W window (s after opening), simulated time, reference variant and the
# variants (key, label, options).
CASES = {
    "thesis": dict(
        input="thesis-silo-3d.opts", window=(2.0, 12.0), time_end=13.0, reference="uniform-2.5",
        variants=[  # the outlet is 1.8 m wide
            ("uniform-10", "uniform 10 cm", ["-particle_spacing", "0.1"]),
            ("uniform-5", "uniform 5 cm", ["-particle_spacing", "0.05"]),
            ("refined-10-5", "10 cm, 5 cm within 1.5 outlet widths",
             ["-particle_spacing", "0.1", "-refine_radii_outlet", "1.5"]),
            ("refined-10-2.5", "10 cm, 5 cm within 1.5 and 2.5 cm within 0.75 outlet widths",
             ["-particle_spacing", "0.1", "-refine_radii_outlet", "1.5,0.75"]),
            ("uniform-2.5", "uniform 2.5 cm", ["-particle_spacing", "0.025"]),
        ]),
    "slot": dict(
        input="silo-plane-strain.opts", window=(1.0, 3.0), time_end=3.3, reference="uniform-1",
        variants=[  # the slot is 0.2 m wide
            ("uniform-2", "uniform 2 cm", ["-particle_spacing", "0.02"]),
            ("refined-2-1", "2 cm, 1 cm within 1.5 outlet widths",
             ["-particle_spacing", "0.02", "-refine_radii_outlet", "1.5"]),
            ("refined-4-1", "4 cm, 2 cm within 3 and 1 cm within 1.5 outlet widths",
             ["-particle_spacing", "0.04", "-refine_radii_outlet", "3,1.5"]),
            ("uniform-1", "uniform 1 cm", ["-particle_spacing", "0.01"]),
        ]),
    # Multi-rate steps (-time_multirate) against one rate for all, on the two refined inputs above.
    "thesis-multirate": dict(
        input="thesis-silo-3d.opts", window=(2.0, 12.0), time_end=13.0, reference="single-10-2.5",
        variants=[
            ("single-10-2.5", "10 cm, 5 cm within 1.5 and 2.5 cm within 0.75 outlet widths, one rate",
             ["-particle_spacing", "0.1", "-refine_radii_outlet", "1.5,0.75"]),
            ("multi-10-2.5", "the same, multi-rate",
             ["-particle_spacing", "0.1", "-refine_radii_outlet", "1.5,0.75", "-time_multirate"]),
        ]),
    "slot-multirate": dict(
        input="silo-plane-strain.opts", window=(1.0, 3.0), time_end=3.3, reference="single-4-1",
        variants=[
            ("single-4-1", "4 cm, 2 cm within 3 and 1 cm within 1.5 outlet widths, one rate",
             ["-particle_spacing", "0.04", "-refine_radii_outlet", "3,1.5"]),
            ("multi-4-1", "the same, multi-rate",
             ["-particle_spacing", "0.04", "-refine_radii_outlet", "3,1.5", "-time_multirate"]),
        ]),
}


def particles(stdout):
    """Material particles of the run after refinement (per level where refined)."""
    refined = re.search(r"material particles per level ([0-9 /]+), walls", stdout)
    if refined:
        counts = [int(c) for c in refined.group(1).split("/")]
        return "%d (%s)" % (sum(counts), " + ".join(str(c) for c in counts))
    return re.search(r"(\d+) material \+", stdout).group(1)


def run_case(name, case, a, env):
    window = case["window"]
    results = {}
    for key, label, opts in case["variants"]:
        if a.variants and key not in a.variants:
            continue
        out = os.path.join(a.work, name, key)
        try:
            stdout = run(a.binary, ["-options_file", os.path.join(ROOT, "inputs", case["input"]),
                                    "-output_dir", out, "-silo_particles_interval", "0", "-time_end",
                                    repr(case["time_end"])] + opts, env, allow_failure=True)
        except RunFailed as failed:
            results[key] = (label, None, str(failed))
            print("%s: failed: %s" % (label, failed), flush=True)
            continue
        s, w, wall = silo_figures(out, stdout, *window)
        results[key] = (label, (s, w, wall, particles(stdout)), None)
        print("%s: W = %.4g kg/s, wall %.0f s" % (label, w, wall), flush=True)
    ref = results.get(case["reference"])
    w_ref = ref[1][1] if ref and ref[1] else None
    wall_ref = ref[1][2] if ref and ref[1] else None
    unit = "kg/s" if name == "thesis" else "kg/s per m"
    ref_label = dict((k, l) for k, l, _ in case["variants"])[case["reference"]]
    rows = ["| spacing | material particles | W, %g to %g s after opening (%s) | W / W(%s) | W / Beverloo | "
            "wall time (%g s simulated) | wall / wall(%s) |" % (window + (unit, ref_label, case["time_end"], ref_label)),
            "|---|---|---|---|---|---|---|"]
    for key, _, _ in case["variants"]:
        if key not in results:
            continue
        label, figures, failure = results[key]
        if failure:
            rows.append("| %s | | failed: %s | | | | |" % (label, failure))
            continue
        s, w, wall, count = figures
        rows.append("| %s | %s | %.4g | %s | %.3f | %.0f s | %s |" % (
            label, count, w, "%.3f" % (w / w_ref) if w_ref else "", w / float(s["beverloo_kg_s"]), wall,
            "%.2f" % (wall / wall_ref) if wall_ref else ""))
    table = "\n".join(rows) + "\n"
    print(table, flush=True)
    if len(results) == len(case["variants"]):
        write_tables(a.doc, "compare_refinement_" + name, table)


def main():
    def extra(ap):
        ap.add_argument("--variants", nargs="+", default=None,
                        help="run only these variants (the table is then printed, not written)")

    a, env, _ = compare_arguments(__doc__, list(CASES), "compare-refinement", extra)
    if a.doc.endswith("validation.md"):
        a.doc = os.path.join(ROOT, "doc", "adaptive.md")
    for name in a.cases:
        run_case(name, CASES[name], a, env)


if __name__ == "__main__":
    main()
