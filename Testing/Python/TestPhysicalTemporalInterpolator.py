"""Physical Temporal Interpolator (issue 26) on series whose exact in-betweens are known.

A strip (40 x 8 on 1 x 0.2) bent isometrically about the y axis by 0, 100 and 120 degrees, written as a
.pvd series at times 0, 1, 2 (and at the non-uniform times 0, 1.5, 2), read by ParaView's PVD reader:
- at every keyframe time the output is that keyframe (to round-off);
- every frame at t = 0.05 .. 1.95 is an isometric arc: within 1e-3 of the diagonal of the exact arc of
  its own bend angle (after the least-squares alignment);
- the bend angle's rate is continuous through the middle keyframe: its one-sided rates (second-order
  differences) differ by at most 5% (a chain of two-shape morphs turns at 100 then 20 degrees per unit
  time; measured 0.06% on both series, at 59.9 and 46.7 degrees per unit time, the parabolas' 60 and
  46.7), and with ResampleFactor 4 the output has 4 steps per interval.
The set-up reports progress. Bad input: a non-temporal input, one time step and point counts that
differ each give one clear error and an empty output."""
import math
import os
import tempfile

import numpy as np
from paraview import servermanager, simple
from vtkmodules.util import numpy_support

import pointmorph_testing as pmt

pmt.load_plugin(vars(simple))
ok = pmt.Checker()
NU, NV, LENGTH = pmt.STRIP_NU, pmt.STRIP_NV, 1.0
flat = pmt.flat_strip()
diag = pmt.diagonal(flat)
bent = pmt.bent_strip
write_series = pmt.write_series


def angle_of(xyz):
    """The bend angle of an arc of the strip: the angle between its first and last chords along a row,
    scaled by (NU - 1) / (NU - 2) (on an exact arc the chords are the tangents at their midpoints)."""
    row = xyz[:NU]
    a, b = row[1] - row[0], row[-1] - row[-2]
    c = np.dot(a, b) / np.linalg.norm(a) / np.linalg.norm(b)
    return math.degrees(math.acos(max(-1.0, min(1.0, c)))) * (NU - 1) / (NU - 2)


def max_after_alignment(a, b):
    ca, cb = a.mean(axis=0), b.mean(axis=0)
    u, _, vt = np.linalg.svd((a - ca).T @ (b - cb))
    d = np.sign(np.linalg.det(u @ vt))
    r = u @ np.diag([1, 1, d]) @ vt
    return float(np.linalg.norm((a - ca) @ r - (b - cb), axis=1).max())


def frame(proxy, t):
    return numpy_support.vtk_to_numpy(pmt.fetch(proxy, t).GetPoints().GetData()).astype(float)


root = tempfile.mkdtemp(prefix="pointmorph-series-")
for label, times in (("uniform", (0.0, 1.0, 2.0)), ("non-uniform", (0.0, 1.5, 2.0))):
    keys = [bent(0.0), bent(100.0), bent(120.0)]
    reader = simple.PVDReader(FileName=write_series(os.path.join(root, label), list(zip(times, keys))))
    series = simple.PhysicalTemporalInterpolator(Input=reader)
    # The first frame solves both segments and reports progress on the way, never backwards.
    progress = pmt.ProgressRecorder(series.GetClientSideObject())
    series.UpdatePipeline(0.5 * (times[0] + times[1]))
    inside = progress.inside()
    ok.check(len(inside) >= 4 and all(b >= a for a, b in zip(inside, inside[1:])),
             "%s: the set-up reports progress, never backwards (%d values in (0, 1))" % (label, len(inside)))
    progress.remove()
    # Keyframes exact.
    worst_key = max(np.abs(frame(series, t) - key).max() for t, key in zip(times, keys)) / diag
    ok.check(worst_key < 1e-12, "%s: the output at the keyframe times is the keyframes (largest "
             "difference %.1e of the diagonal)" % (label, worst_key))
    # Every frame an arc of its own angle.
    worst_arc, angles = 0.0, []
    for t in np.linspace(times[0] + 0.05, times[-1] - 0.05, 20):
        x = frame(series, t)
        a = angle_of(x)
        angles.append(a)
        worst_arc = max(worst_arc, max_after_alignment(x, bent(a)) / diag)
    # Measured 7.6e-5.
    ok.check(worst_arc < 1e-3, "%s: every frame is an isometric arc, within %.1e of the diagonal of the "
             "exact arc of its angle (bound 1e-3)" % (label, worst_arc))
    ok.check(all(b >= a - 1e-6 for a, b in zip(angles, angles[1:])),
             "%s: the bend grows monotonically (%.1f to %.1f degrees)" % (label, angles[0], angles[-1]))
    # The rate through the middle keyframe: second-order one-sided differences.
    tm, h = times[1], 0.01
    th = {d: angle_of(frame(series, tm + d * h)) for d in (-2, -1, 0, 1, 2)}
    left = (3 * th[0] - 4 * th[-1] + th[-2]) / (2 * h)
    right = (-3 * th[0] + 4 * th[1] - th[2]) / (2 * h)
    jump = abs(left - right) / max(abs(left), abs(right))
    ok.check(jump <= 0.05, "%s: the bend rate through t = %g is %.2f then %.2f degrees per unit time "
             "(jump %.2f%%, bound 5%%)" % (label, tm, left, right, 100 * jump))
    series.ResampleFactor = 4
    series.UpdatePipelineInformation()
    steps = list(series.TimestepValues)
    ok.check(len(steps) == 9 and abs(steps[0] - times[0]) < 1e-12 and abs(steps[-1] - times[-1]) < 1e-12,
             "%s: ResampleFactor 4 gives 9 time steps from %g to %g" % (label, times[0], times[-1]))
    simple.Delete(series)
    simple.Delete(reader)


def expect_error(label, source, words):
    series = simple.PhysicalTemporalInterpolator(Input=source)
    catcher = pmt.ErrorCatcher(series.GetClientSideObject())
    series.UpdatePipeline(0.0)
    text = " ".join(catcher.errors)
    out = servermanager.Fetch(series)
    ok.check(len(catcher.errors) == 1 and all(w in text for w in words) and out.GetNumberOfPoints() == 0,
             "%s: one error naming %s, an empty output (%r)" % (label, ", ".join(words), text[:160]))
    simple.Delete(series)


single = pmt.write_vtp(pmt.grid_polydata(flat, NU, NV), os.path.join(root, "single.vtp"))
expect_error("a non-temporal input", simple.XMLPolyDataReader(FileName=[single]), ["not temporal", "two or more"])
expect_error("one time step", simple.PVDReader(FileName=write_series(os.path.join(root, "one"), [(0.0, flat)])),
             ["one time step", "two or more"])
short = pmt.bar_points(NU - 1, NV, LENGTH, 0.2)
expect_error("point counts that differ",
             simple.PVDReader(FileName=write_series(os.path.join(root, "counts"), [(0.0, flat), (1.0, short)])),
             ["312", "320", "same points"])
ok.exit()
