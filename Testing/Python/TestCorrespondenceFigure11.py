"""The paper's Figure 11 through the two filters (issue 11): a sphere (ParaView's Sphere source, its own
point order and count) morphed into spot the cow (../shared/data/single/spot.obj, passed as the first
argument): PointMorph(Input=sphere, Target=PointCorrespondence(Input=sphere, Target=spot)) at t = 0.5
beside the linear blend, rendered in pvbatch. Checks the correspondence's numbers (on the cow, covering
it) and that the image shows both shapes; writes figure11.png to POINTMORPH_TEST_OUTPUT."""
import os
import sys

import numpy as np
from paraview import simple
from vtkmodules.util import numpy_support
from vtkmodules.vtkIOImage import vtkPNGReader

import pointmorph_testing as pmt

pmt.load_plugin(globals())
ok = pmt.Checker()
spot_file = sys.argv[1] if len(sys.argv) > 1 else ""
pmt.require_data(spot_file)
spot = simple.OpenDataFile(spot_file)
sphere = simple.Sphere(ThetaResolution=96, PhiResolution=64, Radius=0.5)
corr = PointCorrespondence(Input=sphere, Target=spot)
c = pmt.fetch(corr, 0.0)
residual = pmt.field_value(c, "MeanResidual")
reach = pmt.field_value(c, "MeanTargetToOutput")
print("sphere -> spot: %d points, MeanResidual %s, MeanTargetToOutput %s, TargetCoverage %s"
      % (c.GetNumberOfPoints(), residual, reach, pmt.field_value(c, "TargetCoverage")))
# The bounds (the Core test on a cube sphere measures 2.4e-4 and 6.3e-3).
ok.check(residual is not None and residual <= 1e-3, "the output lies on the cow (%s <= 1e-3)" % residual)
ok.check(reach is not None and reach <= 1e-2, "it covers the cow (%s <= 1e-2)" % reach)
# The reach pass takes the sphere into the horns, ears and legs: the far tail (TargetToOutput99) before
# and after it, and the largest distance.
far, before = pmt.field_value(c, "TargetToOutput99"), pmt.field_value(c, "TargetToOutput99BeforeReach")
print("sphere -> spot: far tail %s before the reach pass, %s after (ReachPass %s), the farthest %s"
      % (before, far, pmt.field_value(c, "ReachPass"), pmt.field_value(c, "TargetToOutputMax")))
ok.check(pmt.field_value(c, "ReachPass") == 1.0, "the reach pass's map is kept")
ok.check(far is not None and before is not None and far <= 0.8 * before,
         "the reach pass lowers the far tail (%s -> %s)" % (before, far))

physical = PointMorph(Input=sphere, Target=corr)
linear = PointMorph(Input=sphere, Target=corr, Method="Linear")
mid = pmt.points_of(pmt.fetch(physical, 0.5))
ok.check(np.isfinite(mid).all() and len(mid) == c.GetNumberOfPoints(), "the morph's t = 0.5 is finite")
width = float(np.ptp(pmt.points_of(c)[:, 0])) * 1.6
beside = simple.Transform(Input=linear)
beside.Transform.Translate = [width, 0.0, 0.0]

view = simple.CreateRenderView()
view.OrientationAxesVisibility = 0
view.Background = [1.0, 1.0, 1.0]
try:
    view.UseColorPaletteForBackground = 0
except AttributeError:
    pass
view.ViewTime = 0.5
for proxy, color in ((physical, [0.85, 0.55, 0.3]), (beside, [0.4, 0.55, 0.85])):
    d = simple.Show(proxy, view)
    d.DiffuseColor = color
    d.AmbientColor = color
view.ResetCamera()
out_dir = os.environ.get("POINTMORPH_TEST_OUTPUT", ".")
image = os.path.join(out_dir, "figure11.png")
simple.SaveScreenshot(image, view, ImageResolution=[800, 400])
simple.Delete(view)

reader = vtkPNGReader()
reader.SetFileName(image)
reader.Update()
img = reader.GetOutput()
w, h, _ = img.GetDimensions()
rgb = numpy_support.vtk_to_numpy(img.GetPointData().GetScalars()).reshape(h, w, -1)[:, :, :3].astype(int)
shape = np.abs(rgb - 255).sum(axis=2) > 30  # not the white background
left, right = shape[:, : w // 2].mean(), shape[:, w // 2:].mean()
print("image %s: shape pixels left %.3f, right %.3f" % (image, left, right))
# Measured: 0.092 and 0.041 of the pixels (a blank view: 0).
ok.check(left > 0.02 and right > 0.02, "both the physical morph and the linear blend are drawn")
ok.exit()
