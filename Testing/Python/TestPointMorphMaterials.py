"""Per-point materials: YoungsModulusScaleArrayName and ThicknessArrayName name Input point arrays.
A flat square morphed into a spherical cap (not developable: every frame must trade stretching against
bending) with one half 100 times stiffer: early in the path the stiff half bends less than the soft
half, and the same pair with the halves swapped mirrors it. A thickness array equal to Thickness
everywhere gives the same frames; a missing, multi-component or non-positive array is an error."""
import numpy as np
from paraview.simple import *  # noqa: F401,F403
from vtkmodules.util import numpy_support

import pointmorph_testing as pmt

pmt.load_plugin(globals())
ok = pmt.Checker()

nu = 31
u = np.linspace(-0.5, 0.5, nu)
xx, yy = np.meshgrid(u, u)
flat = np.column_stack([xx.ravel(), yy.ravel(), np.zeros(xx.size)])
cap = flat.copy()
R = 0.8
cap[:, 2] = np.sqrt(R * R - flat[:, 0] ** 2 - flat[:, 1] ** 2) - R
src_pd = pmt.grid_polydata(flat, nu, nu)
tgt_pd = pmt.grid_polydata(cap, nu, nu)


def add(pd, name, values, components=1):
    a = numpy_support.numpy_to_vtk(np.ascontiguousarray(values, dtype=np.float64), deep=1)
    a.SetName(name)
    pd.GetPointData().AddArray(a)


left = flat[:, 0] < 0
add(src_pd, "StiffLeft", np.where(left, 100.0, 1.0))
add(src_pd, "StiffRight", np.where(left, 1.0, 100.0))
add(src_pd, "Thick", np.full(len(flat), 0.02))
add(src_pd, "Negative", np.where(left, -1.0, 0.02))
add(src_pd, "Vector", np.zeros((len(flat), 3)))
src, tgt = pmt.producer(src_pd), pmt.producer(tgt_pd)

# the halves' inner parts (away from the boundary and the seam)
inner = (np.abs(flat[:, 1]) < 0.35) & (np.abs(flat[:, 0]) > 0.1) & (np.abs(flat[:, 0]) < 0.4)
L, Rt = inner & left, inner & ~left


def bending(array, t, scale):
    """Mean bending density over E's scale (the bending's geometric part) of the left and right halves."""
    m = PointMorph(Input=src, Target=tgt, YoungsModulusScaleArrayName=array)
    d = pmt.fetch(m, t)
    b = pmt.point_array(d, "BendingEnergy") / scale
    Delete(m)
    return b[L].mean(), b[Rt].mean()


uniform = bending("(none)", 0.25, 1.0)
stiff_left = bending("StiffLeft", 0.25, np.where(left, 100.0, 1.0))
stiff_right = bending("StiffRight", 0.25, np.where(left, 1.0, 100.0))
print("t = 0.25 bending / E scale (left, right): uniform %.3e %.3e, stiff left %.3e %.3e, stiff right "
      "%.3e %.3e" % (uniform + stiff_left + stiff_right))
# Measured: uniform 2.08e-7 on both halves; stiff left 1.39e-7 against 2.32e-7 on the soft half (0.60);
# mirrored with the stiff right half (1.53e-7 against 2.52e-7). (Later the target's curvature dominates: at t = 0.5 the halves
# are within 5% of each other.)
ok.check(stiff_left[0] < 0.8 * stiff_left[1], "stiff left half bends less than the soft right half (%.2f)"
         % (stiff_left[0] / stiff_left[1]))
ok.check(stiff_left[0] < 0.8 * uniform[0], "the left half bends less when stiff than when uniform (%.2f)"
         % (stiff_left[0] / uniform[0]))
ok.check(stiff_right[1] < 0.8 * stiff_right[0], "stiff right half bends less than the soft left half (%.2f)"
         % (stiff_right[1] / stiff_right[0]))
# Not an exact mirror (measured 10% apart): the centre column x = 0 belongs to the right half.
ok.check(abs(stiff_right[1] - stiff_left[0]) < 0.2 * stiff_left[0],
         "the mirrored pair nearly mirrors the bending (%.3e, %.3e)" % (stiff_right[1], stiff_left[0]))

# A thickness array equal to Thickness everywhere: the same frames.
a = PointMorph(Input=src, Target=tgt, Thickness=0.02)
b = PointMorph(Input=src, Target=tgt, ThicknessArrayName="Thick")
pa, pb = pmt.points_of(pmt.fetch(a, 0.5)), pmt.points_of(pmt.fetch(b, 0.5))
ok.check(np.array_equal(pa, pb), "ThicknessArrayName with 0.02 everywhere = Thickness 0.02 (max diff %.1e)"
         % np.abs(pa - pb).max())
Delete(a)
Delete(b)

# Bad arrays: an error naming the property and the problem, an empty output.
for prop, name, words in (("ThicknessArrayName", "NoSuchArray", ["ThicknessArrayName", "NoSuchArray", "Thick"]),
                          ("YoungsModulusScaleArrayName", "Vector", ["Vector", "3 components"]),
                          ("ThicknessArrayName", "Negative", ["ThicknessArrayName", "Negative", "positive"])):
    m = PointMorph(Input=src, Target=tgt)
    m.SetPropertyWithName(prop, name)
    catcher = pmt.ErrorCatcher(m.GetClientSideObject())
    d = pmt.fetch(m, 0.5)
    text = " ".join(catcher.errors)
    print("   message:", text.strip().splitlines()[-1] if text.strip() else "(none)")
    ok.check(d.GetNumberOfPoints() == 0 and text, "%s = %s: an error and an empty output" % (prop, name))
    for w in words:
        ok.check(w.lower() in text.lower(), "%s = %s: the message mentions '%s'" % (prop, name, w))
    Delete(m)
ok.exit()
