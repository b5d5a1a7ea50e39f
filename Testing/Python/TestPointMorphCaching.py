"""What invalidates what: a change of time re-uses the plan (few or no solves); a new target, a new
material and new geometry options each give a new, correct frame; editing the source in place is
noticed; an abort from a progress observer stops the computation with an empty output, and the next
request works."""
import numpy as np
from paraview.simple import *  # noqa: F401,F403
from vtkmodules.vtkCommonCore import vtkCommand

import pointmorph_testing as pmt

pmt.load_plugin(globals())
ok = pmt.Checker()

src_pd, tgt_pd, source, target, src, tgt = pmt.bar_pair()
diag = pmt.diagonal(source)
morph = PointMorph(Input=src, Target=tgt)
vtk_filter = morph.GetClientSideObject()

# Endpoints: a converged t = 1 lands at 1e-15 of the diagonal (measured 6.9e-16 .. 1.8e-15 below);
# 1e-12 is the round-off floor with room for another summation order.
CONVERGED = 1e-12
d = pmt.fetch(morph, 1.0)
err = pmt.rms(pmt.points_of(d), target) / diag
ok.check(err < CONVERGED, "t = 1 reaches the target (RMS %.1e)" % err)
for t in (0.5, 0.37):
    d = pmt.fetch(morph, t)
    solves = pmt.field_value(d, "Solves")
    # Measured 0: the frame is interpolated from the cached states (the default FrameIterations is 0).
    ok.check(solves == 0, "a new time t = %.2f re-uses the plan and the states: no solve (%s)" % (t, solves))

# a new target: rotate the half cylinder's tips inwards (a different bend)
tgt2 = Transform(Input=tgt)
tgt2.Transform.Scale = [1.0, 1.0, 0.5]
morph.Target = tgt2
target2 = pmt.points_of(pmt.fetch(tgt2, 0.0))
p = pmt.points_of(pmt.fetch(morph, 1.0))
# Measured 2.1e-12: not isometric, the last step stops on its update (below 1e-6 of the diagonal) a little
# before round-off.
ok.check(pmt.rms(p, target2) / diag < 2e-11, "a new target is reached at t = 1 (RMS %.1e)"
         % (pmt.rms(p, target2) / diag))
morph.Target = tgt

# material and geometry options: the frame is recomputed and still lands on the target (without
# detail offsets the node approximant alone carries the surfels: measured 8.4e-6 RMS)
for prop, value, bound in (("Thickness", 0.02, CONVERGED), ("PoissonRatio", 0.0, CONVERGED),
                           ("IncrementalSteps", 7, CONVERGED), ("NeighborhoodSize", 20, CONVERGED),
                           ("NumberOfNodes", 160, CONVERGED), ("DetailOffsets", 0, 8e-5)):
    old = morph.GetPropertyValue(prop)
    morph.SetPropertyWithName(prop, value)
    d = pmt.fetch(morph, 1.0)
    err = pmt.rms(pmt.points_of(d), target) / diag if d.GetNumberOfPoints() else float("inf")
    ok.check(err < bound, "%s = %s: t = 1 reaches the target (RMS %.1e < %.0e)" % (prop, value, err, bound))
    morph.SetPropertyWithName(prop, old)

# the source edited in place (same object, points modified) is noticed
before = pmt.points_of(pmt.fetch(morph, 0.0)).copy()
src_pd.GetPoints().SetPoint(0, -0.05, 0.0, 0.0)
src_pd.GetPoints().Modified()
src_pd.Modified()
src.MarkModified(src)
after = pmt.points_of(pmt.fetch(morph, 0.0))
ok.check(abs(after[0, 0] + 0.05) < 1e-12, "an in-place edit of the source reaches t = 0")
src_pd.GetPoints().SetPoint(0, *source[0])
src_pd.GetPoints().Modified()
src_pd.Modified()
src.MarkModified(src)

pmt.fetch(morph, 0.6)  # rebuild for the restored source

# a material change re-uses the plan and the target forms: progress stays in the frame stage
# (the filter maps plan building to progress 0-0.5, the target to 0.5-0.6, the frame to 0.6-1)
values = []
tag = vtk_filter.AddObserver(vtkCommand.ProgressEvent, lambda o, e: values.append(o.GetProgress()))
morph.YoungsModulus = 2.0
pmt.fetch(morph, 0.6)
vtk_filter.RemoveObserver(tag)
inside = [v for v in values if 0.0 < v < 0.6]
print("progress values after a material change:", ["%.2f" % v for v in values])
ok.check(values and not inside, "a material change does not rebuild the plan or the target forms")
morph.YoungsModulus = 1.0

# abort from a progress observer
state = {"progress": 0}


def abort(obj, event):
    state["progress"] += 1
    obj.SetAbortExecute(1)


tag = vtk_filter.AddObserver(vtkCommand.ProgressEvent, abort)
catcher = pmt.ErrorCatcher(vtk_filter)
morph.Thickness = 0.015  # something to recompute
d = pmt.fetch(morph, 0.6)
vtk_filter.RemoveObserver(tag)
vtk_filter.SetAbortExecute(0)
ok.check(state["progress"] > 0, "progress is reported (%d events)" % state["progress"])
ok.check(d.GetNumberOfPoints() == 0, "an aborted request gives an empty output")
ok.check(any("cancel" in w.lower() for w in catcher.warnings),
         "the abort is reported as a cancellation (%s)" % catcher.warnings)
ok.check(not catcher.errors, "the abort is not reported as an error (%s)" % catcher.errors)
morph.Thickness = 0.0
d = pmt.fetch(morph, 0.6)
ok.check(d.GetNumberOfPoints() == 320, "the next request after an abort works")
ok.exit()
