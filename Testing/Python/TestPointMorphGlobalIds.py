"""Correspondence by global point ids (issue 12): a source read whole from a two-piece .pvtp comes in
piece order, not in the order its correspondence was written against. Its GlobalIds name the points
whatever that order, so
- a Target correspondence array names the Input's GLOBAL ids (not its merged indices), and
- two inputs that both carry GlobalIds (no array) pair the points with equal global ids.
The bar 40 x 8 bent into the half cylinder (320 points, all nodes) is split into two shuffled pieces;
t = 1 must land each merged source point on the half-cylinder point of its own global id (1e-12 of the
diagonal: the endpoint is exact), t = 0 on itself, and t = 0.5 on the same shape as the unsplit morph.
Before this, the ids were read as merged indices and the bar was pulled onto the wrong points."""
import os
import tempfile

import numpy as np
from paraview.simple import *  # noqa: F401,F403

import pointmorph_testing as pmt

pmt.load_plugin(globals())
ok = pmt.Checker()
TOL = 1e-12  # endpoint round-off, as TestPointMorphBar (measured 1.6e-15 RMS there)

workdir = tempfile.mkdtemp(prefix="pointmorph-globalids-")
# Jittered, so that the morph of the reordered source is the same problem, equal to round-off.
bar, cyl = pmt.jittered_bar_pair()
n = bar.shape[0]
diag = pmt.diagonal(bar)


def cloud(points, global_ids=None, extra=None):
    """Points with one vertex cell each, optional GlobalIds attribute and extra int arrays."""
    return pmt.point_set(points, global_ids=global_ids, arrays=extra)


def write_pieces(points, perm, name):
    """Two .vtp pieces (perm's first and second part, with global id = original index) and the .pvtp
    that names them; returns the .pvtp path."""
    half = len(perm) // 2
    return pmt.write_pvtp(os.path.join(workdir, name + ".pvtp"),
                          [cloud(points[ids], global_ids=ids) for ids in (perm[:half], perm[half:])])


rng = np.random.default_rng(5)
perm = rng.permutation(n)
src = XMLPartitionedPolydataReader(FileName=[write_pieces(bar, perm, "bar")])
merged = servermanager.Fetch(src)
merged_ids = pmt.point_array(merged, "GlobalIds").astype(np.int64)
ok.check(merged.GetPointData().GetGlobalIds() is not None, "the merged source keeps its GlobalIds attribute")
ok.check(np.array_equal(merged_ids, perm), "the source is merged in piece order (its global ids are perm)")
ok.check(np.abs(pmt.points_of(merged) - bar[merged_ids]).max() == 0.0, "merged points are the bar's")
# By index the merged source would be paired with the wrong half-cylinder points:
wrong = np.linalg.norm(cyl - cyl[merged_ids], axis=1).mean() / diag
ok.check(wrong > 0.1, "pairing by merged index would be wrong (mean %.3f of the diagonal)" % wrong)

# The unsplit morph (source and target in the original order, by index): the shape to reproduce. The
# fixed model (every point a node) does not depend on the point order; the default automatic model
# starts from 128 nodes clustered in point order, and the reordered source then ends 1.6e-5 of the
# diagonal from it (within its Tolerance 1e-3): the equality to round-off needs the fixed model.
FIXED = 2048
whole = PointMorph(Input=pmt.producer(cloud(bar)), Target=pmt.producer(cloud(cyl)), NumberOfNodes=FIXED)
reference = pmt.points_of(pmt.fetch(whole, 0.5))

cases = [
    ("correspondence array naming global ids",
     pmt.producer(cloud(cyl, extra={"SourceId": np.arange(n)})), "SourceId"),
    ("both inputs with GlobalIds, no array",
     XMLPartitionedPolydataReader(FileName=[write_pieces(cyl, rng.permutation(n), "cylinder")]), ""),
]
for label, target, array in cases:
    morph = PointMorph(Input=src, Target=target, CorrespondenceArrayName=array, NumberOfNodes=FIXED)
    errors = pmt.ErrorCatcher(morph.GetClientSideObject())
    d1 = pmt.fetch(morph, 1.0)
    p1 = pmt.points_of(d1) if d1.GetNumberOfPoints() else np.zeros((0, 3))
    if not ok.check(p1.shape[0] == n, "%s: t = 1 has %d points (errors: %s)" % (label, p1.shape[0], errors.errors)):
        continue
    e1 = np.linalg.norm(p1 - cyl[merged_ids], axis=1).max() / diag
    ok.check(e1 < TOL, "%s: t = 1 lands on the points of the same global id (max %.2e of the diagonal)"
             % (label, e1))
    e0 = np.abs(pmt.points_of(pmt.fetch(morph, 0.0)) - bar[merged_ids]).max() / diag
    ok.check(e0 < TOL, "%s: t = 0 is the source (max %.2e)" % (label, e0))
    # Same problem in another point order: equal up to the order of sums (measured 8.2e-14).
    p5 = pmt.points_of(pmt.fetch(morph, 0.5))
    e5 = np.linalg.norm(p5 - reference[merged_ids], axis=1).max() / diag
    print("%s: t = 0.5 differs from the unsplit morph by %.2e of the diagonal" % (label, e5))
    ok.check(e5 < 1e-12, "%s: t = 0.5 is the unsplit morph's shape (max %.2e of the diagonal)" % (label, e5))

# A correspondence array written against merged indices, while the Input has GlobalIds 0..n-1 in
# another order: still read as global ids (an id outside them is an error naming the reason).
bad = PointMorph(Input=src, Target=pmt.producer(cloud(cyl, extra={"SourceId": np.arange(n) + n})),
                 CorrespondenceArrayName="SourceId")
errors = pmt.ErrorCatcher(bad.GetClientSideObject())
d = pmt.fetch(bad, 0.5)
ok.check(d.GetNumberOfPoints() == 0, "ids that are no global id of the Input: empty output")
ok.check(any("not a global id of the Input" in m for m in errors.errors),
         "the error says the ids name global ids: %s" % errors.errors)
ok.exit()
