"""ParaView opens a snapshot series as users do (snapshots.xmf with the XDMF3 reader that
doc/checkpoints.md recommends) and finds one vertex cell per particle and the arrays with their
ranges: a series that loads points but no cells renders blank and cannot pass.

  pvpython tests/test_snapshot_paraview.py RUN_DIR

RUN_DIR: a run with -snapshot_every_time (tests/snapshot_paraview.sh makes one: a short Bui
column on 2 ranks). Exits 77 (skipped) without ParaView."""
import os
import sys

try:
    from paraview import simple as pv
except ImportError:
    print("no ParaView python here: skipped")
    sys.exit(77)

out = sys.argv[1]
failures = []


def check(cond, what):
    print(("ok   " if cond else "FAIL ") + what)
    if not cond:
        failures.append(what)


if True:
    reader = pv.Xdmf3ReaderS(FileName=[os.path.join(out, "snapshots.xmf")])
    times = list(reader.TimestepValues)
    check(len(times) >= 3, "the series has %d time steps" % len(times))
    reader.UpdatePipeline(times[-1])
    info = reader.GetDataInformation()
    points, cells = info.GetNumberOfPoints(), info.GetNumberOfCells()
    check(points > 1000, "%d points" % points)
    check(cells == points, "%d vertex cells for %d points" % (cells, points))
    kind = reader.PointData["kind"].GetRange()
    check(kind[0] == 0 and kind[1] == 1, "kind ranges over material and wall: %s" % (kind,))
    stress = reader.PointData["stress"]
    check(stress.GetNumberOfComponents() == 6, "stress has 6 components")
    check(stress.GetRange(3)[0] < -100.0, "sigma_yy is compressive somewhere: %s" % (stress.GetRange(3),))
    check("plastic_strain" in reader.PointData.keys(), "plastic_strain is there")
    # What a user does next: keep the walls only. It was empty when the cells were missing.
    walls = pv.Threshold(Input=reader, Scalars=["POINTS", "kind"], LowerThreshold=0.5, UpperThreshold=1.5)
    walls.UpdatePipeline(times[-1])
    n_wall = walls.GetDataInformation().GetNumberOfCells()
    check(n_wall > 0 and n_wall < cells, "a threshold on kind keeps %d wall cells" % n_wall)

sys.exit(1 if failures else 0)
