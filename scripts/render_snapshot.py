#!/usr/bin/env pvbatch
"""Render a run's ParaView snapshots to PNG: pressure and level markers, side by side.

  xvfb-run -a pvbatch scripts/render_snapshot.py RUN_DIR [--time T] [-o OUT.png]

RUN_DIR holds snapshots.xmf (a run with -snapshot_every_time). The last snapshot is drawn
unless --time picks another (the nearest one). Material particles only (walls in grey), as
points sized to the spacing, in the vertical plane (plane strain and axisymmetric runs as they
are; 3D runs seen along y). Without a display, run it under xvfb-run (Debian: apt-get install
xvfb)."""
import argparse
import os

import needs  # noqa: E402

needs.require("paraview")
from paraview import simple as pv


def main():
    ap = argparse.ArgumentParser(description=__doc__, formatter_class=argparse.RawDescriptionHelpFormatter)
    ap.add_argument("run_dir")
    ap.add_argument("--time", type=float, default=None)
    ap.add_argument("-o", "--output", default=None)
    a = ap.parse_args()
    reader = pv.Xdmf3ReaderS(FileName=[os.path.join(a.run_dir, "snapshots.xmf")])
    times = list(reader.TimestepValues) or [0.0]
    t = times[-1] if a.time is None else min(times, key=lambda x: abs(x - a.time))
    reader.UpdatePipeline(t)
    material = pv.Threshold(Input=reader, Scalars=["POINTS", "kind"], LowerThreshold=-0.5, UpperThreshold=0.5)
    walls = pv.Threshold(Input=reader, Scalars=["POINTS", "kind"], LowerThreshold=0.5, UpperThreshold=1.5)
    bounds = reader.GetDataInformation().GetBounds()
    three_d = bounds[5] - bounds[4] > 1e-12
    out = a.output or os.path.join(a.run_dir, "snapshot_t%.3f.png" % t)
    layout = pv.CreateLayout("gransph")
    for k, (field, title) in enumerate([("pressure", "pressure (Pa)"), ("marker", "initial height (m)")]):
        view = pv.CreateRenderView()
        pv.AssignViewToLayout(view=view, layout=layout, hint=k)
        view.ViewTime = t
        view.OrientationAxesVisibility = 0
        view.Background = [1, 1, 1]
        view.UseColorPaletteForBackground = 0
        w = pv.Show(walls, view)
        w.SetRepresentationType("Points")
        w.PointSize = 2
        w.AmbientColor = w.DiffuseColor = [0.6, 0.6, 0.6]
        w.ColorArrayName = [None, ""]
        m = pv.Show(material, view)
        m.SetRepresentationType("Points")
        m.PointSize = 4
        pv.ColorBy(m, ("POINTS", field))
        m.RescaleTransferFunctionToDataRange(True, False)
        m.SetScalarBarVisibility(view, True)
        bar = pv.GetScalarBar(pv.GetColorTransferFunction(field), view)
        bar.Title = title
        bar.ComponentTitle = ""
        bar.TitleColor = bar.LabelColor = [0, 0, 0]
        view.CameraPosition = [0.5 * (bounds[0] + bounds[1]), -10.0 if three_d else 0.5 * (bounds[2] + bounds[3]),
                               0.5 * (bounds[4] + bounds[5]) if three_d else 10.0]
        view.CameraFocalPoint = [0.5 * (bounds[0] + bounds[1]), 0.5 * (bounds[2] + bounds[3]), 0.5 * (bounds[4] + bounds[5])]
        view.CameraViewUp = [0, 0, 1] if three_d else [0, 1, 0]
        view.ResetCamera()
    layout.SetSize(1600, 800)
    pv.SaveScreenshot(out, layout, ImageResolution=[1600, 800])
    print("wrote", out, "(t = %g s)" % t)


if __name__ == "__main__":
    main()
