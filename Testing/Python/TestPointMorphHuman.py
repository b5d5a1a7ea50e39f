"""SMPL man -> SMPL woman (Data/, 6890 points, 13776 triangles, loaded with the OBJ reader):
t = 0 equals the man and t = 1 the woman to round-off (1e-12 of the bounding-box diagonal); the
triangles come through; a second time is served from the cached plan without a solve."""
import os
import time

import numpy as np
from paraview.simple import *  # noqa: F401,F403

import pointmorph_testing as pmt

pmt.load_plugin(globals())
ok = pmt.Checker()
# Round-off floor: measured 1.1e-15 (t = 1, max, converged) and 2.4e-17 (t = 0) of the diagonal; 1e-12
# leaves room for another summation order.
TOL = 1e-12

man_file = os.path.join(pmt.DATA_DIR, "human_man.obj")
woman_file = os.path.join(pmt.DATA_DIR, "human_woman.obj")
pmt.require_data(man_file, woman_file)
man = OpenDataFile(man_file)
woman = OpenDataFile(woman_file)
morph = PointMorph(Input=man, Target=woman)
progress = pmt.ProgressRecorder(morph.GetClientSideObject())
source = pmt.points_of(servermanager.Fetch(man))
target = pmt.points_of(servermanager.Fetch(woman))
diag = pmt.diagonal(source)

start = time.time()
d1 = pmt.fetch(morph, 1.0)
first = time.time() - start
p1 = pmt.points_of(d1)
ok.check(d1.GetNumberOfPoints() == 6890 and d1.GetNumberOfPolys() == 13776,
         "6890 points and 13776 triangles (%d, %d)" % (d1.GetNumberOfPoints(), d1.GetNumberOfPolys()))
rms1 = pmt.rms(p1, target) / diag
max1 = np.linalg.norm(p1 - target, axis=1).max() / diag
print("t = 1 after %.2f s: RMS %.2e, max %.2e of the diagonal" % (first, rms1, max1))
ok.check(max1 < TOL, "t = 1 equals the woman within 1e-12 of the diagonal (max %.2e)" % max1)
ok.check(len(progress.inside(0.6, 1.0)) > 0, "the first request runs the continuation")

start = time.time()
d0 = pmt.fetch(morph, 0.0)
err0 = np.linalg.norm(pmt.points_of(d0) - source, axis=1).max() / diag
print("t = 0 after %.3f s" % (time.time() - start))
ok.check(err0 < TOL, "t = 0 equals the man within 1e-12 of the diagonal (max %.2e)" % err0)

progress.clear()
start = time.time()
d = pmt.fetch(morph, 0.37)
elapsed = time.time() - start
p = pmt.points_of(d)
print("t = 0.37 after %.3f s, %s solve(s)" % (elapsed, pmt.field_value(d, "Solves")))
ok.check(np.isfinite(p).all(), "t = 0.37 is finite")
# (How fast is the benchmark's business: here, that the cached states serve the new time.)
solves = pmt.field_value(d, "Solves")
# The first time between the ends builds the fine level once (its progress: the frame's last 5%, from
# 0.6 + 0.4 x 0.95 = 0.98); no plan, target or continuation stage runs.
ok.check(progress.values and not progress.inside(0.0, 0.98 - 1e-9),
         "a new time reuses the plan and the cached states: no stage but the fine level's runs (progress %s)"
         % progress.values)
ok.check(solves == 0, "a new time costs no solve (%s)" % solves)
progress.clear()
pmt.fetch(morph, 0.61)
ok.check(progress.values and not progress.inside(),
         "another new time: no stage runs at all (progress %s)" % progress.values)
progress.remove()
for name in ("StretchingEnergy", "BendingEnergy", "ResidualEnergy"):
    a = pmt.point_array(d, name)
    ok.check(a is not None and np.isfinite(a).all() and a.min() >= 0, "%s finite, >= 0" % name)
# the in-between lies between the two bodies: its height is between theirs
h = lambda xyz: xyz[:, 1].max() - xyz[:, 1].min()
ok.check(min(h(source), h(target)) - 1e-9 <= h(p) <= max(h(source), h(target)) + 1e-9,
         "height at t = 0.37 (%.4f) between the man's (%.4f) and the woman's (%.4f)"
         % (h(p), h(source), h(target)))
ok.exit()
