#!/usr/bin/env python3
"""Refinement by zones (doc/adaptive.md) against uniform spacing, on the thesis silo
(inputs/thesis-silo-3d.opts, axisymmetric, relaxed, discharged until the flow stops): W from
2 to 12 s after opening at uniform 10, 5 and 2.5 cm, and at 10 cm in the bulk with zones about
the outlet refined to 5 cm and 2.5 cm. The reference is the uniform 2.5 cm run (the spacing
study of doc/silo.md converges towards it) and Beverloo's W (d = 12 mm); the wall time says what
the zones save. Runs on 2 ranks, prints the table and writes it into doc/adaptive.md between the
markers <!-- compare_refinement:begin --> and <!-- compare_refinement:end -->.

  python3 scripts/compare_refinement.py [--variants uniform-10 ... refined-10-2.5] [--time-end 30]

Run it on an otherwise idle machine (the wall times are part of the result). The uniform 2.5 cm
run takes about 20 minutes on 2 cores, the whole table about 40.
"""
import os
import re
import sys

sys.path.insert(0, os.path.dirname(__file__))
from compare_laws import ROOT, RunFailed, compare_arguments, run, silo_figures, write_tables  # noqa: E402

# (key, label, options); the outlet is 1.8 m wide.
VARIANTS = [
    ("uniform-10", "uniform 10 cm", ["-particle_spacing", "0.1"]),
    ("uniform-5", "uniform 5 cm", ["-particle_spacing", "0.05"]),
    ("refined-10-5", "10 cm, 5 cm within 1.5 outlet widths",
     ["-particle_spacing", "0.1", "-refine_radii_outlet", "1.5"]),
    ("refined-10-2.5", "10 cm, 5 cm within 1.5 and 2.5 cm within 0.75 outlet widths",
     ["-particle_spacing", "0.1", "-refine_radii_outlet", "1.5,0.75"]),
    ("uniform-2.5", "uniform 2.5 cm", ["-particle_spacing", "0.025"]),
]
WINDOW = (2.0, 12.0)
REFERENCE = "uniform-2.5"


def particles(stdout):
    """Material particles of the run after refinement (per level where refined)."""
    refined = re.search(r"material particles per level ([0-9 /]+), walls", stdout)
    if refined:
        counts = [int(c) for c in refined.group(1).split("/")]
        return "%d (%s)" % (sum(counts), " + ".join(str(c) for c in counts))
    return re.search(r"(\d+) material \+", stdout).group(1)


def main():
    keys = [k for k, _, _ in VARIANTS]

    def extra(ap):
        ap.add_argument("--variants", nargs="+", default=keys, choices=keys)
        ap.add_argument("--time-end", type=float, default=30.0)

    a, env, _ = compare_arguments(__doc__, ["silo"], "compare-refinement", extra)
    if a.doc.endswith("validation.md"):
        a.doc = os.path.join(ROOT, "doc", "adaptive.md")
    results = {}
    for key, label, opts in VARIANTS:
        if key not in a.variants:
            continue
        out = os.path.join(a.work, key)
        try:
            stdout = run(a.binary, ["-options_file", os.path.join(ROOT, "inputs", "thesis-silo-3d.opts"),
                                    "-output_dir", out, "-silo_particles_interval", "0", "-time_end",
                                    repr(a.time_end)] + opts, env, allow_failure=True)
        except RunFailed as failed:
            results[key] = (label, None, str(failed))
            print("%s: failed: %s" % (label, failed), flush=True)
            continue
        s, w, wall = silo_figures(out, stdout, *WINDOW)
        results[key] = (label, (s, w, wall, particles(stdout)), None)
        print("%s: W = %.2f t/s, wall %.0f s" % (label, w / 1000, wall), flush=True)
    ref = results.get(REFERENCE)
    w_ref = ref[1][1] if ref and ref[1] else None
    rows = ["| spacing | material particles | W, %g to %g s after opening | W / W(uniform 2.5 cm) | W / Beverloo | "
            "discharged | stop | wall time |" % WINDOW, "|---|---|---|---|---|---|---|---|"]
    for key, _, _ in VARIANTS:
        if key not in results:
            continue
        label, figures, failure = results[key]
        if failure:
            rows.append("| %s | | failed: %s | | | | | |" % (label, failure))
            continue
        s, w, wall, count = figures
        rows.append("| %s | %s | %.2f t/s | %s | %.3f | %.1f t of %.1f t | %s | %.0f s |" % (
            label, count, w / 1000, "%.3f" % (w / w_ref) if w_ref else "", w / float(s["beverloo_kg_s"]),
            float(s["discharged_mass_kg"]) / 1000, float(s["initial_mass_kg"]) / 1000,
            s.get("stop_reason", "").replace("|", "/"), wall))
    table = "\n".join(rows) + "\n"
    print(table)
    if set(a.variants) == set(keys):
        write_tables(a.doc, "compare_refinement", table)


if __name__ == "__main__":
    main()
