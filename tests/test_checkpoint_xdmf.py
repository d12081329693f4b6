#!/usr/bin/env python3
"""Snapshots for ParaView: run short 2D and 3D columns with snapshots (and a restart), then check
that every .xmf is well-formed XDMF 3 whose HDF5 datasets exist with the declared sizes and types.

usage: test_checkpoint_xdmf.py GRANSPH_EXE SOURCE_DIR
"""
import os
import subprocess
import sys
import tempfile
import xml.etree.ElementTree as ET

import h5py

exe, src = sys.argv[1], sys.argv[2]
failures = []


def check(cond, what):
    if not cond:
        failures.append(what)
        print("FAIL", what)


def run(args, ranks=2):
    cmd = ["mpiexec", "-n", str(ranks), "--oversubscribe", exe] + args
    r = subprocess.run(cmd, capture_output=True, text=True)
    if r.returncode != 0:
        print(r.stdout[-2000:], r.stderr[-2000:])
        raise SystemExit("FAIL: " + " ".join(cmd))
    return r.stdout


NUMBER_TYPES = {("Float", 8): ("f", 8), ("Float", 4): ("f", 4), ("Int", 4): ("i", 4), ("Int", 8): ("i", 8),
                ("UChar", 1): ("u", 1), ("UInt", 4): ("u", 4)}


def check_grid(grid, base, name):
    """A Uniform particle grid: Polyvertex topology, XYZ geometry, node attributes of N values."""
    check(grid.get("GridType") == "Uniform", f"{name}: grid type")
    topo = grid.find("Topology")
    check(topo is not None and topo.get("TopologyType") == "Polyvertex", f"{name}: Polyvertex topology")
    n = int(topo.get("NumberOfElements"))
    check(grid.find("Time") is not None, f"{name}: Time element")
    geom = grid.find("Geometry")
    check(geom is not None and geom.get("GeometryType") == "XYZ", f"{name}: XYZ geometry")
    items = [("position", geom.find("DataItem"))]
    for attr in grid.findall("Attribute"):
        check(attr.get("Center") == "Node", f"{name}: {attr.get('Name')} centred on nodes")
        items.append((attr.get("Name"), attr.find("DataItem")))
    names = [a for a, _ in items]
    for needed in ["position", "velocity", "pressure", "von_mises", "density", "plastic_strain", "marker", "rank"]:
        check(needed in names, f"{name}: has {needed}")
    for label, item in items:
        dims = [int(d) for d in item.get("Dimensions").split()]
        check(dims[0] == n, f"{name}: {label} has {dims[0]} rows, topology {n}")
        check(item.get("Format") == "HDF", f"{name}: {label} format HDF")
        file_part, _, path = item.text.strip().partition(":")
        h5file = os.path.join(base, file_part)
        check(os.path.isfile(h5file), f"{name}: {label} file {h5file} exists")
        if not os.path.isfile(h5file):
            continue
        with h5py.File(h5file, "r") as f:
            check(path in f, f"{name}: dataset {path} in {h5file}")
            if path not in f:
                continue
            ds = f[path]
            check(list(ds.shape) == dims, f"{name}: {label} shape {ds.shape} vs Dimensions {dims}")
            kind = NUMBER_TYPES.get((item.get("NumberType"), int(item.get("Precision"))))
            check(kind == (ds.dtype.kind, ds.dtype.itemsize),
                  f"{name}: {label} type {ds.dtype} vs {item.get('NumberType')}/{item.get('Precision')}")
    return n, float(grid.find("Time").get("Value"))


def check_xmf(path):
    root = ET.parse(path).getroot()  # raises on malformed XML
    check(root.tag == "Xdmf" and root.get("Version") == "3.0", f"{path}: Xdmf 3.0 root")
    domain = root.find("Domain")
    check(domain is not None, f"{path}: Domain")
    top = domain.find("Grid")
    base = os.path.dirname(path)
    if top.get("GridType") == "Collection":
        check(top.get("CollectionType") == "Temporal", f"{path}: temporal collection")
        times = [check_grid(g, base, f"{path}[{i}]")[1] for i, g in enumerate(top.findall("Grid"))]
        check(times == sorted(times) and len(set(times)) == len(times), f"{path}: times increase: {times}")
        return times
    return [check_grid(top, base, path)[1]]


with tempfile.TemporaryDirectory() as work:
    # 2D column on 2 ranks, snapshots every 1 ms; then the first half again and a restart.
    common = ["-options_file", os.path.join(src, "inputs/column-bui2008.opts"), "-particle_spacing", "0.005",
              "-snapshot_every_time", "0.001", "-output_progress_every", "1000"]
    out2 = os.path.join(work, "2d")
    run(common + ["-time_max_steps", "40", "-output_dir", out2])
    times = check_xmf(os.path.join(out2, "snapshots.xmf"))
    snaps = sorted(f for f in os.listdir(os.path.join(out2, "snapshots")) if f.endswith(".xmf"))
    check(len(times) == len(snaps) and len(times) >= 4, f"2D: {len(times)} grids, {len(snaps)} snapshot files")
    for s in snaps:
        check_xmf(os.path.join(out2, "snapshots", s))
    with h5py.File(os.path.join(out2, "snapshots", snaps[0].replace(".xmf", ".h5")), "r") as f:
        check(set(f["rank"][:]) == {0, 1}, "2D: rank field shows both ranks")
        check(abs(f["position"][:, 2]).max() == 0.0, "2D: z = 0 in plane strain")

    out_r = os.path.join(work, "restart")
    run(common + ["-time_max_steps", "20", "-checkpoint_every_steps", "20", "-output_dir", out_r])
    run(common + ["-time_max_steps", "40", "-output_dir", out_r, "-restart", "latest"], ranks=1)
    times_r = check_xmf(os.path.join(out_r, "snapshots.xmf"))
    # The same snapshots as the straight run, plus the one the first job wrote when it ended.
    check(set(times) <= set(times_r) and len(times_r) == len(times) + 1,
          f"restart: snapshot times {times_r} vs straight {times}")

    # 3D column on 2 ranks.
    out3 = os.path.join(work, "3d")
    run(["-options_file", os.path.join(src, "inputs/column-pellets-3d.opts"), "-particle_spacing", "0.02",
         "-snapshot_every_time", "0.002", "-time_max_steps", "10", "-output_dir", out3])
    check(len(check_xmf(os.path.join(out3, "snapshots.xmf"))) >= 2, "3D: at least two snapshots")

print("FAIL" if failures else "ok", f"({len(failures)} failures)")
sys.exit(1 if failures else 0)
