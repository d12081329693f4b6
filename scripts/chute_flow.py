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

The stability cases (stab-*) run the mu(I) chute for 10 s without hourglass control, and with the
other remedies tried, and report how long each ran and its mean velocity: the table between
<!-- chute_stability:begin --> and <!-- chute_stability:end -->.

  python3 scripts/chute_flow.py            # about 7 minutes on 2 cores
"""
import argparse
import math
import os
import re
import sys

sys.path.insert(0, os.path.dirname(__file__))
from compare_laws import ROOT, RunFailed, compare_arguments, done_figures, finish_table, run  # noqa: E402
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
# Stability, mu(I) for 10 s: name: spacing (m), what the variant is, its options
NO_HOURGLASS = ["-viscosity_hourglass", "0", "-time_end", "10"]
STABILITY = {
    "stab-h20": (0.0025, "α = 0.1", NO_HOURGLASS),
    "stab-h20-alpha0": (0.0025, "α = 0", NO_HOURGLASS + ["-viscosity_alpha", "0"]),
    "stab-h40": (0.00125, "α = 0.1", NO_HOURGLASS),
    "stab-h20-soft": (0.0025, "α = 0.1, G = 50 kPa", NO_HOURGLASS + ["-material_shear_modulus", "5e4"]),
    "stab-h20-filter": (0.0025, "α = 0.1, `-stress_filter_every 20`", NO_HOURGLASS + ["-stress_filter_every", "20"]),
    "stab-h20-summation": (0.0025, "α = 0.1, `-density_method summation`",
                           NO_HOURGLASS + ["-density_method", "summation"]),
    "stab-h20-hourglass": (0.0025, "α = 0.1, `-viscosity_hourglass 0.2` (the input's)", ["-time_end", "10"]),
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
    a, env, _ = compare_arguments(__doc__, list(CASES) + list(STABILITY), "chute-flow", doc_name="chute.md")
    flow_cases = [c for c in a.cases if c in CASES]
    if flow_cases:
        flow_table(argparse.Namespace(cases=flow_cases, doc=a.doc, binary=a.binary, work=a.work), env)
    stability_cases = [c for c in a.cases if c in STABILITY]
    if stability_cases:
        stability_table(argparse.Namespace(cases=stability_cases, doc=a.doc, binary=a.binary, work=a.work), env)


def flow_table(a, env):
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
        at4 = velocity_at(mean_velocity_series(out), 4.0)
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


def velocity_at(series, t):
    """The mean velocity of the series row nearest time t."""
    return min(series, key=lambda r: abs(r[0] - t))[1]


def stability_table(a, env):
    mean = mean_of("mu(I)")
    rows = ["| h/dx | variant | ran to | mean velocity at 4 s | at the end | lowest material at the end |",
            "|---|---|---|---|---|---|"]
    for name in a.cases:
        dx, variant, extra = STABILITY[name]
        out = os.path.join(a.work, name)
        args = ["-options_file", os.path.join(ROOT, "inputs", "chute-bagnold.opts"), "-particle_spacing", repr(dx),
                "-output_dir", out, "-output_progress_every", "100000000"] + extra
        try:
            run(a.binary, args, env, allow_failure=True)
            failure = None
        except RunFailed as e:
            failure = str(e)
        series = mean_velocity_series(out) if os.path.exists(os.path.join(out, "series.csv")) else []
        if failure:
            t = float(re.search(r"t = ([0-9.]+) s", failure).group(1))
            depth = re.search(r"at \([-0-9.e]+, ([-0-9.e]+)", failure)
            what = "stopped: a particle %s" % ("left the domain %.1f cm below the floor" % (-100.0 * float(depth.group(1)))
                                               if depth and "left the domain" in failure else failure)
            ran, end = "%.1f s" % t, "%.4f m/s at %.1f s" % (series[-1][1], series[-1][0]) if series else "–"
        else:
            material, up = run_output.final_material(out)
            lowest = min(float(r[up]) for r in material)
            what = "%.2f mm above the floor (the first row starts at %.2f mm)" % (1000.0 * lowest, 500.0 * dx)
            ran, end = "10 s", "%.4f m/s (%+.1f%% of Bagnold)" % (series[-1][1], 100.0 * (series[-1][1] / mean - 1.0))
        at4 = "%.4f m/s" % velocity_at(series, 4.0) if series and series[-1][0] >= 4.0 else "–"
        rows.append("| %.0f | %s | %s | %s | %s | %s |" % (H / dx, variant, ran, at4, end, what))
        print(rows[-1], flush=True)
    finish_table(a, STABILITY, "chute_stability", rows)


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
