"""Image regression of the bar -> half cylinder morph at t = 0.5, coloured by BendingEnergy with a
fixed colour range and camera, compared with Testing/Baseline/PointMorphBar.png by vtkTesting at a
threshold of 0.05 (the usual 10 passes nearly anything).

    pvbatch --force-offscreen-rendering TestPointMorphImage.py [--method Linear] [--time t]
            [--expect-mismatch] [--generate] [--baseline file] [--output dir]

--expect-mismatch inverts the verdict: the test passes only if the render differs from the
baseline, which proves the comparison can fail. --generate writes the baseline instead.
"""
import argparse
import os
import shutil
import sys
import tempfile

from paraview import simple
from vtkmodules.vtkTestingRendering import vtkTesting

import pointmorph_testing as pmt

parser = argparse.ArgumentParser()
parser.add_argument("--method", default="Physical", choices=("Physical", "Linear"))
parser.add_argument("--time", type=float, default=0.5)
parser.add_argument("--threshold", type=float, default=0.05)
parser.add_argument("--expect-mismatch", action="store_true")
parser.add_argument("--generate", action="store_true")
parser.add_argument("--baseline", default=os.path.join(pmt.SOURCE_DIR, "Testing", "Baseline",
                                                       "PointMorphBar.png"))
parser.add_argument("--output", default=os.environ.get("POINTMORPH_TEST_OUTPUT",
                                                       tempfile.gettempdir()))
parser.add_argument("--name", default="PointMorphBar")
args = parser.parse_args([a for a in sys.argv[1:] if not a.endswith(".so")])

pmt.load_plugin(vars(simple))
os.makedirs(args.output, exist_ok=True)
workdir = tempfile.mkdtemp(prefix="pointmorph-image-")
src_file, tgt_file = pmt.bar_pair_files(workdir)
src = simple.XMLPolyDataReader(FileName=[src_file])
tgt = simple.XMLPolyDataReader(FileName=[tgt_file])
morph = simple.PointMorph(Input=src, Target=tgt, Method=args.method)
morph.UpdatePipeline(args.time)

view = simple.CreateView("RenderView")
view.ViewSize = [400, 300]
view.OrientationAxesVisibility = 0
if hasattr(view, "UseColorPaletteForBackground"):
    view.UseColorPaletteForBackground = 0
view.Background = [1.0, 1.0, 1.0]
display = simple.Show(morph, view)
if morph.PointData.GetArray("BendingEnergy") is not None:
    simple.ColorBy(display, ("POINTS", "BendingEnergy"))
    lut = simple.GetColorTransferFunction("BendingEnergy")
    lut.ApplyPreset("Inferno (matplotlib)", True)
    lut.AutomaticRescaleRangeMode = "Never"
    lut.RescaleTransferFunction(0.0, 2.5e-7)
else:
    display.ColorArrayName = ["POINTS", ""]
    display.DiffuseColor = [0.75, 0.75, 0.8]
view.CameraFocalPoint = [0.5, 0.1, 0.16]
view.CameraPosition = [0.5 + 0.35 * 2.2, 0.1 - 1.0 * 2.2, 0.16 + 0.45 * 2.2]
view.CameraViewUp = [0.0, 0.0, 1.0]
view.CameraViewAngle = 30.0
view.ViewTime = args.time
simple.Render(view)

image = os.path.join(args.output, "%s.png" % args.name)
simple.SaveScreenshot(image, view, ImageResolution=[400, 300])
simple.Delete(view)  # pvbatch crashes at exit with live views

if args.generate:
    shutil.copyfile(image, args.baseline)
    print("wrote baseline", args.baseline)
    sys.exit(0)

testing = vtkTesting()
difference_dir = os.path.join(args.output, args.name + "-difference")  # vtkTesting's test/diff images
os.makedirs(difference_dir, exist_ok=True)
for a in ("-V", args.baseline, "-T", difference_dir):
    testing.AddArgument(a)
result = testing.RegressionTest(image, args.threshold)
passed = result == vtkTesting.PASSED
print("image %s against %s at threshold %g: %s"
      % (image, args.baseline, args.threshold, "match" if passed else "MISMATCH"))
if args.expect_mismatch:
    print("expected a mismatch:", "ok" if not passed else "FAIL (a wrong image passed)")
    sys.exit(0 if not passed else 1)
sys.exit(0 if passed else 1)
