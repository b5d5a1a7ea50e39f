"""CountSelfIntersections through the plugin (the XML property, the ParaView data information):
- the property exists, is off by default, and has no visibility decorator (it applies to both methods);
- two strips that cross at t = 1 (Method Linear: t = 1 is the target exactly): SelfIntersections is the
  count worked out on the crossing line (1-D intervals), 0 at t = 0 where the strips are apart; the cell
  array SelfIntersecting marks exactly the crossing triangles; Plot Global Variables Over Time plots the
  count against t;
- the SMPL pair (Data/), both methods: the arrays are there at t = 0.5 and agree with each other, and
  ParaView lists SelfIntersecting among the cell arrays and SelfIntersections among the field arrays."""
import os

import numpy as np
from paraview import servermanager
from paraview.simple import *  # noqa: F401,F403
from vtkmodules.util import numpy_support
from vtkmodules.vtkCommonCore import vtkPoints
from vtkmodules.vtkCommonDataModel import vtkCellArray, vtkPolyData

import pointmorph_testing as pmt

pmt.load_plugin(globals())
ok = pmt.Checker()

# Strip A: NA unit squares [i, i+1] x [0, 1] in z = 0, split along (i, 0)-(i+1, 1). Strip B: NB squares of
# width H in the plane y = Y (x from X0, z in [-0.5, 0.5]), split along (x_j, -0.5)-(x_j + H, 0.5). In the
# target Y = 0.5 (through A); in the source Y = 3 (apart).
NA, NB, H, X0 = 4, 10, 0.3, 0.13


def strips(y):
    xyz = []
    for i in range(NA + 1):
        xyz += [(i, 0.0, 0.0), (i, 1.0, 0.0)]
    for j in range(NB + 1):
        xyz += [(X0 + j * H, y, -0.5), (X0 + j * H, y, 0.5)]
    cells = vtkCellArray()
    for i in range(NA):
        a, b, c, d = 2 * i, 2 * i + 2, 2 * i + 3, 2 * i + 1
        cells.InsertNextCell(3, (a, b, c))
        cells.InsertNextCell(3, (a, c, d))
    first = 2 * (NA + 1)
    for j in range(NB):
        a = first + 2 * j
        b, c, d = a + 2, a + 3, a + 1
        cells.InsertNextCell(3, (a, b, c))
        cells.InsertNextCell(3, (a, c, d))
    pts = vtkPoints()
    pts.SetDataTypeToDouble()
    pts.SetData(numpy_support.numpy_to_vtk(np.array(xyz, dtype=np.float64), deep=1))
    pd = vtkPolyData()
    pd.SetPoints(pts)
    pd.SetPolys(cells)
    return pd


# The known answer on the line y = 0.5, z = 0: A's triangles cover [k/2, (k+1)/2] (k even: the upper one
# of square k/2, cell k + 1; odd: the lower one, cell k - 1), B's [X0 + m H/2, X0 + (m+1) H/2] (m even:
# cell 2 NA + m + 1; odd: 2 NA + m - 1); two triangles intersect when their intervals overlap.
expected_partners = np.zeros(2 * (NA + NB), dtype=int)
expected_pairs = 0
for k in range(2 * NA):
    for m in range(2 * NB):
        if max(0.5 * k, X0 + 0.5 * H * m) < min(0.5 * (k + 1), X0 + 0.5 * H * (m + 1)):
            expected_pairs += 1
            expected_partners[k + 1 if k % 2 == 0 else k - 1] += 1
            expected_partners[2 * NA + (m + 1 if m % 2 == 0 else m - 1)] += 1

src, tgt = pmt.producer(strips(3.0)), pmt.producer(strips(0.5))
morph = PointMorph(Input=src, Target=tgt, Method="Linear")
prop = morph.GetProperty("CountSelfIntersections")
ok.check(prop is not None and morph.CountSelfIntersections == 0, "CountSelfIntersections exists, off by default")
hints = prop.SMProperty.GetHints()
decorated = hints is not None and hints.FindNestedElementByName("PropertyWidgetDecorator") is not None
ok.check(not decorated, "CountSelfIntersections has no visibility decorator: shown for both methods")
young = morph.GetProperty("YoungsModulus").SMProperty.GetHints()
ok.check(young is not None and young.FindNestedElementByName("PropertyWidgetDecorator") is not None,
         "the check sees a decorator where there is one (YoungsModulus, Physical only)")

d = pmt.fetch(morph, 1.0)
ok.check(d.GetCellData().GetArray("SelfIntersecting") is None and pmt.field_value(d, "SelfIntersections") is None,
         "off: no SelfIntersecting, no SelfIntersections")
morph.CountSelfIntersections = 1
d1 = pmt.fetch(morph, 1.0)
pairs1 = pmt.field_value(d1, "SelfIntersections")
partners1 = numpy_support.vtk_to_numpy(d1.GetCellData().GetArray("SelfIntersecting"))
ok.check(pairs1 == expected_pairs, "t = 1, strips crossing: %s pairs (expected %d)" % (pairs1, expected_pairs))
ok.check(np.array_equal(partners1, expected_partners),
         "t = 1: SelfIntersecting marks exactly the crossing triangles (%d marked, expected %d)"
         % (np.count_nonzero(partners1), np.count_nonzero(expected_partners)))
d0 = pmt.fetch(morph, 0.0)
pairs0 = pmt.field_value(d0, "SelfIntersections")
ok.check(pairs0 == 0 and not numpy_support.vtk_to_numpy(d0.GetCellData().GetArray("SelfIntersecting")).any(),
         "t = 0, strips apart: %s pairs (expected 0)" % pairs0)

# Plot Global Variables Over Time (the README's way to plot field data against t) has the count per frame
morph.NumberOfFrames = 11
plot = PlotGlobalVariablesOverTime(Input=morph)
table = servermanager.Fetch(plot)
column = table.GetColumnByName("SelfIntersections")
series = [column.GetValue(i) for i in range(column.GetNumberOfTuples())] if column else []
ok.check(len(series) == 11 and series[0] == 0 and series[-1] == expected_pairs,
         "Plot Global Variables Over Time: SelfIntersections over the 11 frames %s (0 first, %d last)"
         % (series, expected_pairs))

man_file = os.path.join(pmt.DATA_DIR, "human_man.obj")
woman_file = os.path.join(pmt.DATA_DIR, "human_woman.obj")
pmt.require_data(man_file, woman_file)
human = PointMorph(Input=OpenDataFile(man_file), Target=OpenDataFile(woman_file), CountSelfIntersections=1)
for method in ("Physical", "Linear"):
    human.Method = method
    h = pmt.fetch(human, 0.5)
    pairs = pmt.field_value(h, "SelfIntersections")
    cells = h.GetCellData().GetArray("SelfIntersecting")
    total = int(numpy_support.vtk_to_numpy(cells).sum()) if cells else -1
    ok.check(pairs is not None and cells is not None and cells.GetNumberOfTuples() == h.GetNumberOfCells() and
             total == 2 * pairs, "SMPL %s t = 0.5: %s pairs, SelfIntersecting sums to %d = 2 x pairs"
             % (method, pairs, total))
    info = human.GetDataInformation()
    ok.check(info.GetCellDataInformation().GetArrayInformation("SelfIntersecting") is not None and
             info.DataInformation.GetFieldDataInformation().GetArrayInformation("SelfIntersections") is not None,
             "SMPL %s: ParaView lists the cell array SelfIntersecting and the field array SelfIntersections"
             % method)
ok.exit()
