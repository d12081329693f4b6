#!/usr/bin/env python3
"""Whether refinement zones change W alike in the 3D quarter and in the axisymmetric model: the
thesis silo (inputs/thesis-silo-3d.opts) from its geostatic state (-relax false -scene_geostatic,
as the Edinburgh inputs start), W from 2 to 6 s after opening, in each model

- at a uniform 7.5 cm, and
- at 15 cm in the bulk with one zone of 7.5 cm within one outlet width (1.8 m), multi-rate,

each against the same model's uniform 7.5 cm run. The axisymmetric outlet is a few rings wide, so
its W wanders from run to run: each axisymmetric variant runs as an ensemble of spacings a few
tenths of a percent apart (the same physics, other round-off and lattice phase), which gives the
spread a single run carries; the axisymmetric bed at uniform 5 cm says how far 7.5 cm is from
convergence. The quarter runs once per variant (its outlet holds hundreds of particles). Each
variant runs twice: with the inputs' continuity density, and with the density by normalised
summation (-density_method normalised_summation), which follows where the particles are: with
continuity density the axisymmetric rings crowd onto the axis (doc/silo.md, "Where the
axisymmetric W comes from"). The table gives each variant's packing of the core over the
outlet at the end too: sum(m/rho) over its volume (run_output.packing), 1 where the particles
tile it.

Runs on 2 ranks, prints the table and writes it into doc/silo.md between
<!-- zones_by_model:begin --> and <!-- zones_by_model:end -->. About 70 minutes on 2 idle cores,
most of it the four quarter runs; --reuse reads the runs already in --work that got to the end
with the same options (a cut-off study goes on where it stopped).

  python3 scripts/zones_by_model.py [--variants KEY ...] [--reuse]
"""
import os
import statistics
import sys

sys.path.insert(0, os.path.dirname(__file__))
from compare_laws import ROOT, compare_arguments, finish_table, run_unless_reused, variant_arguments  # noqa: E402
import run_output  # noqa: E402

WINDOW = (2.0, 6.0)  # s after opening; the thesis silo is about half empty by then
CORE = (0.0, 0.9, 0.2, 2.0)  # (r0, r1, z0, z1), m: the core over the 1.8 m outlet, for run_output.packing
TIME_END = 6.7
BASE = ["-relax", "false", "-scene_geostatic", "-silo_particles_interval", "0", "-output_progress_every", "100000"]
ZONE = ["-refine_radii_outlet", "1", "-time_multirate"]
SUMMED = ["-density_method", "normalised_summation"]
# key: (model, label, bulk spacings of the members, extra options, the key it is compared with)
VARIANTS = {
    "axi-uniform-7.5": ("axisymmetric", "uniform 7.5 cm", [0.0745, 0.075, 0.0755, 0.076], [], "axi-uniform-7.5"),
    "axi-zone": ("axisymmetric", "15 cm, 7.5 cm within 1 outlet width", [0.149, 0.15, 0.151, 0.152], ZONE,
                 "axi-uniform-7.5"),
    "axi-uniform-5": ("axisymmetric", "uniform 5 cm", [0.0497, 0.05, 0.0503], [], "axi-uniform-7.5"),
    "quarter-uniform-7.5": ("quarter", "uniform 7.5 cm", [0.075], [], "quarter-uniform-7.5"),
    "quarter-zone": ("quarter", "15 cm, 7.5 cm within 1 outlet width", [0.15], ZONE, "quarter-uniform-7.5"),
    # the same with the density by normalised summation, which follows where the particles are
    "axi-uniform-7.5-summed": ("axisymmetric", "uniform 7.5 cm, summation density", [0.0745, 0.075, 0.0755, 0.076],
                               SUMMED, "axi-uniform-7.5-summed"),
    "axi-zone-summed": ("axisymmetric", "15 cm, 7.5 cm within 1 outlet width, summation density",
                        [0.149, 0.15, 0.151, 0.152], ZONE + SUMMED, "axi-uniform-7.5-summed"),
    "quarter-uniform-7.5-summed": ("quarter", "uniform 7.5 cm, summation density", [0.075], SUMMED,
                                   "quarter-uniform-7.5-summed"),
    "quarter-zone-summed": ("quarter", "15 cm, 7.5 cm within 1 outlet width, summation density", [0.15],
                            ZONE + SUMMED, "quarter-uniform-7.5-summed"),
}


def main():
    a, env, _ = compare_arguments(__doc__, ["thesis"], "zones-by-model", variant_arguments(VARIANTS),
                                  doc_name="silo.md")
    results = {}
    for key in a.variants:
        model, label, spacings, opts, _ = VARIANTS[key]
        members = []
        for dx in spacings:
            out = os.path.join(a.work, "%s-%g" % (key, dx))
            args = ["-options_file", os.path.join(ROOT, "inputs", "thesis-silo-3d.opts"), "-model", model,
                    "-particle_spacing", repr(dx), "-time_end", repr(TIME_END), "-output_dir", out] + BASE + opts
            run_unless_reused(a, env, out, args, TIME_END)
            s = run_output.summary(out)
            w, wall = run_output.discharge_rate(out, *WINDOW), float(s["wall_seconds"])
            core = run_output.packing(os.path.join(out, "particles_final.csv"), [CORE],
                                      0.25 if model == "quarter" else 1.0)[0]
            members.append((dx, w, wall, core))
            print("%s %s dx %g: W = %.4g kg/s, wall %.0f s" % (model, label, dx, w, wall), flush=True)
        results[key] = (members, float(s["beverloo_kg_s"]))

    def mean(key):
        return statistics.mean(w for _, w, _, _ in results[key][0])

    rows = ["| model | spacing | runs (bulk spacing, cm) | W, %g to %g s after opening, each run (t/s) | mean | "
            "spread (max - min) / mean | W / W(same model, uniform 7.5 cm) | W / Beverloo | the core's packing at "
            "the end (sum m/rho over r < %g m, z %g-%g m) | wall time per run |"
            % (WINDOW + (CORE[1], CORE[2], CORE[3])), "|---|---|---|---|---|---|---|---|---|---|"]
    for key in a.variants:
        model, label, _, _, ref = VARIANTS[key]
        members, beverloo = results[key]
        ws = [w for _, w, _, _ in members]
        rows.append("| %s | %s | %s | %s | %.2f | %s | %s | %.3f | %.3f | %.0f s |" % (
            model, label, ", ".join("%g" % (100 * dx) for dx, _, _, _ in members),
            ", ".join("%.2f" % (w / 1e3) for w in ws), mean(key) / 1e3,
            "%.1f%%" % (100 * (max(ws) - min(ws)) / mean(key)) if len(ws) > 1 else "(one run)",
            "%.3f" % (mean(key) / mean(ref)) if ref in results else "", mean(key) / beverloo,
            statistics.mean(core for _, _, _, core in members),
            statistics.mean(wall for _, _, wall, _ in members)))
    finish_table(a, VARIANTS, "zones_by_model", rows, a.variants)


if __name__ == "__main__":
    main()
