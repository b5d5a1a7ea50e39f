"""The output's point normals (named Normals, set as the point data's normals): unit vectors, oriented
consistently. For a mesh they are the frame's own area-weighted vertex normals (vtkPolyDataNormals without
splitting), so at t = 1 they are the Target's to round-off; for a point cloud, the morphed shell's normal.
The bar bent into a half cylinder has the cylinder's radial normals at t = 1 (as a point cloud: the shell's
normals; as a mesh: the target mesh's); a sphere morphed into an ellipsoid has outward normals at every t,
whether the sphere carries its own normals or only triangles. On bodies with thin parts (the SMPL man's
fingers and ears, the horse's and cat's legs, tails and ears, thinner than the node spacing) the chart
normal, fitted to the K nearest nodes, mixes both sides (on cat-reference -> cat-07 at t = 1, 617 of 7207
points were more than 60 degrees from the mesh's normals): a mesh's output takes the mesh's own."""
import os
import numpy as np
from paraview.simple import *  # noqa: F401,F403

import pointmorph_testing as pmt

pmt.load_plugin(globals())
ok = pmt.Checker()


def normals_of(data):
    array = data.GetPointData().GetNormals()
    if array is None or array.GetName() != "Normals" or array.GetNumberOfComponents() != 3:
        return None
    return pmt.point_array(data, "Normals")


def angles(a, b):
    """Angles between the rows of a and b (radians)."""
    a = a / np.linalg.norm(a, axis=1)[:, None]
    b = b / np.linalg.norm(b, axis=1)[:, None]
    return np.arctan2(np.linalg.norm(np.cross(a, b), axis=1), np.sum(a * b, axis=1))


# The bar: x in [0, 1] bent about the axis x = 1/2, z = 0 (pointmorph_testing.half_cylinder_points);
# its triangles face +z, which becomes the cylinder's outer side. As a mesh its normals are the frame
# mesh's; as a point cloud (vertex cells only) the shell's.
from vtkmodules.vtkFiltersCore import vtkPolyDataNormals  # noqa: E402


def mesh_normals(data):
    """The mesh's own area-weighted vertex normals (no splitting, the triangles' orientation kept)."""
    mesh = vtkPolyDataNormals()
    mesh.SetInputData(data)
    mesh.SplittingOff()
    mesh.ConsistencyOff()
    mesh.ComputeCellNormalsOff()
    mesh.Update()
    return pmt.point_array(mesh.GetOutput(), "Normals")


def exact_mesh_normals(data):
    """The same normals in double precision (triangle meshes): the mean of the triangles' unit normals."""
    from vtkmodules.util import numpy_support
    polys = data.GetPolys()
    tri = numpy_support.vtk_to_numpy(polys.GetConnectivityArray()).reshape(-1, 3)
    assert len(tri) == polys.GetNumberOfCells(), "a triangle mesh"
    p = pmt.points_of(data)
    w = np.cross(p[tri[:, 1]] - p[tri[:, 0]], p[tri[:, 2]] - p[tri[:, 0]])
    w /= np.linalg.norm(w, axis=1)[:, None]
    sums = np.zeros_like(p)
    for k in range(3):
        np.add.at(sums, tri[:, k], w)
    return sums


src_pd, tgt_pd, source, target, src, tgt = pmt.bar_pair()
target_mesh_normals = exact_mesh_normals(tgt_pd)
cloud_src = MaskPoints(Input=src, OnRatio=1, GenerateVertices=1, SingleVertexPerCell=1,
                       MaximumNumberofPoints=100000)
cloud_tgt = MaskPoints(Input=tgt, OnRatio=1, GenerateVertices=1, SingleVertexPerCell=1,
                       MaximumNumberofPoints=100000)
for kind, a, b in (("mesh", src, tgt), ("point cloud", cloud_src, cloud_tgt)):
    morph = PointMorph(Input=a, Target=b)
    for t in (0.0, 0.5, 1.0):
        d = pmt.fetch(morph, t)
        nrm = normals_of(d)
        if not ok.check(nrm is not None and nrm.shape == source.shape,
                        "bar %s t = %g: point normals named Normals" % (kind, t)):
            continue
        p = pmt.points_of(d)
        unit = np.abs(np.linalg.norm(nrm, axis=1) - 1.0).max()
        ok.check(unit < 1e-14, "bar %s t = %g: unit normals (off by %.1e)" % (kind, t, unit))
        if kind == "mesh":
            own = angles(nrm, mesh_normals(d)).max()
            print("bar mesh t = %g: worst angle to the frame mesh's normals %.3e rad" % (t, own))
            # vtkPolyDataNormals writes float normals: equal to its float round-off (measured <= 1.1e-7).
            ok.check(own < 1e-6, "bar mesh t = %g: the frame mesh's own normals (worst %.2e rad)" % (t, own))
            if t == 1.0:
                worst = angles(nrm, target_mesh_normals).max()
                print("bar mesh t = 1: worst angle to the Target's mesh normals %.3e rad" % worst)
                # The same sums on the same points: round-off (measured 6.7e-15).
                ok.check(worst < 3e-12, "bar mesh t = 1: the Target's normals (worst %.2e rad)" % worst)
        if t == 0.5:
            continue
        exact = np.tile([0.0, 0.0, 1.0], (p.shape[0], 1)) if t == 0 else p - np.column_stack(
            [np.full(p.shape[0], 0.5), p[:, 1], np.zeros(p.shape[0])])
        a_exact = angles(nrm, exact)
        print("bar %s t = %g: worst normal angle to the analytic one %.3e rad, median %.3e" % (
            kind, t, a_exact.max(), np.median(a_exact)))
        if kind == "point cloud":
            # Measured 0 (t = 0) and 6.1e-4 rad (t = 1): the quadratic MLS approximant's normal on the
            # cylinder, largest at the boundary.
            ok.check(a_exact.max() < (1e-12 if t == 0 else 5e-3),
                     "bar cloud t = %g: normals are the analytic ones (worst %.2e rad)" % (t, a_exact.max()))
        else:
            # The mesh's vertex normals on the 40 x 8 bar: exact in the plane; on the cylinder off by
            # half a facet's turn at the bar's two curved ends only (pi / 2 / 39 = 0.040 rad).
            ok.check(a_exact.max() < (1e-12 if t == 0 else 0.045) and np.median(a_exact) < 1e-12,
                     "bar mesh t = %g: analytic normals but at the ends (worst %.2e rad)" % (t, a_exact.max()))
    Delete(morph)

# A sphere into an ellipsoid (semi-axes 1.5, 1, 0.7 times the radius): the exact normals are known at
# t = 0 and t = 1 and every normal points outward throughout.
AXES = np.array([1.5, 1.0, 0.7])
sphere = Sphere(Radius=1.0, ThetaResolution=32, PhiResolution=32)
ellipsoid = Transform(Input=sphere)
ellipsoid.Transform = "Transform"
ellipsoid.Transform.Scale = list(AXES)
bare = PassArrays(Input=sphere)  # the sphere without its point normals: its triangles orient them
bare.PointDataArrays = []
for name, inp in (("sphere with normals", sphere), ("sphere without normals", bare)):
    check = servermanager.Fetch(inp)
    ok.check((check.GetPointData().GetNormals() is not None) == (inp is sphere),
             "%s: input normals %s" % (name, "present" if inp is sphere else "absent"))
    m = PointMorph(Input=inp, Target=ellipsoid)
    for t in (0.0, 0.25, 0.5, 0.75, 1.0):
        d = pmt.fetch(m, t)
        nrm = normals_of(d)
        if not ok.check(nrm is not None, "%s t = %g: point normals present" % (name, t)):
            continue
        p = pmt.points_of(d)
        c = p.mean(axis=0)
        outward = np.sum(nrm * (p - c), axis=1) / np.linalg.norm(p - c, axis=1)
        unit = np.abs(np.linalg.norm(nrm, axis=1) - 1.0).max()
        line = "%s t = %g: min n.(p - c)/|p - c| = %.3f, unit off by %.1e" % (name, t, outward.min(), unit)
        if t in (0.0, 1.0):
            exact = (p - c) / (AXES ** 2 if t == 1.0 else 1.0)
            worst = angles(nrm, exact).max()
            own = angles(nrm, mesh_normals(d)).max()
            mesh_worst = angles(mesh_normals(d), exact).max()
            line += ", worst angle to the exact normal %.3e rad (the mesh's own normals: %.3e), to the mesh's " \
                "own %.1e" % (worst, mesh_worst, own)
            # The output's normals are the frame mesh's, whose vertex normals on the 32 x 32 sphere are off
            # the exact ones by half a facet's turn at most (measured 1.8e-2 rad at t = 0).
            ok.check(own < 1e-6 and worst < 0.03, "%s t = %g: the mesh's normals (%.1e), within 0.03 rad of the "
                     "exact ones (%.2e)" % (name, t, own, worst))
        print(line)
        # Measured min 0.767 at t = 1: an ellipsoid's normal leans off the radial direction, by up to
        # 40 degrees here; a flipped normal would give a negative value.
        ok.check(outward.min() > 0.5, "%s t = %g: every normal points outward (min %.3f)" % (name, t, outward.min()))
        ok.check(unit < 1e-14, "%s t = %g: unit normals" % (name, t))
    Delete(m)

# A point cloud (vertex cells only): no orientation to follow, but unit normals.
cloud = MaskPoints(Input=bare, OnRatio=1, GenerateVertices=1, SingleVertexPerCell=1,
                   MaximumNumberofPoints=100000)
cloud_target = MaskPoints(Input=ellipsoid, OnRatio=1, GenerateVertices=1, SingleVertexPerCell=1,
                          MaximumNumberofPoints=100000)
m = PointMorph(Input=cloud, Target=cloud_target)
d = pmt.fetch(m, 0.5)
nrm = normals_of(d)
if ok.check(nrm is not None and d.GetNumberOfPolys() == 0, "point cloud: point normals present"):
    unit = np.abs(np.linalg.norm(nrm, axis=1) - 1.0).max()
    ok.check(unit < 1e-14, "point cloud: unit normals (off by %.1e)" % unit)

# Bodies with thin parts: the SMPL man into the woman (Data/), and from ../shared/data the poses where
# the chart normals were worst (cat-07, horse-03). The output's normals against the frame mesh's own, and
# at t = 1 against the Target's.
data_dir = os.path.join(pmt.SOURCE_DIR, "..", "shared", "data")
pairs = [("SMPL", os.path.join(pmt.DATA_DIR, "human_man.obj"), os.path.join(pmt.DATA_DIR, "human_woman.obj"))]
poses = [("cat-07", os.path.join(data_dir, "cat", "cat-reference.obj"), os.path.join(data_dir, "cat", "cat-07.obj")),
         ("horse-03", os.path.join(data_dir, "horse", "horse_ref.obj"), os.path.join(data_dir, "horse", "horse-03.obj"))]
pmt.require_data(*[f for _, a, b in poses for f in (a, b)])
pairs += poses
for name, a_file, b_file in pairs:
    a, b = OpenDataFile(a_file), OpenDataFile(b_file)
    target_normals = exact_mesh_normals(servermanager.Fetch(b))
    m = PointMorph(Input=a, Target=b)
    for t in (0.0, 0.25, 0.5, 0.75, 1.0):
        d = pmt.fetch(m, t)
        nrm = normals_of(d)
        if not ok.check(nrm is not None, "%s t = %g: point normals present" % (name, t)):
            continue
        a_own = angles(nrm, mesh_normals(d))  # as a user measures them: Generate Surface Normals
        within = float((a_own <= np.radians(20.0)).mean())
        line = "%s t = %g: %.4f of %d points within 20 degrees of the frame mesh's normals, worst %.2e rad" % (
            name, t, within, len(a_own), a_own.max())
        ok.check(within >= 0.99, "%s t = %g: 99%% of points within 20 degrees of the mesh's normals (%.4f)"
                 % (name, t, within))
        if t == 1.0:
            worst = angles(nrm, target_normals).max()
            line += "; worst angle to the Target's normals %.2e rad" % worst
            # Round-off: the positions are the Target's to 1e-15 (measured 1.1e-13 - 2.7e-13 rad).
            ok.check(worst < 3e-12, "%s t = 1: the Target's normals to round-off (%.2e)" % (name, worst))
        print(line)
    Delete(m)
ok.exit()
