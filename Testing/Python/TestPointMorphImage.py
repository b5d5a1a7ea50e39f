"""Image regression of the main job's scene: the SMPL man raising his left arm, the linear blend
(left) beside the physical morph (right, log10 stretching energy on the path's range) at t = 0.5,
drawn by Plugin/Scripts/render_morph.py's own Scene (so the test follows the main job) without
captions (fonts differ between machines), compared with Testing/Baseline/PointMorphArm.png by
vtkTesting at a threshold of 0.05 (the usual 10 passes nearly anything).

    pvbatch --force-offscreen-rendering TestPointMorphImage.py [--method Linear] [--time t]
            [--expect-mismatch] [--generate] [--baseline file] [--output dir]

--expect-mismatch inverts the verdict: the test passes only if the render differs from the
baseline, which proves the comparison can fail (ctest runs it with the blend in both panels, and at
t = 0.45). --generate writes the baseline instead.
"""
import argparse
import importlib.util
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
                                                       "PointMorphArm.png"))
parser.add_argument("--output", default=os.environ.get("POINTMORPH_TEST_OUTPUT",
                                                       tempfile.gettempdir()))
parser.add_argument("--name", default="PointMorphArm")
args = parser.parse_args([a for a in sys.argv[1:] if not a.endswith(".so")])

pmt.require_data(os.path.join(pmt.DATA_DIR, "human_man.obj"))
spec = importlib.util.spec_from_file_location(
    "render_morph", os.path.join(pmt.SCRIPTS_DIR, "render_morph.py"))
render_morph = importlib.util.module_from_spec(spec)
spec.loader.exec_module(render_morph)

os.makedirs(args.output, exist_ok=True)
workdir = tempfile.mkdtemp(prefix="pointmorph-image-")
options = render_morph.parse_arguments(
    [workdir, "--model", "arm", "--frames", "3", "--size", "240", "260", "--no-captions",
     "--method", args.method, "--plugin", pmt.plugin_path()])
render_morph.load_plugin(options.plugin)
scene = render_morph.Scene(options)
print("colour %s on [%.3g, %.3g]" % (scene.colour, scene.colour_range[0], scene.colour_range[1]))
image = os.path.join(args.output, "%s.png" % args.name)
scene.save(args.time, image)
scene.close()
shutil.rmtree(workdir, ignore_errors=True)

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
