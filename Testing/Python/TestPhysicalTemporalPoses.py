"""A pose series played as a user plays it: the SMPL man raising his left arm through key poses made by
code (0, 50, 100, 150 degrees at t = 0, 1, 2, 3; Plugin/Scripts/render_series.py writes them as a .pvd),
read by ParaView's PVD reader, Physical Temporal Interpolator with ResampleFactor 4 shown in a render
view and played by the animation scene (Snap To TimeSteps), beside ParaView's Temporal Interpolator.
Checked: 13 time steps; at t = 0, 1, 2, 3 the output is the keyframe (round-off); the hand stays at the
arm's length (at least 0.99 of the source's at every step; measured 0.996) where the Temporal
Interpolator's shortens it (measured 0.907); the hand's angle about the shoulder rises monotonically
and its rate is continuous through t = 1 and 2 (one-sided second-order differences within 5%; measured
0.8% and 0.5%); scrubbing again re-reads no keyframe."""
import os
import tempfile

import numpy as np
from paraview import simple
from vtkmodules.util import numpy_support

import pointmorph_testing as pmt
import render_series

pmt.load_plugin(vars(simple))
pmt.require_data(os.path.join(pmt.DATA_DIR, "human_man.obj"))
ok = pmt.Checker()
root = tempfile.mkdtemp(prefix="pointmorph-poses-")
degrees = [0.0, 50.0, 100.0, 150.0]
reader = simple.PVDReader(FileName=render_series.write_series(root, degrees))
physical = simple.PhysicalTemporalInterpolator(Input=reader, ResampleFactor=4)
linear = simple.TemporalInterpolator(Input=reader, ResampleFactor=4)
view = simple.CreateRenderView()
simple.Show(physical, view)
scene = simple.GetAnimationScene()
scene.UpdateAnimationUsingDataTimeSteps()
scene.PlayMode = "Snap To TimeSteps"
scene.Play()
steps = list(simple.GetTimeKeeper().TimestepValues)
ok.check(len(steps) == 13 and steps[-1] == 3.0 and view.ViewTime == 3.0,
         "the scene played the 13 time steps to t = 3 (%d steps, view at t = %s)" % (len(steps), view.ViewTime))


def points(proxy, t):
    return render_series.points(proxy, t)


keys = [points(reader, float(k)) for k in range(4)]
diag = pmt.diagonal(keys[0])
worst = max(np.abs(points(physical, float(k)) - keys[k]).max() for k in range(4)) / diag
ok.check(worst < 1e-12, "the output at t = 0, 1, 2, 3 is the keyframe (largest difference %.1e)" % worst)
hand = int(keys[0][:, 0].argmax())
lengths, angles, linear_lengths = [], [], []
for t in steps:
    length, angle = render_series.arm(points(physical, t), hand, keys[0])
    lengths.append(length)
    angles.append(angle)
    linear_lengths.append(render_series.arm(points(linear, t), hand, keys[0])[0])
ok.check(min(lengths) >= 0.99 and min(linear_lengths) < 0.95,
         "the arm keeps its length: at least %.3f of the source's (Temporal Interpolator: down to %.3f)"
         % (min(lengths), min(linear_lengths)))
ok.check(all(b > a for a, b in zip(angles, angles[1:])),
         "the hand rises monotonically: %s degrees" % ", ".join("%.1f" % a for a in angles))
# Scrubbing again re-reads no keyframe: the reader does not execute (its keyframes are cached).
executions = []
tag = reader.GetClientSideObject().AddObserver("EndEvent", lambda obj, event: executions.append(1))
for t in reversed(steps):
    points(physical, t + 0.01 if t < 3 else t)
scrubbed = len(executions)
fresh = simple.PhysicalTemporalInterpolator(Input=reader, ResampleFactor=4)  # the control: it must read
fresh.UpdatePipeline(0.5)
reader.GetClientSideObject().RemoveObserver(tag)
ok.check(scrubbed == 0 and len(executions) > scrubbed,
         "scrubbing all 13 steps again (between them) re-read %d keyframes (a new interpolator read %d)"
         % (scrubbed, len(executions) - scrubbed))
simple.Delete(fresh)
h = 0.01
for tm in (1.0, 2.0):
    a = {d: render_series.arm(points(physical, tm + d * h), hand, keys[0])[1] for d in (-2, -1, 0, 1, 2)}
    left = (3 * a[0] - 4 * a[-1] + a[-2]) / (2 * h)
    right = (-3 * a[0] + 4 * a[1] - a[2]) / (2 * h)
    jump = abs(left - right) / max(abs(left), abs(right))
    ok.check(jump <= 0.05, "the hand's angular rate through t = %g: %.1f then %.1f degrees per unit time "
             "(jump %.1f%%, bound 5%%)" % (tm, left, right, 100 * jump))
simple.Delete(view)
ok.exit()
