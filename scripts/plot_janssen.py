#!/usr/bin/env python3
"""Vertical stress of a relaxed silo against Janssen and EN 1991-4.

Reads relaxed_state.csv (written by a run with -relax), bins the material by initial height
(one layer per bin), and compares the mass-weighted mean vertical stress of each layer with
    sigma_v(z) = gamma (A/U) / (mu K) (1 - exp(-mu K z / (A/U)))
with K the measured mean ratio of wall-normal stress (material within one kernel support of the
wall) to the layer's mean vertical stress, A/U = D/4 (cylinder) or W/2 (plane-strain slot), z
the depth below the fill level. With --axisymmetric the 2D file is read as rings (x the radius,
each ring weighted by its mass, which grows with r) and compared as a cylinder. Also plotted: the hydrostatic line and the EN 1991-4 Table E.1
values for iron ore pellets (gamma = 19-22 kN/m^3, K_m = 0.52, mu_m = 0.49-0.59).

Prints the measured K and the worst deviation below one diameter of depth (down to two supports
above the floor), and writes a PNG.

  scripts/plot_janssen.py out/silo-relaxed --diameter 0.4 --fill 1.2 --mu 0.49 --spacing 0.02
"""
import argparse
import csv
import math
import os
import sys

import needs  # noqa: E402

needs.require("matplotlib")
import matplotlib

matplotlib.use("Agg")
import matplotlib.pyplot as plt


def janssen(z, gamma, au, mu, k):
    return gamma * au / (mu * k) * (1.0 - math.exp(-mu * k * z / au))


def layer_fit(run_dir, diameter, fill, mu, spacing, density=2260.0, gravity=9.81, h_ratio=1.3,
              axisymmetric=False, k_fixed=None):
    """The relaxed_state.csv of a run binned by initial height, one layer per spacing. Returns a
    dict: kind, A/U (au), gamma, layers [(depth, mean sigma_v, wall-normal over sigma_v or None,
    height)], the window compared (below one diameter of depth, two supports above the floor),
    the measured mean K over it, and the worst |sigma_v / Janssen - 1| with the measured K
    (worst) and, with k_fixed, with K fixed in advance (worst_fixed)."""
    with open(os.path.join(run_dir, "relaxed_state.csv"), newline="") as f:
        rows = list(csv.DictReader(f))
    if not rows:
        sys.exit("no particles in relaxed_state.csv")
    three_d = "z" in rows[0]
    cylinder = three_d or axisymmetric
    weighted = "mass" in rows[0]  # older files have no mass: every particle counts the same
    sv_key = "s_zz" if three_d else "s_yy"
    R = 0.5 * diameter
    support = 2.0 * h_ratio * spacing
    n = int(round(fill / spacing))
    sv = [0.0] * n
    cnt = [0.0] * n
    sh = [0.0] * n
    cnt_w = [0.0] * n
    for r in rows:
        k = min(n - 1, max(0, int(float(r["marker"]) / spacing)))
        m = float(r["mass"]) if weighted else 1.0
        sv[k] += -float(r[sv_key]) * m
        cnt[k] += m
        x = float(r["x"])
        if three_d:
            y = float(r["y"])
            rad = math.hypot(x, y)
            nx, ny = (x / rad, y / rad) if rad > 0 else (1.0, 0.0)
            sn = (nx * nx * float(r["s_xx"]) + ny * ny * float(r["s_yy"]) + 2 * nx * ny * float(r["s_xy"]))
        else:
            rad = abs(x)
            sn = float(r["s_xx"])
        if rad > R - support:
            sh[k] += -sn * m
            cnt_w[k] += m
    gamma = density * gravity
    au = diameter / 4.0 if cylinder else diameter / 2.0
    layers = []
    for k in range(n):
        if cnt[k] == 0:
            continue
        z = fill - (k + 0.5) * spacing
        layers.append((z, sv[k] / cnt[k], (sh[k] / cnt_w[k]) / (sv[k] / cnt[k]) if cnt_w[k] and sv[k] > 0 else None,
                       (k + 0.5) * spacing))
    window = [l for l in layers if l[0] >= diameter and l[3] >= 2.0 * support and l[2] is not None]
    if not window:
        sys.exit("no layers below one diameter of depth: is the fill taller than the diameter?")
    K = sum(l[2] for l in window) / len(window)

    def worst_for(k):
        return max(abs(l[1] / janssen(l[0], gamma, au, mu, k) - 1.0) for l in window)
    return {"kind": "3D cylinder" if three_d else ("axisymmetric cylinder" if cylinder else "plane-strain slot"),
            "au": au, "gamma": gamma, "layers": layers, "window": window, "K": K, "worst": worst_for(K),
            "worst_fixed": worst_for(k_fixed) if k_fixed else None}


def wall_friction(fit):
    """The effective wall friction tau_w / sigma_n of each layer of a layer_fit's window from the
    layer balance: the wall carries tau_w = (A/U)(gamma - dsigma_v/dz) against the wall-normal
    stress sigma_n = K sigma_v; Coulomb's law allows tau_w <= mu sigma_n."""
    by_z, au, gamma = sorted(fit["window"]), fit["au"], fit["gamma"]
    mus = []
    for lo_l, mid, hi_l in zip(by_z, by_z[1:], by_z[2:]):
        dsdz = (hi_l[1] - lo_l[1]) / (hi_l[0] - lo_l[0])
        mus.append(au * (gamma - dsdz) / (mid[2] * mid[1]))
    return mus


def main():
    ap = argparse.ArgumentParser(description=__doc__, formatter_class=argparse.RawDescriptionHelpFormatter)
    ap.add_argument("run_dir")
    ap.add_argument("--diameter", type=float, required=True, help="silo diameter or slot width (m)")
    ap.add_argument("--fill", type=float, required=True, help="fill height (m)")
    ap.add_argument("--mu", type=float, required=True, help="wall friction coefficient of the run")
    ap.add_argument("--spacing", type=float, required=True, help="particle spacing (m): layer thickness")
    ap.add_argument("--density", type=float, default=2260.0)
    ap.add_argument("--gravity", type=float, default=9.81)
    ap.add_argument("--h-ratio", type=float, default=1.3, help="h/dx (support = 2 h)")
    ap.add_argument("--axisymmetric", action="store_true", help="the run used -model axisymmetric")
    ap.add_argument("-o", "--output", default=None)
    a = ap.parse_args()
    f = layer_fit(a.run_dir, a.diameter, a.fill, a.mu, a.spacing, a.density, a.gravity, a.h_ratio, a.axisymmetric)
    kind, au, gamma, layers, window, K, worst = (f[k] for k in ("kind", "au", "gamma", "layers", "window", "K", "worst"))
    zmax = max(l[0] for l in layers)
    print(f"{kind}: A/U = {au:.4g} m, mu = {a.mu}, measured K = {K:.3f}")
    print(f"worst |sigma_v / Janssen - 1| below one diameter of depth: {worst:.3f}")
    mus = wall_friction(f)
    if mus:
        print(f"effective wall friction tau_w/sigma_n below one diameter: mean {sum(mus) / len(mus):.3f}, "
              f"max {max(mus):.3f} (the run's mu = {a.mu})")
    deep = max(window, key=lambda l: l[0])
    print(f"deepest layer compared, z = {deep[0]:.3f} m: SPH {deep[1]:.4g} Pa, "
          f"Janssen {janssen(deep[0], gamma, au, a.mu, K):.4g} Pa, hydrostatic {gamma * deep[0]:.4g} Pa")

    zs = [zmax * i / 200 for i in range(201)]
    fig, ax = plt.subplots(figsize=(5.5, 6.5))
    ax.plot([l[1] / 1e3 for l in layers], [l[0] for l in layers], "o", ms=3, label="SPH, relaxed (layer mean)")
    ax.plot([janssen(z, gamma, au, a.mu, K) / 1e3 for z in zs], zs, "-",
            label=f"Janssen, $\\mu$ = {a.mu}, measured K = {K:.2f}")
    ax.plot([gamma * z / 1e3 for z in zs], zs, ":", color="grey", label="hydrostatic $\\rho g z$")
    lo = [min(janssen(z, g * 1e3, au, m, 0.52) for g in (19, 22) for m in (0.49, 0.59)) / 1e3 for z in zs]
    hi = [max(janssen(z, g * 1e3, au, m, 0.52) for g in (19, 22) for m in (0.49, 0.59)) / 1e3 for z in zs]
    ax.fill_betweenx(zs, lo, hi, color="tab:orange", alpha=0.25,
                     label="EN 1991-4 pellets: $\\gamma$ 19-22 kN/m$^3$,\n$K_m$ 0.52, $\\mu_m$ 0.49-0.59")
    ax.axhline(a.diameter, color="k", lw=0.5, ls="--")
    ax.invert_yaxis()
    ax.set_xlabel("mean vertical stress $\\sigma_v$ (kPa)")
    ax.set_ylabel("depth below the fill level z (m)")
    ax.set_title(kind + f", D = {a.diameter} m")
    ax.legend(fontsize=8, loc="lower left")
    fig.tight_layout()
    out = a.output or os.path.join(a.run_dir, "janssen.png")
    fig.savefig(out, dpi=120)
    print("wrote", out)


if __name__ == "__main__":
    main()
