"""The reach pass in a picture (docs/Correspondence.md, "Protrusions"): a cube sphere of 10 088 points
registered onto spot (resampled at 12 000 points) without the reach pass (orange) and with it (green),
beside spot itself (blue). Runs Benchmarks/CorrespondenceBench twice and renders with pvbatch:

    xvfb-run -a pvbatch --force-offscreen-rendering Benchmarks/reach_picture.py [OUT.png] [BENCH]
"""
import os
import subprocess
import sys
import tempfile

from paraview import simple

ROOT = os.path.dirname(os.path.dirname(os.path.abspath(__file__)))
out = sys.argv[1] if len(sys.argv) > 1 else os.path.join(ROOT, "Benchmarks", "reach_spot.png")
bench = sys.argv[2] if len(sys.argv) > 2 else os.path.join(ROOT, "build", "Benchmarks", "CorrespondenceBench")
data = os.environ.get("POINTMORPH_DATA_DIR", os.path.join(ROOT, "..", "shared", "data"))

view = simple.CreateRenderView()
view.OrientationAxesVisibility = 0
view.Background = [1.0, 1.0, 1.0]
try:
    view.UseColorPaletteForBackground = 0
except AttributeError:
    pass
with tempfile.TemporaryDirectory() as work:
    files = []
    for reach in (0, 4):
        f = os.path.join(work, "reach%d.obj" % reach)
        line = subprocess.run([bench, "case=spot", "m=41", "count=12000", "reach=%d" % reach, "out=" + f],
                              check=True, capture_output=True, text=True).stdout
        print("reach=%d: %s" % (reach, " ".join(w for w in line.split() if w.startswith(("far99=", "farMax=", "reached=")))))
        files.append(f)
    files.append(os.path.join(data, "single", "spot.obj"))
    for k, (f, color) in enumerate(zip(files, ([0.85, 0.55, 0.3], [0.3, 0.7, 0.4], [0.4, 0.55, 0.85]))):
        shaded = simple.GenerateSurfaceNormals(Input=simple.OpenDataFile(f))
        moved = simple.Transform(Input=shaded)
        moved.Transform.Translate = [1.2 * k, 0.0, 0.0]
        d = simple.Show(moved, view)
        d.DiffuseColor = color
        d.AmbientColor = color
    view.CameraPosition = [4.0, 1.5, 5.0]
    view.CameraFocalPoint = [1.2, 0.1, 0.0]
    view.CameraViewUp = [0.0, 1.0, 0.0]
    view.ResetCamera()
    simple.SaveScreenshot(out, view, ImageResolution=[1200, 450])
print("wrote", out)
