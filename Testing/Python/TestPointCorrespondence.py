"""Point Correspondence through the plugin (issue 11): SMPL man -> an independent resampling of the
SMPL woman (8000 points drawn on her triangles, shuffled): the output has the man's 6890 points and
13776 triangles and lies within 0.5% of the diagonal of the woman's true vertices; PointMorph(Input=man,
Target=PointCorrespondence(Input=man, Target=resampled)) runs and lands on it at t = 1. Bad input
(landmark ids out of range or repeated, NaN, too few target points) gives an error and an empty
output, and leaves the inputs untouched."""
import os

import numpy as np
from paraview.simple import *  # noqa: F401,F403
from vtkmodules.util import numpy_support

import pointmorph_testing as pmt

pmt.load_plugin(globals())
ok = pmt.Checker()

man_file = os.path.join(pmt.DATA_DIR, "human_man.obj")
woman_file = os.path.join(pmt.DATA_DIR, "human_woman.obj")
pmt.require_data(man_file, woman_file)
man = OpenDataFile(man_file)
woman_pd = servermanager.Fetch(OpenDataFile(woman_file))
truth = pmt.points_of(woman_pd)
diag = pmt.diagonal(truth)
sampled_pd = pmt.resample_surface(woman_pd, 8000, 11)
sampled = pmt.producer(sampled_pd)
sampled_before = pmt.points_of(sampled_pd).copy()


def mean_error(output):
    """Mean distance of the output points to the woman's true vertices, over her diagonal."""
    return float(np.mean(np.linalg.norm(pmt.points_of(output) - truth, axis=1))) / diag


corr = PointCorrespondence(Input=man, Target=sampled)
progress = pmt.ProgressRecorder(corr.GetClientSideObject())
out = pmt.fetch(corr, 0.0)
p = pmt.points_of(out)
ok.check(out.GetNumberOfPoints() == 6890 and out.GetNumberOfPolys() == 13776,
         "the man's 6890 points and 13776 triangles (%d, %d)" % (out.GetNumberOfPoints(), out.GetNumberOfPolys()))
error = mean_error(out)
residual = pmt.field_value(out, "MeanResidual")
coverage = pmt.field_value(out, "TargetCoverage")
print("mean error %.4g of the diagonal, MeanResidual %s, TargetCoverage %s" % (error, residual, coverage))
# 0.005 is the bound (the Core test measures 0.0027 on the same draw size).
ok.check(error <= 0.005, "mean error to the true places at most 0.5%% of the diagonal (%.4g)" % error)
ok.check(coverage is not None and coverage > 0.99, "TargetCoverage above 0.99 (%s)" % coverage)
ok.check(residual is not None and residual < 1e-3, "MeanResidual below 1e-3 (%s)" % residual)
# Folds found and smoothed out: a count of points; on two bodies in one pose a few (measured 18 of 6890).
folded = pmt.field_value(out, "FoldedPoints")
ok.check(folded is not None and folded == int(folded) and 0 <= folded <= 0.01 * 6890,
         "FoldedPoints is a count below 1%% of the points (%s)" % folded)
dist = pmt.point_array(out, "TargetDistance")
nearest = pmt.point_array(out, "NearestTargetId")
ok.check(dist is not None and len(dist) == 6890 and np.all(dist >= 0), "TargetDistance per point")
ok.check(nearest is not None and nearest.min() >= 0 and nearest.max() < 8000, "NearestTargetId in 0 .. 7999")
ok.check(len(progress.inside()) > 0, "progress is reported (%d values)" % len(progress.inside()))
ok.check(np.array_equal(pmt.points_of(sampled_pd), sampled_before), "the Target is untouched")

morph = PointMorph(Input=man, Target=corr)
end = pmt.points_of(pmt.fetch(morph, 1.0))
mid = pmt.points_of(pmt.fetch(morph, 0.5))
landing = np.linalg.norm(end - p, axis=1) / diag
print("PointMorph at t = 1: mean %.2e, max %.2e of the diagonal from the correspondence"
      % (landing.mean(), landing.max()))
# Round-off floor, as in TestPointMorphHuman (measured: max 2.6e-14). Not a formality: with the symmetric
# term kept strong to the end the registered surface had small-scale irregularities the morph reached
# only to 2.9e-3 (its last step stops after 20 extra iterations).
ok.check(landing.max() < 1e-12,
         "PointMorph(Input=man, Target=PointCorrespondence(...)) lands on it at t = 1 (max %.2e)" % landing.max())
ok.check(np.isfinite(mid).all() and len(mid) == 6890, "the morph's t = 0.5 is finite")
Delete(morph)


def expect_error(label, proxy, words):
    catcher = pmt.ErrorCatcher(proxy.GetClientSideObject())
    d = pmt.fetch(proxy, 0.0)
    text = " ".join(catcher.errors)
    print("   message:", text.strip().splitlines()[-1] if text.strip() else "(none)")
    ok.check(d.GetNumberOfPoints() == 0, "%s: empty output (%d points)" % (label, d.GetNumberOfPoints()))
    for w in words:
        ok.check(w.lower() in text.lower(), "%s: the message mentions '%s'" % (label, w))


corr.LandmarkPairs = [0, 0, 6890, 5]
expect_error("source id out of range", corr, ["landmark pair 1", "6890", "Input"])
corr.LandmarkPairs = [0, 0, 1, 8000]
expect_error("target id out of range", corr, ["landmark pair 1", "8000", "Target"])
corr.LandmarkPairs = [0, 0, 0, 5]
expect_error("repeated source id", corr, ["source id 0", "earlier pair"])
corr.LandmarkPairs = [3, 7, 4, 7]
expect_error("repeated target id", corr, ["target id 7", "earlier pair"])
corr.LandmarkPairs = []

bad = sampled_pd.NewInstance()
bad.DeepCopy(sampled_pd)
xyz = pmt.points_of(bad)
xyz[17, 1] = np.nan
bad.GetPoints().SetData(numpy_support.numpy_to_vtk(xyz, deep=1))
nan_target = PointCorrespondence(Input=man, Target=pmt.producer(bad))
expect_error("NaN in the target", nan_target, ["target", "finite"])
Delete(nan_target)
few = sampled_pd.NewInstance()
few.DeepCopy(sampled_pd)
few.GetPoints().SetNumberOfPoints(10)
few.SetVerts(None)
few.GetPointData().Initialize()
few_target = PointCorrespondence(Input=man, Target=pmt.producer(few))
expect_error("10 target points", few_target, ["10 points", "at least 16"])
Delete(few_target)

# A good input afterwards works again, with landmarks given through the repeatable property.
corr.LandmarkPairs = [int(i) for pair in [(0, int(nearest[0])), (3000, int(nearest[3000]))] for i in pair]
corr.ScaleFromArea = 1
again = pmt.fetch(corr, 0.0)
again_error = mean_error(again)
print("two landmark pairs, ScaleFromArea: mean error %.4g" % again_error)
ok.check(again.GetNumberOfPoints() == 6890, "a good input afterwards (two landmark pairs) works again")
# Measured 0.0034 in the Core benchmark with the area scale; the bound.
ok.check(again_error <= 0.005, "with ScaleFromArea and two landmarks: at most 0.5%% (%.4g)" % again_error)
ok.check(np.array_equal(pmt.points_of(sampled_pd), sampled_before), "the Target is still untouched")

# Poses of one shape: the second, guided pass at the scale of the areas (the Core benchmark: human
# 0.27% with it as without; cat-01 3.8% -> 2.8%).
corr.PosesOfOneShape = 1
poses = pmt.fetch(corr, 0.0)
poses_error = mean_error(poses)
print("PosesOfOneShape: mean error %.4g" % poses_error)
ok.check(poses.GetNumberOfPoints() == 6890, "PosesOfOneShape gives the Input's point count")
ok.check(poses_error <= 0.005, "with PosesOfOneShape: at most 0.5%% (%.4g)" % poses_error)

# Symmetric Flip: the man's left and right swapped (Core's Registration.SymmetricFlip measures the
# mirrored truth: 0.32%); here the plumbing: far from the truth (measured 23.6%), and an Input without
# mirror symmetry (the sampled woman as a point cloud has one; a cut-off half of the man has none) is
# an error with an empty output.
corr.PosesOfOneShape = 0
corr.LandmarkPairs = []
corr.ScaleFromArea = 0
corr.SymmetricFlip = 1
flipped_error = mean_error(pmt.fetch(corr, 0.0))
print("SymmetricFlip: mean error %.4g from the unflipped truth" % flipped_error)
ok.check(flipped_error > 0.05, "SymmetricFlip swaps left and right: %.3g of the diagonal from the truth" % flipped_error)
man_pd = servermanager.Fetch(man)
xyz = pmt.points_of(man_pd)
half_pd = pmt.point_set(xyz[xyz[:, 0] > 0.05])
half = PointCorrespondence(Input=pmt.producer(half_pd), Target=sampled, SymmetricFlip=1)
expect_error("SymmetricFlip on an Input without mirror symmetry", half, ["mirror images", "point spacings"])
Delete(half)
ok.exit()
