# pvbatch: where the automatic model put its nodes on a horse pose (issue 10; the paper's Figure 6).
#   pvbatch Benchmarks/nodes_picture.py [PLUGIN.so] [--data DIR] [--pose 01] [--tolerance 1e-2]
# horse_ref -> horse-POSE with NumberOfNodes 0 (the automatic model) at Tolerance; at t = 0.5 the left
# horse shows the SimulationNode points (red dots, 1 at the simulation nodes) on the grey surface, the
# right one the ResidualEnergy (the strain left against the target: where the deformation is). Writes
# Benchmarks/nodes_horse.png and prints the node count. Needs a display: xvfb-run -a pvbatch
# --force-offscreen-rendering Benchmarks/nodes_picture.py
import os
import sys

import numpy as np
from paraview import simple
from paraview.simple import LoadPlugin
from vtkmodules.util import numpy_support

HERE = os.path.dirname(os.path.abspath(__file__))
ROOT = os.path.dirname(HERE)
args = sys.argv[1:]
data = args[args.index("--data") + 1] if "--data" in args else os.path.join(ROOT, "..", "shared", "data")
pose = args[args.index("--pose") + 1] if "--pose" in args else "01"
tolerance = float(args[args.index("--tolerance") + 1]) if "--tolerance" in args else 1e-2
plugin = next((a for a in args if a.endswith(".so")), os.environ.get("POINTMORPH_PLUGIN", ""))
if not plugin:
    path_file = os.path.join(ROOT, "build", "PointMorphPlugin.path")
    plugin = open(path_file).read().strip() if os.path.exists(path_file) else ""
if not os.path.exists(plugin):
    raise SystemExit("PointMorph plugin not found: pass PLUGIN.so or set POINTMORPH_PLUGIN")
LoadPlugin(plugin, ns=globals())

src = simple.OpenDataFile(os.path.join(data, "horse", "horse_ref.obj"))
tgt = simple.OpenDataFile(os.path.join(data, "horse", "horse-%s.obj" % pose))
morph = PointMorph(Input=src, Target=tgt)  # noqa: F821 (from the plugin)
morph.NumberOfNodes = 0
morph.Tolerance = tolerance
morph.UpdatePipeline(0.5)
out = simple.servermanager.Fetch(morph)
mask = numpy_support.vtk_to_numpy(out.GetPointData().GetArray("SimulationNode"))
field = out.GetFieldData().GetArray("EstimatedError")
print("horse_ref -> horse-%s, Tolerance %g: %d of %d points are nodes, EstimatedError %s" % (
    pose, tolerance, int(mask.sum()), len(mask), None if field is None else field.GetValue(0)))

points = simple.MaskPoints(Input=morph, OnRatio=1, GenerateVertices=1, SingleVertexPerCell=1,
                           MaximumNumberofPoints=10 ** 7)
nodePoints = simple.Threshold(Input=points, Scalars=["POINTS", "SimulationNode"])
try:
    nodePoints.LowerThreshold, nodePoints.UpperThreshold = 0.5, 1.5
except AttributeError:
    nodePoints.ThresholdRange = [0.5, 1.5]
b = out.GetBounds()
shift = simple.Transform(Input=morph)
shift.Transform.Translate = [0.0, 0.0, 1.15 * (b[5] - b[4])]  # the horse: y up, its length along z

view = simple.CreateRenderView()
view.OrientationAxesVisibility = 0
view.ViewSize = [1400, 560]
view.Background = [1.0, 1.0, 1.0]
try:
    view.UseColorPaletteForBackground = 0
except AttributeError:
    pass
view.ViewTime = 0.5
surface = simple.Show(morph, view)
surface.DiffuseColor = surface.AmbientColor = [0.8, 0.8, 0.8]
surface.ColorArrayName = ["POINTS", ""]
dots = simple.Show(nodePoints, view)
dots.ColorArrayName = ["POINTS", ""]
dots.Representation = "Points"
dots.PointSize = 3
dots.DiffuseColor = dots.AmbientColor = [0.85, 0.1, 0.1]
energy = simple.Show(shift, view)
simple.ColorBy(energy, ("POINTS", "ResidualEnergy"))
lut = simple.GetColorTransferFunction("ResidualEnergy")
lut.ApplyPreset("Viridis (matplotlib)", True)
# the colours up to the 95th percentile (the largest density, at a few points, is 10x that)
e = numpy_support.vtk_to_numpy(out.GetPointData().GetArray("ResidualEnergy"))
top = float(np.percentile(e, 95))
lut.RescaleTransferFunction(0.0, top)
simple.GetOpacityTransferFunction("ResidualEnergy").RescaleTransferFunction(0.0, top)
print("ResidualEnergy at t = 0.5: median %.3g, 95th percentile %.3g, largest %.3g" % (
    float(np.median(e)), top, float(e.max())))
bar = simple.GetScalarBar(lut, view)
bar.Title = "ResidualEnergy"
bar.ComponentTitle = ""
bar.TitleColor = bar.LabelColor = [0.1, 0.1, 0.1]
bar.TitleFontSize = bar.LabelFontSize = 14
bar.ScalarBarLength = 0.4
bar.WindowLocation = "Any Location"
bar.Position = [0.92, 0.3]
bar.RangeLabelFormat = "%-#6.1e"
energy.SetScalarBarVisibility(view, True)
c = [0.5 * (b[0] + b[1]), 0.5 * (b[2] + b[3]), 0.5 * (b[4] + b[5]) + 0.575 * (b[5] - b[4])]
view.CameraFocalPoint = c
view.CameraPosition = [c[0] - 5.0 * (b[5] - b[4]), c[1], c[2]]  # from the side
view.CameraViewUp = [0.0, 1.0, 0.0]
view.ResetCamera()
view.GetActiveCamera().Dolly(1.9)
image = os.path.join(HERE, "nodes_horse.png")
simple.SaveScreenshot(image, view, ImageResolution=[1400, 560], FontScaling="Do not scale fonts")
print("wrote", image)
