"""Read a run's ParaView snapshots (HDF5, one file per output time) with h5py.

    from snapshots import read_snapshots, nearest_neighbour_distances
    for snap in read_snapshots("out/rings"): print(snap["time"], snap["position"].shape)
"""
import glob
import os

import h5py
import numpy as np


def read_snapshots(run_dir):
    """Every snapshot of a run in time order: dicts of numpy arrays plus 'time' and 'step'."""
    files = sorted(glob.glob(os.path.join(run_dir, "snapshots", "snap_*.h5")))
    if not files:
        raise SystemExit(f"{run_dir}: no snapshots (run with -snapshot_every_time)")
    out = []
    for name in files:
        with h5py.File(name, "r") as f:
            snap = {key: f[key][()] for key in f.keys()}
            snap["time"] = float(f.attrs["time"])
            snap["step"] = int(f.attrs["step"])
            snap["dim"] = int(f.attrs["dim"])
        snap["position"] = snap["position"][:, : snap["dim"]]
        out.append(snap)
    return out


def nearest_neighbour_distances(x, cell):
    """Distance from each point (rows of x) to its nearest other point, by binning points into
    cells of size `cell` (the answer is exact for distances up to `cell`; farther ones are inf)."""
    keys = np.floor(x / cell).astype(np.int64)
    order = np.lexsort(keys.T[::-1])
    x, keys = x[order], keys[order]
    cells = {}
    for i, k in enumerate(map(tuple, keys)):
        cells.setdefault(k, []).append(i)
    cells = {k: np.array(v) for k, v in cells.items()}
    best = np.full(len(x), np.inf)
    dim = x.shape[1]
    offsets = np.array(np.meshgrid(*[[-1, 0, 1]] * dim, indexing="ij")).reshape(dim, -1).T
    for k, members in cells.items():
        near = [cells.get(tuple(np.add(k, o))) for o in offsets]
        near = np.concatenate([n for n in near if n is not None])
        d2 = ((x[members, None, :] - x[None, near, :]) ** 2).sum(axis=2)
        d2[members[:, None] == near[None, :]] = np.inf
        best[members] = np.sqrt(d2.min(axis=1))
    result = np.empty_like(best)
    result[order] = best
    return result
