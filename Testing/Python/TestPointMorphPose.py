"""An articulated pose through the plugin (issue 10): horse_ref -> horse-01 (../shared/data, 8431 points)
with NumberOfNodes = 0. The automatic model measures the scene, takes its articulated model (2048 nodes,
16 neighbours, 2 steps of 3 iterations) and reports no EstimatedError; its in-between frames keep the
edge lengths within 1.2x the mean distortion of the default model (Core measured 1.06x over 21 frames);
t = 1 lands on the target to round-off; with DetectArticulation off the node loop runs first and stalls
into the same model. Usage: pvpython TestPointMorphPose.py DATA_DIR"""
import os
import sys

import numpy as np
from paraview.simple import *  # noqa: F401,F403
from vtkmodules.util import numpy_support

import pointmorph_testing as pmt

pmt.load_plugin(globals())
ok = pmt.Checker()
# Round-off floor of the landed end: Core measured 2.4e-16 of the diagonal (in place).
TOL = 1e-12

data_dir = sys.argv[1] if len(sys.argv) > 1 else os.path.join(pmt.SOURCE_DIR, "..", "shared", "data")
ref_file = os.path.join(data_dir, "horse", "horse_ref.obj")
pose_file = os.path.join(data_dir, "horse", "horse-01.obj")
pmt.require_data(ref_file, pose_file)
ref = OpenDataFile(ref_file)
pose = OpenDataFile(pose_file)
source_pd = servermanager.Fetch(ref)
source = pmt.points_of(source_pd)
target = pmt.points_of(servermanager.Fetch(pose))
diag = pmt.diagonal(source)

# The mesh edges (each once), for the distortion: mean |l(t) / ((1 - t) l(0) + t l(1)) - 1|.
polys = numpy_support.vtk_to_numpy(source_pd.GetPolys().GetConnectivityArray()).reshape(-1, 3)
edges = np.unique(np.sort(np.concatenate([polys[:, [0, 1]], polys[:, [1, 2]], polys[:, [2, 0]]]), axis=1),
                  axis=0)


def lengths(p):
    return np.linalg.norm(p[edges[:, 0]] - p[edges[:, 1]], axis=1)


l0, l1 = lengths(source), lengths(target)


def distortion(morph):
    values = []
    for t in (0.25, 0.5, 0.75):
        p = pmt.points_of(pmt.fetch(morph, t))
        values.append(np.mean(np.abs(lengths(p) / ((1 - t) * l0 + t * l1) - 1)))
    return float(np.mean(values))


automatic = PointMorph(Input=ref, Target=pose)
automatic.NumberOfNodes = 0
default = PointMorph(Input=ref, Target=pose)

d = pmt.fetch(automatic, 0.5)
mask = pmt.point_array(d, "SimulationNode")
ok.check(mask is not None and int(mask.sum()) == 2048,
         "the articulated model's 2048 nodes (%s)" % (None if mask is None else int(mask.sum())))
ok.check(pmt.field_value(d, "EstimatedError") is None, "the articulated model reports no EstimatedError")
a, b = distortion(automatic), distortion(default)
print("mean edge distortion at t = 0.25, 0.5, 0.75: automatic %.5f, default %.5f (%.3fx)" % (a, b, a / b))
ok.check(a <= 1.2 * b, "within 1.2x the default model's edge distortion (%.3fx)" % (a / b))
ok.check(a < 0.5 * np.mean(np.abs(lengths(0.5 * (source + target)) / (0.5 * (l0 + l1)) - 1)),
         "well below the linear blend's distortion at t = 0.5")
end = pmt.points_of(pmt.fetch(automatic, 1.0))
err = np.linalg.norm(end - target, axis=1).max() / diag
print("t = 1: max %.2e of the diagonal" % err)
ok.check(err < TOL, "t = 1 equals horse-01 (max %.2e of the diagonal)" % err)
ok.check(pmt.field_value(pmt.fetch(automatic, 1.0), "EndpointError") < TOL, "EndpointError at round-off")

# DetectArticulation off: the node loop runs first (128 and 256 nodes, many more Gauss-Newton iterations,
# each reporting progress), its steps stall, and it ends with the same articulated model: the same frame.
measured = pmt.points_of(pmt.fetch(automatic, 0.5))
looping = PointMorph(Input=ref, Target=pose)
looping.NumberOfNodes = 0
looping.DetectArticulation = 0
progress_on = pmt.ProgressRecorder(automatic.GetClientSideObject())
progress_off = pmt.ProgressRecorder(looping.GetClientSideObject())
automatic.Tolerance = 2e-3  # new solver options: the articulated path is solved again
on = pmt.points_of(pmt.fetch(automatic, 0.5))
off = pmt.points_of(pmt.fetch(looping, 0.5))
n_on, n_off = len(progress_on.inside(0.6, 1.0)), len(progress_off.inside(0.6, 1.0))
print("progress values while solving: measured %d, loop first %d" % (n_on, n_off))
ok.check(np.array_equal(on, measured), "the articulated model does not depend on Tolerance")
ok.check(np.array_equal(off, on), "DetectArticulation off: the loop stalls into the same articulated model")
ok.check(n_off > 3 * n_on, "DetectArticulation off: the loop ran first (%d against %d progress values)"
         % (n_off, n_on))
ok.exit()
