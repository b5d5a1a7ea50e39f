"""The output's point normals (named Normals, set as the point data's normals): unit vectors, the
morphed shell's own normal, oriented consistently. The bar (no source normals: its triangles orient
them) bent into a half cylinder has the cylinder's radial normals at t = 1; a sphere morphed into an
ellipsoid has outward normals at every t, whether the sphere carries its own normals or only triangles;
a point cloud still gets unit normals. On a body with thin parts (the SMPL man's fingers, feet and ears,
thinner than the node spacing) the normals follow the mesh's: the chart normal alone, fitted to the K
nearest nodes, mixes both sides there (647 of 6890 points more than 60 degrees from the mesh's normals
at t = 0, 24 backwards, before the reference normals were turned with the charts)."""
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
# its triangles face +z, which becomes the cylinder's outer side.
src_pd, tgt_pd, source, target, src, tgt = pmt.bar_pair()
morph = PointMorph(Input=src, Target=tgt)
for t in (0.0, 1.0):
    d = pmt.fetch(morph, t)
    nrm = normals_of(d)
    if not ok.check(nrm is not None and nrm.shape == source.shape, "bar t = %g: point normals named Normals" % t):
        continue
    p = pmt.points_of(d)
    exact = np.tile([0.0, 0.0, 1.0], (p.shape[0], 1)) if t == 0 else p - np.column_stack(
        [np.full(p.shape[0], 0.5), p[:, 1], np.zeros(p.shape[0])])
    worst = angles(nrm, exact).max()
    unit = np.abs(np.linalg.norm(nrm, axis=1) - 1.0).max()
    print("bar t = %g: worst normal angle %.3e rad, unit length off by %.1e" % (t, worst, unit))
    # Measured 0 (t = 0) and 6.1e-4 rad (t = 1): the positions are the target's to round-off, the normals
    # the quadratic MLS approximant's, whose error on the cylinder is largest at the boundary.
    ok.check(worst < (1e-12 if t == 0 else 5e-3), "bar t = %g: normals are the analytic ones (worst %.2e rad)" % (t, worst))
    ok.check(unit < 1e-14, "bar t = %g: unit normals (off by %.1e)" % (t, unit))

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
            line += ", worst angle to the exact normal %.3e rad" % worst
            # Measured 3.5e-4 (t = 0) and 4.6e-4 rad (t = 1): the MLS charts on a 32 x 32 sphere.
            ok.check(worst < 4e-3, "%s t = %g: normals within 4e-3 rad of the exact ones (%.2e)"
                     % (name, t, worst))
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

# The SMPL man (Data/, no point normals: its triangles give the references) into the woman: the output's
# normals against the mesh's own (vtkPolyDataNormals of the output frame, splitting off, oriented).
from vtkmodules.vtkFiltersCore import vtkPolyDataNormals  # noqa: E402

man = OpenDataFile(os.path.join(pmt.DATA_DIR, "human_man.obj"))
woman = OpenDataFile(os.path.join(pmt.DATA_DIR, "human_woman.obj"))
m = PointMorph(Input=man, Target=woman)
for t in (0.0, 0.5, 1.0):
    d = pmt.fetch(m, t)
    nrm = normals_of(d)
    if not ok.check(nrm is not None, "SMPL t = %g: point normals present" % t):
        continue
    mesh = vtkPolyDataNormals()
    mesh.SetInputData(d)
    mesh.SplittingOff()
    mesh.ConsistencyOn()
    mesh.AutoOrientNormalsOn()
    mesh.Update()
    ref = pmt.point_array(mesh.GetOutput(), "Normals")
    a = angles(nrm, ref)
    far = int((a > np.pi / 3).sum())
    print("SMPL t = %g: angle to the mesh's normals: median %.3f rad, 99th percentile %.3f, %d of %d beyond "
          "60 degrees, %d beyond 90" % (t, np.median(a), np.percentile(a, 99), far, len(a), (a > np.pi / 2).sum()))
    # Measured 2 / 3 / 4 points beyond 60 degrees (at the soles and where the legs meet), against 647 at
    # t = 0 with the chart normals alone.
    ok.check(far <= 20, "SMPL t = %g: at most 20 points beyond 60 degrees of the mesh's normals (%d)" % (t, far))
ok.exit()
