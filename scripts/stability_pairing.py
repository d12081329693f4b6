#!/usr/bin/env python3
"""Pairing instability (doc/stability.md, section 4): reruns the Bui column collapse (dx 5 mm,
to rest at t = 1 s) with the cubic spline and Wendland C2 at h = 2 dx and h = 1.3 dx, draws the
nearest-neighbour distances (doc/figures/pairing.png, scripts/plot_pairing.py) and writes their
table, and reruns the ctest test PairingInstability.CubicAtLargeHPairsWendlandDoesNot (the
collapse to t = 0.6 s) and writes the shares it measures. Both tables go into doc/stability.md
between <!-- stability_pairing:begin/end --> and <!-- stability_pairing_ctest:begin/end -->, so
the figures quoted there are always this build's.

  python3 scripts/stability_pairing.py [--binary build/gransph] [--tests build/tests]

About a minute on 2 cores.
"""
import argparse
import os
import re
import subprocess
import sys

sys.path.insert(0, os.path.dirname(os.path.abspath(__file__)))
import needs  # noqa: E402

needs.require("numpy")
import numpy as np  # noqa: E402

from compare_laws import ROOT, mpi_env, write_tables  # noqa: E402
from run_output import final_material, nearest_neighbour_distances  # noqa: E402

CASES = [("cubic", "2.0", "cubic, h = 2 dx"), ("wendland_c2", "2.0", "Wendland C2, h = 2 dx"),
         ("cubic", "1.3", "cubic, h = 1.3 dx"), ("wendland_c2", "1.3", "Wendland C2, h = 1.3 dx")]
DX = 0.005


def main():
    ap = argparse.ArgumentParser(description=__doc__, formatter_class=argparse.RawDescriptionHelpFormatter)
    ap.add_argument("--binary", default=os.path.join(ROOT, "build", "gransph"))
    ap.add_argument("--tests", default=os.path.join(ROOT, "build", "tests"))
    ap.add_argument("--work", default=os.path.join(ROOT, "out", "stability-pairing"))
    ap.add_argument("--doc", default=os.path.join(ROOT, "doc", "stability.md"))
    a = ap.parse_args()
    env = mpi_env()
    rows = ["| kernel | min NN / dx | 1st percentile | share closer than 0.5 dx |", "|---|---|---|---|"]
    runs = []
    for kernel, ratio, label in CASES:
        out = os.path.join(a.work, "pair-%s-%s" % (kernel, ratio))
        subprocess.run([a.binary, "-options_file", os.path.join(ROOT, "inputs", "column-bui2008.opts"),
                        "-particle_spacing", str(DX), "-kernel_type", kernel, "-kernel_h_ratio", ratio,
                        "-time_end", "1.0", "-output_dir", out], env=env, check=True, stdout=subprocess.DEVNULL)
        material, up = final_material(out)
        cols = ["x", "y", "z"] if up == "z" else ["x", "y"]
        x = np.array([[float(r[c]) for c in cols] for r in material])
        nn = nearest_neighbour_distances(x, 2.0 * DX) / DX
        rows.append("| %s | %.3f | %.3f | %.1f%% |" % (label, nn.min(), np.percentile(nn, 1), (nn < 0.5).mean() * 100))
        runs.append("%s:%s" % (out, label))
        print(rows[-1], flush=True)
    py = "/usr/bin/python3" if os.path.exists("/usr/bin/python3") else sys.executable
    subprocess.run([py, os.path.join(ROOT, "scripts", "plot_pairing.py")] + runs +
                   ["--dx", str(DX), "--out", os.path.join(ROOT, "doc", "figures", "pairing.png")],
                   check=False, stdout=subprocess.DEVNULL)
    log = subprocess.run([os.path.join(a.tests, "test_stability"),
                          "--gtest_filter=PairingInstability.CubicAtLargeHPairsWendlandDoesNot"],
                         env=env, capture_output=True, text=True)
    shares = re.search(r"cubic h = 2 dx ([0-9.]+)%, Wendland C2 h = 2 dx ([0-9.]+)%, "
                       r"Wendland C2 h = 1.3 dx ([0-9.]+)%", log.stdout)
    if not shares:
        sys.exit("the ctest test printed no shares:\n" + log.stdout[-2000:])
    ctest = ["| kernel (collapse to t = 0.6 s) | share closer than 0.5 dx | test |", "|---|---|---|",
             "| cubic, h = 2 dx | %s%% | more than twice Wendland's at h = 2 dx |" % shares.group(1),
             "| Wendland C2, h = 2 dx | %s%% | |" % shares.group(2),
             "| Wendland C2, h = 1.3 dx (the default) | %s%% | below 1%% |" % shares.group(3)]
    table, table_ctest = "\n".join(rows) + "\n", "\n".join(ctest) + "\n"
    print(table + "\n" + table_ctest + ("test passed" if log.returncode == 0 else "TEST FAILED"))
    write_tables(a.doc, "stability_pairing", table)
    write_tables(a.doc, "stability_pairing_ctest", table_ctest)


if __name__ == "__main__":
    main()
