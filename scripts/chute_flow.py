#!/usr/bin/env python3
"""The chute's steady flows against their closed forms: a layer 5 cm deep on a rough plane at 25
degrees, periodic along the slope, with mu(I) (inputs/chute-bagnold.opts: glass beads, d = 5 mm;
the Bagnold profile of GDR MiDi 2004 and Jop, Forterre & Pouliquen 2006) at three spacings and at
the middle one without artificial viscosity, and with the viscoplastic Drucker-Prager law
(inputs/chute-perzyna.opts: Perzyna, N = 1; a parabolic profile) at three spacings. Each run for
5 s on 2 ranks. Reports the mean and surface velocity, the bottom row's velocity over the
profile's there, the stress ratio sqrt(J2)/p in the interior against tan(theta) (which the
momentum balance of any steady flow requires), and how much the mean velocity changed over the
last second. The closed forms are evaluated here, independently of the code's. Writes the table
into doc/chute.md between <!-- chute_flow:begin --> and <!-- chute_flow:end --> and the profiles
into doc/figures/chute-flow.png.

  python3 scripts/chute_flow.py            # about 4 minutes on 2 cores
"""
import math
import os
import sys

sys.path.insert(0, os.path.dirname(__file__))
from compare_laws import ROOT, compare_arguments, done_figures, finish_table, run  # noqa: E402
from plot_chute import profile  # noqa: E402
import run_output  # noqa: E402

H, THETA, RHO, G_ACC = 0.05, math.radians(25.0), 1470.0, 9.81
# mu(I): glass beads (Jop et al. 2006), d = 5 mm
MU_S, MU_2, I0, D, RHO_S = 0.38, 0.64, 0.279, 0.005, 2450.0
# Perzyna: c1, fluidity (1/s), N = 1, shear modulus (Pa)
C1, FLUIDITY, SHEAR_MODULUS = 0.6582, 2e4, 2e5


def bagnold(z):
    """mu(I): tan(theta) = mu(I) fixes I; shear rate I sqrt(p/rho_s)/d with p = rho g cos(theta) (h - z)."""
    t = math.tan(THETA)
    inertial = I0 * (t - MU_S) / (MU_2 - t)
    c = 2.0 / 3.0 * inertial / D * math.sqrt(RHO * G_ACC * math.cos(THETA) / RHO_S)
    return c * (H ** 1.5 - max(H - z, 0.0) ** 1.5)


def perzyna(z):
    """Perzyna, N = 1, no cohesion: overstress (sqrt(3) tau - c1 p)/G, shear rate sqrt(3) gamma times it."""
    a = RHO * G_ACC * (math.sqrt(3.0) * math.sin(THETA) - C1 * math.cos(THETA))
    rate_per_depth = math.sqrt(3.0) * FLUIDITY * a / SHEAR_MODULUS  # shear rate / (h - z)
    return rate_per_depth * (H * z - 0.5 * z * z)


LAWS = {"mu(I)": ("chute-bagnold.opts", bagnold), "Perzyna": ("chute-perzyna.opts", perzyna)}
# name: law, spacing (m), extra options
CASES = {
    "muI-h10": ("mu(I)", 0.005, []),
    "muI-h20": ("mu(I)", 0.0025, []),
    "muI-h40": ("mu(I)", 0.00125, []),
    "muI-h20-alpha0": ("mu(I)", 0.0025, ["-viscosity_alpha", "0"]),
    "perzyna-h10": ("Perzyna", 0.005, []),
    "perzyna-h20": ("Perzyna", 0.0025, []),
    "perzyna-h40": ("Perzyna", 0.00125, []),
}


def mean_of(law):
    """The depth average of the closed-form profile (Simpson's rule, 200 intervals)."""
    f, n = LAWS[law][1], 200
    w = [1 if k in (0, n) else 4 if k % 2 else 2 for k in range(n + 1)]
    return sum(wk * f(H * k / n) for k, wk in enumerate(w)) / (3.0 * n)


def mean_velocity_series(out):
    """(time, mass-weighted mean velocity down the slope) from series.csv."""
    rows = run_output.read_rows(out, "series.csv")
    return [(float(r["time"]), float(r["momentum_x"]) / float(r["mass"])) for r in rows]


def main():
    a, env, _ = compare_arguments(__doc__, list(CASES), "chute-flow", doc_name="chute.md")
    rows = ["| law | spacing | h/dx | α | mean velocity | closed form | error | top row (closed form) | "
            "bottom row: u / closed form | √J2/p, interior (tan θ = %.4f) | change over the last second | steps | "
            "wall time |" % math.tan(THETA), "|---|---|---|---|---|---|---|---|---|---|---|---|---|"]
    curves = []
    for name in a.cases:
        law, dx, extra = CASES[name]
        opts, exact = LAWS[law]
        out = os.path.join(a.work, name)
        stdout = run(a.binary, ["-options_file", os.path.join(ROOT, "inputs", opts), "-particle_spacing", repr(dx),
                                "-output_dir", out, "-output_progress_every", "100000000"] + extra, env)
        _, steps, wall = done_figures(stdout)
        u = float(run_output.summary(out)["mean_velocity_m_s"])
        at4 = min(mean_velocity_series(out), key=lambda r: abs(r[0] - 4.0))[1]
        prof = profile(out, dx)
        interior = [m for z, _, m in prof if 0.2 * H < z < 0.8 * H]
        alpha = "0" if "-viscosity_alpha" in extra else "0.1"
        mean = mean_of(law)
        rows.append("| %s | %g mm | %.0f | %s | %.4f m/s | %.4f m/s | %+.1f%% | %.3f m/s (%.3f) | %.2f | %.4f | "
                    "%+.2f%% | %d | %.0f s |" % (
                        law, dx * 1000, H / dx, alpha, u, mean, 100.0 * (u / mean - 1.0), prof[-1][1],
                        exact(prof[-1][0]), prof[0][1] / exact(prof[0][0]), sum(interior) / len(interior),
                        100.0 * (u / at4 - 1.0), steps, wall))
        print(rows[-1], flush=True)
        curves.append((law, dx, alpha, prof))
    if finish_table(a, CASES, "chute_flow", rows):
        plot(curves)


def plot(curves):
    try:
        import matplotlib
        matplotlib.use("Agg")
        import matplotlib.pyplot as plt
    except ModuleNotFoundError:
        sys.exit("the figure needs matplotlib: apt-get install python3-matplotlib")
    fig, axes = plt.subplots(1, 2, figsize=(10, 4.5), sharey=True)
    zs = [H * k / 200.0 for k in range(201)]
    for ax, law in zip(axes, LAWS):
        ax.plot([LAWS[law][1](z) for z in zs], [z / H for z in zs], "k-", lw=2, label="closed form")
        for name, dx, alpha, prof in (c for c in curves if c[0] == law):
            ax.plot([u for _, u, _ in prof], [z / H for z, _, _ in prof], "o-" if alpha != "0" else "s--", ms=3,
                    label="h/dx = %.0f, α = %s" % (H / dx, alpha))
        ax.set_xlabel("velocity down the slope (m/s)")
        ax.set_title("%s layer at 25°, 5 s after release" % law)
        ax.legend(fontsize=8)
        ax.grid(alpha=0.3)
    axes[0].set_ylabel("z / h")
    path = os.path.join(ROOT, "doc", "figures", "chute-flow.png")
    fig.tight_layout()
    fig.savefig(path, dpi=120)
    print("wrote", os.path.relpath(path, ROOT))


if __name__ == "__main__":
    main()
