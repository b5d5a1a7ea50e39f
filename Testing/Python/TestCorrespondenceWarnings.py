"""Point Correspondence never fails silently (docs/Correspondence.md, "When the map is wrong"): every
pose pair of ../shared/data (horse_ref -> horse-01, -03, -08; cat-reference -> cat-01, -05, -07; SMPL man
-> woman), the target resampled at 9000 points and shuffled, in its own frame and turned at random,
without landmarks. Where the map's mean error exceeds 5% of the diagonal the filter warns, naming
LandmarkPairs; where it is within 2.5% it does not. The quality fields (TargetToOutput99,
TargetToOutputMax, MapStretchMedian, the MapStretch array) are there, and RigidTransform is a similarity."""
import os
import sys

import numpy as np
from paraview.simple import *  # noqa: F401,F403
from scipy.spatial.transform import Rotation
from vtkmodules.util import numpy_support

import pointmorph_testing as pmt

pmt.load_plugin(globals())
ok = pmt.Checker()
data = sys.argv[1] if len(sys.argv) > 1 else os.path.join(pmt.SOURCE_DIR, "..", "shared", "data")
PAIRS = [("horse/horse_ref.obj", "horse/horse-%s.obj" % k) for k in ("01", "03", "08")] + \
    [("cat/cat-reference.obj", "cat/cat-%s.obj" % k) for k in ("01", "05", "07")] + \
    [("human/human_man.obj", "human/human_woman.obj")]
pmt.require_data(*[os.path.join(data, f) for pair in PAIRS for f in pair])

warned_wrong = 0
for source_file, target_file in PAIRS:
    src = OpenDataFile(os.path.join(data, source_file))
    target_pd = servermanager.Fetch(OpenDataFile(os.path.join(data, target_file)))
    truth0 = pmt.points_of(target_pd)
    diag = pmt.diagonal(truth0)
    for turn in (0, 1):
        sampled_pd = pmt.resample_surface(target_pd, 9000, 11 + turn)
        truth = truth0
        if turn:
            Q = Rotation.random(random_state=turn).as_matrix()
            sampled_pd.GetPoints().SetData(
                numpy_support.numpy_to_vtk(np.ascontiguousarray(pmt.points_of(sampled_pd) @ Q.T), deep=1))
            normals = sampled_pd.GetPointData().GetArray("Normals")
            turned = numpy_support.vtk_to_numpy(normals) @ Q.T
            normals.DeepCopy(numpy_support.numpy_to_vtk(np.ascontiguousarray(turned), deep=1))
            truth = truth0 @ Q.T
        pc = PointCorrespondence(Input=src, Target=pmt.producer(sampled_pd))
        caught = pmt.ErrorCatcher(pc.GetClientSideObject())
        out = servermanager.Fetch(pc)
        x = pmt.points_of(out)
        error = np.linalg.norm(x - truth, axis=1).mean() / diag
        fields = {n: pmt.field_value(out, n) for n in ("TargetToOutput99", "TargetToOutputMax", "MapStretchMedian", "Implausibility")}
        said = [w for w in caught.warnings if "LandmarkPairs" in w]
        label = "%s -> %s%s" % (os.path.basename(source_file), os.path.basename(target_file), ", turned" if turn else "")
        print("%s: mean error %.2f%% of the diagonal; far tail %.2f%% (max %.2f%%), map stretch %.3f, implausibility %.2f; %d warning(s)" % (
            label, 100 * error, 100 * fields["TargetToOutput99"], 100 * fields["TargetToOutputMax"],
            fields["MapStretchMedian"], fields["Implausibility"], len(said)))
        ok.check(not caught.errors, "%s: no error" % label)
        ok.check(all(v is not None and np.isfinite(v) for v in fields.values()), "%s: the quality fields" % label)
        ok.check(fields["TargetToOutput99"] <= fields["TargetToOutputMax"], "%s: the 99th percentile is at most the largest" % label)
        stretch = pmt.point_array(out, "MapStretch")
        ok.check(stretch is not None and stretch.shape[0] == x.shape[0] and abs(np.sort(stretch)[len(stretch) // 2] - fields["MapStretchMedian"]) < 1e-12,
                 "%s: MapStretch per point, its median in the field data" % label)
        m = np.array(out.GetFieldData().GetArray("RigidTransform").GetTuple(0)).reshape(4, 4)
        sR = m[:3, :3]
        s = np.cbrt(np.linalg.det(sR))
        ok.check(s > 0 and np.abs(sR.T @ sR - s * s * np.eye(3)).max() < 1e-9 * s * s and np.allclose(m[3], [0, 0, 0, 1]),
                 "%s: RigidTransform is a similarity (scale %.3f)" % (label, s))
        if "horse" in source_file or "human" in source_file:
            # The intrinsic placement: every horse pose and the human pair land on the right map
            # (measured 2.0-4.3% and 0.3%; the horses were 46-48% off before, head to tail, but for horse-08).
            ok.check(error < 0.06, "%s: the right global map (%.1f%% off)" % (label, 100 * error))
        if error > 0.05:
            warned_wrong += 1 if said else 0
            ok.check(len(said) >= 1, "%s: a map %.1f%% off warns" % (label, 100 * error))
        elif error < 0.025:
            ok.check(not said, "%s: a map %.1f%% off does not warn" % (label, 100 * error))
        Delete(pc)
print("maps off by more than 5%% that warned: %d" % warned_wrong)

# The global choice (PlacementsTried): horse_ref -> horse-01 (rearing) in its own frame. The intrinsic
# placement alone (PlacementsTried 1) finds the map (measured 3.23% of the diagonal); none of the
# principal-axis placements does (the rigid residual's own choice: head to tail, 47.9%), so the default
# keeps the intrinsic one (GlobalCandidate 0).
src = OpenDataFile(os.path.join(data, "horse/horse_ref.obj"))
target_pd = servermanager.Fetch(OpenDataFile(os.path.join(data, "horse/horse-01.obj")))
truth = pmt.points_of(target_pd)
diag = pmt.diagonal(truth)
sampled = pmt.producer(pmt.resample_surface(target_pd, 9000, 11))
errors, chosen = {}, {}
for tried in (1, 4):
    pc = PointCorrespondence(Input=src, Target=sampled, PlacementsTried=tried)
    out = servermanager.Fetch(pc)
    errors[tried] = np.linalg.norm(pmt.points_of(out) - truth, axis=1).mean() / diag
    chosen[tried] = pmt.field_value(out, "GlobalCandidate")
    agreement = pmt.field_value(out, "IntrinsicAgreement")
    ok.check(agreement is not None and 0.05 < agreement <= 1.0,
             "horse-01, PlacementsTried %d: IntrinsicAgreement %s (measured 0.18-0.20)" % (tried, agreement))
    print("horse-01, PlacementsTried %d: mean error %.2f%%, GlobalCandidate %s" % (
        tried, 100 * errors[tried], chosen[tried]))
    Delete(pc)
ok.check(errors[1] < 0.06 and errors[4] < 0.06 and chosen[4] == 0,
         "horse-01: the intrinsic placement finds the map alone (%.1f%%) and among four (%.1f%%, GlobalCandidate %s)"
         % (100 * errors[1], 100 * errors[4], chosen[4]))
ok.exit()
