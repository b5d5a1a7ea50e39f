"""Bad input gives an error message that names the problem and an empty output, without a crash,
and the inputs are never modified: different point counts, correspondence ids missing, out of range
or repeated, NaN coordinates, too few points, parameters out of range. A good input afterwards works
again (no stale state)."""
import numpy as np
from paraview.simple import *  # noqa: F401,F403
from vtkmodules.util import numpy_support
from vtkmodules.vtkCommonDataModel import vtkPolyData

import pointmorph_testing as pmt

pmt.load_plugin(globals())
ok = pmt.Checker()

src_pd, tgt_pd, source, target, src, tgt = pmt.bar_pair()


def cloud(xyz, ids=None, name="SourceId"):
    pd = vtkPolyData()
    pts = src_pd.GetPoints().NewInstance()
    pts.SetDataTypeToDouble()
    pts.SetData(numpy_support.numpy_to_vtk(np.ascontiguousarray(xyz, dtype=np.float64), deep=1))
    pd.SetPoints(pts)
    if ids is not None:
        a = numpy_support.numpy_to_vtk(np.asarray(ids, dtype=np.int64), deep=1)
        a.SetName(name)
        pd.GetPointData().AddArray(a)
    return pd


def expect_error(label, morph, words, t=0.5):
    catcher = pmt.ErrorCatcher(morph.GetClientSideObject())
    d = pmt.fetch(morph, t)
    text = " ".join(catcher.errors)
    print("   message:", text.strip().splitlines()[-1] if text.strip() else "(none)")
    ok.check(d.GetNumberOfPoints() == 0, "%s: empty output (%d points)" % (label, d.GetNumberOfPoints()))
    ok.check(len(catcher.errors) > 0, "%s: an error is reported" % label)
    for w in words:
        ok.check(w.lower() in text.lower(), "%s: the message mentions '%s'" % (label, w))
    return d


for method in ("Physical", "Linear"):
    # different counts without correspondence
    few = pmt.producer(cloud(target[:300]))
    m = PointMorph(Input=src, Target=few, Method=method)
    expect_error(method + " count mismatch", m, ["320", "300", "CorrespondenceArrayName", "Splitting",
                                                 "per-face normals", "Clean", "Merge Points"])
    Delete(m)

    # correspondence array missing / out of range / repeated / wrong components
    perm = np.arange(320)[::-1]
    m = PointMorph(Input=src, Target=pmt.producer(cloud(target[perm], perm)), Method=method)
    m.CorrespondenceArrayName = "NoSuchArray"
    expect_error(method + " missing id array", m, ["NoSuchArray", "SourceId"])
    Delete(m)
    bad = perm.copy()
    bad[7] = 320
    m = PointMorph(Input=src, Target=pmt.producer(cloud(target[perm], bad)), Method=method,
                   CorrespondenceArrayName="SourceId")
    expect_error(method + " id out of range", m, ["320", "permutation"])
    Delete(m)
    bad = perm.copy()
    bad[7] = bad[8]
    m = PointMorph(Input=src, Target=pmt.producer(cloud(target[perm], bad)), Method=method,
                   CorrespondenceArrayName="SourceId")
    expect_error(method + " repeated id", m, ["repeated"])
    Delete(m)

    # NaN in the source and in the target
    nan_src = source.copy()
    nan_src[11, 1] = np.nan
    m = PointMorph(Input=pmt.producer(cloud(nan_src)), Target=tgt, Method=method)
    expect_error(method + " NaN source", m, ["11", "NaN"])
    Delete(m)
    nan_tgt = target.copy()
    nan_tgt[5, 2] = np.inf
    m = PointMorph(Input=src, Target=pmt.producer(cloud(nan_tgt)), Method=method)
    expect_error(method + " infinite target", m, ["5", "non-finite"])
    Delete(m)

    # an empty source
    m = PointMorph(Input=pmt.producer(vtkPolyData()), Target=tgt, Method=method)
    expect_error(method + " empty source", m, ["no points"])
    Delete(m)

# The usual way into a count mismatch: Generate Surface Normals with Splitting on (a cylinder's rims are
# sharp edges) against the same surface without; the fix the message gives (Clean on both) works.
cylinder = Triangulate(Input=Clean(Input=Cylinder(Resolution=24, Height=2.0, Capping=1)))
split = GenerateSurfaceNormals(Input=cylinder, Splitting=1, FeatureAngle=30.0)
moved = Transform(Input=GenerateSurfaceNormals(Input=cylinder, Splitting=0))
moved.Transform.Rotate = [0.0, 0.0, 20.0]
n_split = servermanager.Fetch(split).GetNumberOfPoints()
n_moved = servermanager.Fetch(moved).GetNumberOfPoints()
m = PointMorph(Input=split, Target=moved)
expect_error("split normals", m, [str(n_split), str(n_moved), "Splitting", "Clean"])
Delete(m)
m = PointMorph(Input=Clean(Input=split), Target=Clean(Input=moved))
d = pmt.fetch(m, 0.5)
ok.check(d.GetNumberOfPoints() == n_moved, "after Clean on both: %d points morphed (split input had %d)"
         % (d.GetNumberOfPoints(), n_split))
# The cleaned pair corresponds point for point: the Target is a rotation of the Input, so the shell is
# not stretched. Measured 1.8e-17 (the Transform's float32 points are rigid only to 1e-7, too far for
# the rigid shortcut); a wrong order would stretch the shell.
energy = pmt.field_value(d, "TotalStretchingEnergy")
ok.check(energy < 1e-12, "after Clean on both: the pair corresponds (rigid, stretching energy %s)" % energy)
Delete(m)

# too few points for the neighbourhood
tiny = pmt.producer(cloud(source[:10]))
m = PointMorph(Input=tiny, Target=pmt.producer(cloud(target[:10])))
expect_error("too few points", m, ["NeighborhoodSize"])
Delete(m)

# parameters out of range (pvpython does not enforce the XML domains)
m = PointMorph(Input=src, Target=tgt)
for prop, value, word in (("NeighborhoodSize", 3, "NeighborhoodSize"),
                          ("YoungsModulus", -1.0, "YoungsModulus"),
                          ("PoissonRatio", 0.5, "PoissonRatio"),
                          ("Thickness", -0.1, "Thickness"),
                          ("IncrementalSteps", 0, "IncrementalSteps"),
                          ("IterationsPerStep", 0, "IterationsPerStep"),
                          ("NumberOfNodes", -5, "NumberOfNodes"),
                          ("Tolerance", 0.0, "Tolerance"),
                          ("Tolerance", -1e-3, "Tolerance"),
                          ("Tolerance", float("nan"), "Tolerance"),
                          ("NumberOfFrames", 1, "NumberOfFrames")):
    good = m.GetPropertyValue(prop)
    m.SetPropertyWithName(prop, value)
    expect_error("%s = %s" % (prop, value), m, [word])
    m.SetPropertyWithName(prop, good)

# after all that, a good request works again (no stale state)
d = pmt.fetch(m, 1.0)
ok.check(d.GetNumberOfPoints() == 320, "a good request after errors works again")
end = pmt.field_value(d, "EndpointError")
ok.check(end is not None and end < 1e-12, "the bar lands: field data EndpointError %s (round-off)" % end)

# A Target the shell does not reach: a sphere whose cap is pushed through its lower half (Core's
# HardCases.AnEndThatDoesNotLandIsReported: 0.46 diagonals off). The frames still come (they are the
# path's), and at t = 1 a warning says that the end is off and by how much.
ball = Sphere(Radius=1.0, ThetaResolution=40, PhiResolution=40)
ball_pd = servermanager.Fetch(ball)
pushed = pmt.points_of(ball_pd).copy()
cap = pushed[:, 2] > 0.5
c, s_ = np.cos(0.3), np.sin(0.3)
pushed[cap] = np.column_stack([c * pushed[cap, 0] - s_ * pushed[cap, 1], s_ * pushed[cap, 0] + c * pushed[cap, 1],
                               pushed[cap, 2] - 1.2])
m2 = PointMorph(Input=ball, Target=pmt.producer(cloud(pushed)))
caught = pmt.ErrorCatcher(m2.GetClientSideObject())
d = pmt.fetch(m2, 0.5)
ok.check(d.GetNumberOfPoints() == pushed.shape[0] and not caught.warnings,
         "unreachable target: t = 0.5 is a frame, without a warning (%d points)" % d.GetNumberOfPoints())
d = pmt.fetch(m2, 1.0)
end = pmt.field_value(d, "EndpointError")
said = [w for w in caught.warnings if "did not reach the Target" in w]
print("unreachable target: EndpointError %s; warning: %s" % (end, said[:1]))
ok.check(end is not None and end > 1e-3, "unreachable target: EndpointError %s says the end is off" % end)
ok.check(len(said) == 1 and "IncrementalSteps" in said[0],
         "unreachable target: t = 1 warns once, naming the way out")
ok.check(not caught.errors, "unreachable target: no error (%s)" % caught.errors)
Delete(m2)

# One message per failed change of the inputs: scrubbing a morph whose counts differ fails at every
# time, but says so once; a change of a property says it again, once; the fixed input is silent.
few = pmt.producer(cloud(target[:300]))
m3 = PointMorph(Input=src, Target=few)
caught = pmt.ErrorCatcher(m3.GetClientSideObject())
for t in (0.0, 0.25, 0.5, 0.75, 1.0):
    d = pmt.fetch(m3, t)
    ok.check(d.GetNumberOfPoints() == 0, "count mismatch at t = %g: empty output" % t)
print("count mismatch over 5 times: %d error(s)" % len(caught.errors))
ok.check(len(caught.errors) == 1 and "300" in caught.errors[0],
         "count mismatch over 5 times: one error (%d)" % len(caught.errors))
caught.clear()
m3.Thickness = 0.02
for t in (0.3, 0.6):
    pmt.fetch(m3, t)
ok.check(len(caught.errors) == 1, "after a property change: one error again (%d)" % len(caught.errors))
caught.clear()
m3.Target = tgt
d = pmt.fetch(m3, 0.5)
ok.check(d.GetNumberOfPoints() == 320 and not caught.errors, "the fixed input: a frame, no error")
Delete(m3)

# No Target at all: one line that says what to pick, not the executive's repeated complaint.
m4 = PointMorph(Input=src)
caught = pmt.ErrorCatcher(m4.GetClientSideObject())
for t in (0.0, 0.5):
    d = pmt.fetch(m4, t)
    ok.check(d.GetNumberOfPoints() == 0, "no Target at t = %g: empty output" % t)
print("no Target:", caught.errors)
ok.check(len(caught.errors) == 1 and "needs a Target" in caught.errors[0] and "PointMorph(Input=" in caught.errors[0],
         "no Target: one error naming what to pick (%d)" % len(caught.errors))
Delete(m4)
ok.check(np.array_equal(pmt.points_of(src_pd), source), "source points unchanged")
ok.check(np.array_equal(pmt.points_of(tgt_pd), target), "target points unchanged")
ok.exit()
