"""Method Linear is the blend (1 - t) source + t target to 1e-12, with Displacement filled and no
energy arrays; correspondence through a permuted id array gives the same frames as by index; point
clouds and unstructured grids are accepted and rendered as vertices / their 2-D cells."""
import numpy as np
from paraview.simple import *  # noqa: F401,F403
from vtkmodules.util import numpy_support
from vtkmodules.vtkCommonDataModel import vtkPolyData, vtkUnstructuredGrid, VTK_TRIANGLE

import pointmorph_testing as pmt

pmt.load_plugin(globals())
ok = pmt.Checker()

src_pd, tgt_pd, source, target, src, tgt = pmt.bar_pair()
morph = PointMorph(Input=src, Target=tgt, Method="Linear")

for t in (0.0, 0.25, 0.37, 0.5, 1.0):
    d = pmt.fetch(morph, t)
    blend = (1.0 - t) * source + t * target
    err = np.abs(pmt.points_of(d) - blend).max()
    ok.check(err <= 1e-12, "Linear t = %.2f equals the blend (max error %.1e)" % (t, err))
    disp = pmt.point_array(d, "Displacement")
    ok.check(disp is not None and np.abs(disp - (blend - source)).max() <= 1e-12,
             "Linear t = %.2f Displacement = blend - source" % t)
ok.check(d.GetPointData().GetArray("BendingEnergy") is None, "Linear has no energy arrays")

# correspondence by an id array on a permuted target
rng = np.random.default_rng(3)
perm = rng.permutation(source.shape[0])  # target point j is source point perm[j]
shuffled = vtkPolyData()
pts = src_pd.GetPoints().NewInstance()
pts.SetDataTypeToDouble()
pts.SetData(numpy_support.numpy_to_vtk(np.ascontiguousarray(target[perm]), deep=1))
shuffled.SetPoints(pts)
ids = numpy_support.numpy_to_vtk(perm.astype(np.int64), deep=1)
ids.SetName("SourceId")
shuffled.GetPointData().AddArray(ids)
tgt2 = pmt.producer(shuffled)
morph2 = PointMorph(Input=src, Target=tgt2, Method="Linear")
ok.check("SourceId" in morph2.GetProperty("CorrespondenceArrayName").Available,
         "SourceId is offered as a correspondence array")
morph2.CorrespondenceArrayName = "SourceId"
d2 = pmt.fetch(morph2, 0.37)
err = np.abs(pmt.points_of(d2) - (0.63 * source + 0.37 * target)).max()
ok.check(err <= 1e-12, "permuted target with SourceId ids gives the same blend (%.1e)" % err)

# a point cloud (no cells): vertex cells so that it renders
cloud = vtkPolyData()
cloud.SetPoints(src_pd.GetPoints())
morph3 = PointMorph(Input=pmt.producer(cloud), Target=tgt, Method="Linear")
d3 = pmt.fetch(morph3, 0.5)
ok.check(d3.GetNumberOfVerts() == source.shape[0] and d3.GetNumberOfPolys() == 0,
         "point cloud input gives one vertex per point (%d)" % d3.GetNumberOfVerts())

# an unstructured grid of triangles: its triangles become polygons
ug = vtkUnstructuredGrid()
ug.SetPoints(src_pd.GetPoints())
polys = src_pd.GetPolys()
polys.InitTraversal()
from vtkmodules.vtkCommonCore import vtkIdList
cell = vtkIdList()
while polys.GetNextCell(cell):
    ug.InsertNextCell(VTK_TRIANGLE, cell)
ugp = TrivialProducer()
ugp.GetClientSideObject().SetOutput(ug)
morph4 = PointMorph(Input=ugp, Target=tgt, Method="Linear")
d4 = pmt.fetch(morph4, 0.5)
ok.check(d4.GetNumberOfPolys() == src_pd.GetNumberOfPolys(),
         "unstructured grid triangles become %d polygons" % d4.GetNumberOfPolys())

# the inputs are never modified
ok.check(np.array_equal(pmt.points_of(src_pd), source), "source points unchanged")
ok.check(np.array_equal(pmt.points_of(shuffled), target[perm]), "target points unchanged")
ok.exit()
