#!/usr/bin/env python3
"""The mu(I) layer on a rough inclined plane (inputs/chute-bagnold.opts: glass beads, d = 5 mm,
5 cm deep at 25 degrees, periodic along the slope) at three spacings, and at the middle one without
artificial viscosity, each run for 5 s on 2 ranks, against the closed-form steady flow (the
Bagnold profile of Jop, Forterre & Pouliquen 2006; GDR MiDi 2004): mean and surface velocity, the
bottom row's velocity against the profile's there, the stress ratio sqrt(J2)/p in the interior
against tan(theta), and how steady the last second was. Writes the table into doc/chute.md between
<!-- chute_bagnold:begin --> and <!-- chute_bagnold:end --> and the profiles into
doc/figures/chute-bagnold.png.

  python3 scripts/chute_bagnold.py            # about 4 minutes on 2 cores
"""
import math
import os
import sys

sys.path.insert(0, os.path.dirname(__file__))
from compare_laws import ROOT, compare_arguments, done_figures, finish_table, run  # noqa: E402
from plot_chute import profile  # noqa: E402
import run_output  # noqa: E402

# name: spacing (m), extra options
CASES = {
    "h10": (0.005, []),
    "h20": (0.0025, []),
    "h40": (0.00125, []),
    "h20-alpha0": (0.0025, ["-viscosity_alpha", "0"]),
}
H, THETA = 0.05, math.radians(25.0)
MU_S, MU_2, I0, D, RHO_S, RHO = 0.38, 0.64, 0.279, 0.005, 2450.0, 1470.0


def bagnold(z):
    """The closed-form steady velocity at height z (an independent evaluation of the formula)."""
    t = math.tan(THETA)
    inertial = I0 * (t - MU_S) / (MU_2 - t)
    c = 2.0 / 3.0 * inertial / D * math.sqrt(RHO * 9.81 * math.cos(THETA) / RHO_S)
    return c * (H ** 1.5 - max(H - z, 0.0) ** 1.5)


def mean_velocity_series(out):
    """(time, mass-weighted mean velocity down the slope) from series.csv."""
    rows = run_output.read_rows(out, "series.csv")
    return [(float(r["time"]), float(r["momentum_x"]) / float(r["mass"])) for r in rows]


def main():
    a, env, py = compare_arguments(__doc__, list(CASES), "chute-bagnold")
    a.doc = os.path.join(ROOT, "doc", "chute.md") if a.doc.endswith("validation.md") else a.doc
    mean_exact = 0.6 * bagnold(H)
    rows = ["| spacing | h/dx | alpha | mean velocity | Bagnold | error | surface | bottom row: u / Bagnold's | "
            "sqrt(J2)/p (interior) | change over the last second | steps | wall time |",
            "|---|---|---|---|---|---|---|---|---|---|---|---|"]
    curves = []
    for name in a.cases:
        dx, extra = CASES[name]
        out = os.path.join(a.work, name)
        stdout = run(a.binary, ["-options_file", os.path.join(ROOT, "inputs", "chute-bagnold.opts"),
                                "-particle_spacing", repr(dx), "-output_dir", out,
                                "-output_progress_every", "100000000"] + extra, env)
        _, steps, wall = done_figures(stdout)
        summary = run_output.summary(out)
        u = float(summary["mean_velocity_m_s"])
        series = mean_velocity_series(out)
        at4 = min(series, key=lambda r: abs(r[0] - 4.0))[1]
        prof = profile(out, dx)
        interior = [m for z, _, m in prof if 0.2 * H < z < 0.8 * H]
        ratio = sum(interior) / len(interior)
        bottom = prof[0]
        alpha = "0" if "-viscosity_alpha" in extra else "0.1"
        rows.append("| %g mm | %.0f | %s | %.4f m/s | %.4f m/s | %+.1f%% | %.3f m/s (Bagnold %.3f) | %.2f | %.4f "
                    "(tan θ = %.4f) | %+.2f%% | %d | %.0f s |" % (
                        dx * 1000, H / dx, alpha, u, mean_exact, 100.0 * (u / mean_exact - 1.0), prof[-1][1],
                        bagnold(prof[-1][0]), bottom[1] / bagnold(bottom[0]), ratio, math.tan(THETA),
                        100.0 * (u / at4 - 1.0), steps, wall))
        print(rows[-1], flush=True)
        curves.append((name, dx, alpha, prof))
    if finish_table(a, CASES, "chute_bagnold", rows):
        plot(curves)


def plot(curves):
    try:
        import matplotlib
        matplotlib.use("Agg")
        import matplotlib.pyplot as plt
    except ModuleNotFoundError:
        sys.exit("the figure needs matplotlib: apt-get install python3-matplotlib")
    fig, ax = plt.subplots(figsize=(5.5, 4.5))
    zs = [H * k / 200.0 for k in range(201)]
    ax.plot([bagnold(z) for z in zs], [z / H for z in zs], "k-", lw=2, label="Bagnold (closed form)")
    for name, dx, alpha, prof in curves:
        ax.plot([u for _, u, _ in prof], [z / H for z, _, _ in prof], "o-" if alpha != "0" else "s--", ms=3,
                label="h/dx = %.0f, α = %s" % (H / dx, alpha))
    ax.set_xlabel("velocity down the slope (m/s)")
    ax.set_ylabel("z / h")
    ax.set_title("μ(I) layer at 25°, 5 s after release")
    ax.legend(fontsize=8)
    ax.grid(alpha=0.3)
    path = os.path.join(ROOT, "doc", "figures", "chute-bagnold.png")
    fig.tight_layout()
    fig.savefig(path, dpi=120)
    print("wrote", os.path.relpath(path, ROOT))


if __name__ == "__main__":
    main()
