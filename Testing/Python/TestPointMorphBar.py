"""Bar 40 x 8 on 1.0 x 0.2 bent into a half cylinder (docs/Design.md section 5): t = 0 is the source and
t = 1 the target to round-off (1e-12 of the bounding-box diagonal); an arbitrary t (0.37) gives finite
arrays and non-negative energies; after the first request has paid for the continuation, a repeated t
is served from the cached states without a solve; energy totals are in field data."""
import builtins
import tempfile

import numpy as np
from paraview.simple import *  # noqa: F401,F403

import pointmorph_testing as pmt

pmt.load_plugin(globals())
ok = pmt.Checker()
# Round-off floor: measured 2.7e-17 (t = 0, max) and 1.6e-15 RMS / 5.8e-15 max (t = 1, converged) of the
# diagonal; 1e-12 leaves room for another summation order.
TOL = 1e-12

workdir = tempfile.mkdtemp(prefix="pointmorph-bar-")
src_file, tgt_file = pmt.bar_pair_files(workdir)
src = XMLPolyDataReader(FileName=[src_file])
tgt = XMLPolyDataReader(FileName=[tgt_file])
# The fixed model (2048 nodes: every point here), whose measured figures the checks below hold; the
# default, the automatic model, is checked at the end.
morph = PointMorph(Input=src, Target=tgt, NumberOfNodes=2048)
progress = pmt.ProgressRecorder(morph.GetClientSideObject())

source = pmt.points_of(servermanager.Fetch(src))
target = pmt.points_of(servermanager.Fetch(tgt))
diag = pmt.diagonal(source)
n = source.shape[0]
ok.check(n == 320, "bar has 320 points")

d0 = pmt.fetch(morph, 0.0)
p0 = pmt.points_of(d0)
err0 = np.abs(p0 - source).max() / diag
ok.check(err0 < TOL, "t = 0 equals the source: max error %.2e of the diagonal" % err0)
first = progress.inside(0.6, 1.0)
ok.check(len(first) > 0, "the first request runs the continuation (%d progress values in (0.6, 1))"
         % len(first))
ok.check(d0.GetNumberOfPolys() == 2 * 39 * 7, "triangles passed through (%d)" % d0.GetNumberOfPolys())

d1 = pmt.fetch(morph, 1.0)
p1 = pmt.points_of(d1)
rms1 = pmt.rms(p1, target) / diag
max1 = np.linalg.norm(p1 - target, axis=1).max() / diag
print("t = 1: RMS %.3e, max %.3e of the diagonal" % (rms1, max1))
ok.check(rms1 < TOL, "t = 1 equals the target: RMS error %.2e of the diagonal" % rms1)
ok.check(max1 < TOL, "t = 1 equals the target: max error %.2e of the diagonal" % max1)

d = pmt.fetch(morph, 0.37)
p = pmt.points_of(d)
ok.check(abs(pmt.field_value(d, "MorphTime") - 0.37) < 1e-15, "MorphTime = 0.37")
ok.check(np.isfinite(p).all(), "t = 0.37 positions are finite")
for name, comps in (("Displacement", 3), ("StretchingEnergy", 1), ("BendingEnergy", 1),
                    ("ResidualEnergy", 1)):
    a = pmt.point_array(d, name)
    if ok.check(a is not None, "point array %s exists" % name):
        ok.check(a.shape[0] == n and (a.ndim == 1 if comps == 1 else a.shape[1] == comps),
                 "%s has %d tuples of %d components" % (name, n, comps))
        ok.check(np.isfinite(a).all(), "%s is finite" % name)
        if name != "Displacement":
            ok.check(a.min() >= 0.0, "%s is non-negative (min %.3e)" % (name, a.min()))
disp = pmt.point_array(d, "Displacement")
if disp is not None:
    ok.check(np.abs(disp - (p - source)).max() < 1e-12 * diag, "Displacement = positions - source")
for name in ("TotalStretchingEnergy", "TotalBendingEnergy", "TotalResidualEnergy"):
    v = pmt.field_value(d, name)
    ok.check(v is not None and np.isfinite(v) and v >= 0, "field %s = %s" % (name, v))
bend = pmt.field_value(d, "TotalBendingEnergy")
ok.check(bend is not None and bend > 0, "bending a bar costs bending energy (%s)" % bend)
# the in-between shape is not the linear blend: the centre line keeps its length
mid = pmt.fetch(morph, 0.5)
pm = pmt.points_of(mid).reshape(8, 40, 3)[4]
blend = (0.5 * (source + target)).reshape(8, 40, 3)[4]
length_physical = np.linalg.norm(np.diff(pm, axis=0), axis=1).sum()
length_blend = np.linalg.norm(np.diff(blend, axis=0), axis=1).sum()
print("centre line length at t = 0.5: physical %.7f, linear blend %.4f (rest 1.0)"
      % (length_physical, length_blend))
# Measured 3.3e-4 short (the blend: 10% short): the fine level's edges are chords of the bent bar, and
# their lengths, set linear in t, are a little short of the chords of the arc at t.
ok.check(abs(length_physical - 1.0) < 1e-3, "physical morph keeps the length within 1e-3 (%.1e)"
         % (length_physical - 1.0))
# The shell alone (FineLevel off): measured 3.7e-6 too long.
morph.FineLevel = 0
shell = pmt.points_of(pmt.fetch(morph, 0.5)).reshape(8, 40, 3)[4]
length_shell = np.linalg.norm(np.diff(shell, axis=0), axis=1).sum()
ok.check(abs(length_shell - 1.0) < 4e-5, "the shell alone keeps the length within 4e-5 (%.1e)"
         % (length_shell - 1.0))
morph.FineLevel = 1

# caching: the same t again (after t = 0.5 in between, so the filter executes again) is served from the
# cached states: no plan, no target forms, no continuation (progress only at 0 and 1), no solve
progress.clear()
again = pmt.fetch(morph, 0.37)
solves = pmt.field_value(again, "Solves")
print("repeating t = 0.37: progress values %s, %s solve(s)" % (progress.values, solves))
ok.check(progress.values and not progress.inside(), "repeating t = 0.37 runs no stage (progress %s)"
         % progress.values)
ok.check(solves == 0, "repeating t = 0.37 costs no solve (%s)" % solves)
ok.check(np.array_equal(pmt.points_of(again), p), "repeating t = 0.37 gives the same frame")
# The path's energy ranges in field data (min, 99th percentile over the cached states): the same in
# every frame, not degenerate at t = 0 where every energy is 0, and holding the later frames' energies;
# the log arrays are log10(max(e, 1e-6 x the range's top)).
def field_range(data, name):
    a = data.GetFieldData().GetArray(name)
    return None if a is None or a.GetNumberOfComponents() != 2 else a.GetTuple2(0)


ranges = {}
for t in (0.0, 0.25, 0.5, 0.75, 1.0):
    d = pmt.fetch(morph, t)
    for name in ("StretchingEnergy", "BendingEnergy"):
        r = field_range(d, name + "Range")
        lr = field_range(d, "Log" + name + "Range")
        if not ok.check(r is not None and lr is not None, "t = %g: field data %sRange and Log%sRange"
                        % (t, name, name)):
            continue
        e = pmt.point_array(d, name)
        log_e = pmt.point_array(d, "Log" + name)
        floor = 1e-6 * r[1]
        ranges.setdefault(name, r)
        ok.check(r == ranges[name], "t = %g: %sRange is the path's (%s)" % (t, name, r))
        ok.check(r[0] == 0.0 and r[1] > 0.0, "t = %g: %sRange [%.3g, %.3g] is not degenerate" % (t, name, *r))
        inside = np.mean((e >= r[0]) & (e <= r[1]))
        # Measured: every point inside up to t = 0.5, 94.1% (bending) at t = 1 (its boundary is hottest).
        ok.check(inside > 0.9, "t = %g: %.1f%% of %s inside the range" % (t, 100 * inside, name))
        ok.check(log_e is not None and np.abs(log_e - np.log10(np.maximum(e, floor))).max() < 1e-12,
                 "t = %g: Log%s = log10(max(e, %.2g))" % (t, name, floor))
        ok.check(abs(lr[0] - np.log10(floor)) < 1e-12 and abs(lr[1] - np.log10(r[1])) < 1e-12,
                 "t = %g: Log%sRange = [%.2f, %.2f]" % (t, name, *lr))
        if t == 0.0:
            ok.check(e.max() == 0.0, "t = 0: %s is 0 everywhere" % name)
print("path ranges: %s" % ranges)

# Where the model spent its nodes: SimulationNode is 1 at the plan's nodes (all 320 points here, as
# 2048 nodes are every point up to 2048), and exactly NumberOfNodes of them when it is set.
ok.check(pmt.field_value(again, "EstimatedError") is None, "the fixed model has no EstimatedError")
mask = pmt.point_array(again, "SimulationNode")
ok.check(mask is not None and int(mask.sum()) == n, "SimulationNode marks all %d points as nodes (%s)"
         % (n, None if mask is None else int(mask.sum())))
morph.NumberOfNodes = 64
mask = pmt.point_array(pmt.fetch(morph, 0.37), "SimulationNode")
ok.check(mask is not None and int(mask.sum()) == 64 and set(np.unique(mask)) == {0, 1},
         "NumberOfNodes 64: SimulationNode marks 64 points (%s)" % (None if mask is None else int(mask.sum())))
# NumberOfNodes 0: the automatic model chooses the nodes for Tolerance (TestAdaptiveContinuation checks
# the distances); here the plumbing: the mask marks the nodes it kept (128 to 320), EstimatedError is
# in field data, positive and about the tolerance, and t = 1 still lands on the target.
morph.NumberOfNodes = 0
morph.Tolerance = 1e-2
auto = pmt.fetch(morph, 0.37)
mask = pmt.point_array(auto, "SimulationNode")
kept = None if mask is None else int(mask.sum())
ok.check(kept is not None and 128 <= kept <= n, "the automatic model keeps %s nodes" % kept)
est = pmt.field_value(auto, "EstimatedError")
ok.check(est is not None and 1e-5 < est < 3e-2, "the automatic model: EstimatedError %s at Tolerance 1e-2" % est)
end = pmt.points_of(pmt.fetch(morph, 1.0))
ok.check(np.linalg.norm(end - target, axis=1).max() / diag < 1e-6, "the automatic model lands on the target")
# Where the automatic model cannot meet Tolerance it says so: at 1e-5 the loop ends with every point a
# node and frames whose EstimatedError is above it.
caught = pmt.ErrorCatcher(morph.GetClientSideObject())
morph.Tolerance = 1e-5
tight = pmt.fetch(morph, 0.37)
est = pmt.field_value(tight, "EstimatedError")
said = [w for w in caught.warnings if "above Tolerance" in w]
ok.check(est is not None and est > 1e-5 and len(said) == 1 and "every point of the Input" in said[0],
         "Tolerance 1e-5: EstimatedError %s, one warning that names every point as the limit (%r)"
         % (est, said[0][-160:] if said else None))
pmt.fetch(morph, 0.41)
ok.check(len([w for w in caught.warnings if "above Tolerance" in w]) == 1, "said once while scrubbing")
# A Tolerance with the fixed model does nothing: said so.
caught.clear()
morph.NumberOfNodes = 2048
mask = pmt.point_array(pmt.fetch(morph, 0.37), "SimulationNode")
ok.check(any("has no effect with NumberOfNodes = 2048" in w for w in caught.warnings),
         "Tolerance with NumberOfNodes 2048: a warning says it has no effect")
morph.Tolerance = 1e-3
caught.clear()
mask = pmt.point_array(pmt.fetch(morph, 0.38), "SimulationNode")
ok.check(not caught.warnings, "the default Tolerance with the fixed model: no warning")
ok.check(mask is not None and int(mask.sum()) == n, "back to the fixed model: the mask follows the new "
         "plan (%s)" % (None if mask is None else int(mask.sum())))
morph.ComputeEnergies = 0
d = pmt.fetch(morph, 0.37)
ok.check(d.GetPointData().GetArray("BendingEnergy") is None, "ComputeEnergies off: no energy arrays")
ok.check(d.GetPointData().GetArray("Displacement") is not None, "ComputeEnergies off: Displacement")

progress.remove()
Delete(morph)

# The default: the automatic model (NumberOfNodes 0, Tolerance 1e-3). The bend is isometric, so the
# exact frame at t is the bar bent by t x pi (a circular arc of curvature t pi); every frame must lie
# within Tolerance of it (the largest point distance after the best rigid fit, over the diagonal), and
# its EstimatedError too. Measured: 2.3e-4 at t = 0.5, as far as the fixed model with every point a node
# (2.3e-4): the 40 x 8 samples' own error, which no model of these points removes and EstimatedError,
# the distance to the converged path of the model on these points (1.0e-4 there), does not count.
default = PointMorph(Input=src, Target=tgt)
ok.check(default.NumberOfNodes == 0 and abs(default.Tolerance - 1e-3) < 1e-15,
         "the default is the automatic model (NumberOfNodes %s, Tolerance %s)"
         % (default.NumberOfNodes, default.Tolerance))


def exact_bend(t):
    if t == 0.0:
        return source.copy()
    radius = 1.0 / (t * np.pi)
    theta = source[:, 0] / radius
    return np.column_stack([radius * np.sin(theta), source[:, 1], radius * (np.cos(theta) - 1.0)])


def rigid_distance(a, b):
    ca, cb = a.mean(axis=0), b.mean(axis=0)
    u, _, vt = np.linalg.svd((a - ca).T @ (b - cb))
    r = vt.T @ np.diag([1.0, 1.0, np.sign(np.linalg.det(vt.T @ u.T))]) @ u.T
    return np.linalg.norm((a - ca) @ r.T - (b - cb), axis=1).max()


worst, estimate = 0.0, 0.0
for t in (0.1, 0.25, 0.37, 0.5, 0.75, 0.9):
    d = pmt.fetch(default, t)
    worst = max(worst, rigid_distance(pmt.points_of(d), exact_bend(t)) / diag)
    estimate = max(estimate, pmt.field_value(d, "EstimatedError") or 0.0)
print("the default (automatic) model: worst distance to the exact arcs %.2e, largest EstimatedError %.2e"
      % (worst, estimate))
ok.check(worst < 1e-3, "the default model's frames are within Tolerance 1e-3 of the exact arcs (%.2e)" % worst)
ok.check(0.0 < estimate < 1e-3, "its EstimatedError %.2e is within Tolerance" % estimate)
end = pmt.points_of(pmt.fetch(default, 1.0))
ok.check(np.linalg.norm(end - target, axis=1).max() / diag < TOL, "the default model lands on the target")
Delete(default)
ok.exit()
