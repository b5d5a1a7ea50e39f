"""Shared helpers of the PointMorph pvpython/pvbatch tests.

The plugin is found from the POINTMORPH_PLUGIN environment variable (set by ctest to the built
PointMorph.so) or from the first command-line argument ending in .so.
"""
import math
import os
import sys

import numpy as np
from vtkmodules.util import numpy_support
from vtkmodules.util.misc import calldata_type
from vtkmodules.vtkCommonCore import VTK_STRING, vtkCommand, vtkPoints
from vtkmodules.vtkCommonDataModel import vtkCellArray, vtkPolyData
from vtkmodules.vtkIOXML import vtkXMLPolyDataWriter

HERE = os.path.dirname(os.path.abspath(__file__))
SOURCE_DIR = os.path.abspath(os.path.join(HERE, "..", ".."))
DATA_DIR = os.path.join(SOURCE_DIR, "Data")
SCRIPTS_DIR = os.path.join(SOURCE_DIR, "Plugin", "Scripts")
# The pose generator lives next to the render script, which the main job runs: one place for both.
if SCRIPTS_DIR not in sys.path:
    sys.path.append(SCRIPTS_DIR)
import pointmorph_poses  # noqa: E402


def plugin_path():
    path = os.environ.get("POINTMORPH_PLUGIN")
    if not path:
        for arg in sys.argv[1:]:
            if arg.endswith(".so"):
                path = arg
    if not path or not os.path.exists(path):
        raise SystemExit("PointMorph plugin not found: set POINTMORPH_PLUGIN=/path/PointMorph.so")
    return path


# Exit code of a skipped test (ctest's SKIP_RETURN_CODE in Testing/Python/CMakeLists.txt).
SKIP_CODE = 77


def in_ci():
    """True when the environment says this is a CI run (CI set, and not "0" or "false")."""
    return os.environ.get("CI", "").strip().lower() not in ("", "0", "false")


def require_data(*paths):
    """Return when every path exists. Otherwise skip the test (exit SKIP_CODE) or, under CI=true, fail
    it: a CI run must not pass green by skipping the tests that need data."""
    missing = [p for p in paths if not os.path.exists(p)]
    if not missing:
        return
    if in_ci():
        print("FAIL  data not found (CI is set, a data test must run): %s" % ", ".join(missing))
        sys.stdout.flush()
        sys.exit(1)
    print("SKIP  data not found: %s" % ", ".join(missing))
    sys.stdout.flush()
    sys.exit(SKIP_CODE)


def load_plugin(ns):
    """Load the plugin into the caller's namespace (ns=globals()) and return its path."""
    from paraview.simple import LoadPlugin

    path = plugin_path()
    LoadPlugin(path, ns=ns)
    return path


def grid_polydata(points, nu, nv):
    """A vtkPolyData of an nu x nv grid of points (row-major, u fastest) split into triangles."""
    pts = vtkPoints()
    pts.SetDataTypeToDouble()
    pts.SetData(numpy_support.numpy_to_vtk(np.ascontiguousarray(points, dtype=np.float64), deep=1))
    cells = vtkCellArray()
    for j in range(nv - 1):
        for i in range(nu - 1):
            a = j * nu + i
            b, c, d = a + 1, a + nu + 1, a + nu
            cells.InsertNextCell(3, (a, b, c))
            cells.InsertNextCell(3, (a, c, d))
    pd = vtkPolyData()
    pd.SetPoints(pts)
    pd.SetPolys(cells)
    return pd


def bar_points(nu=40, nv=8, length=1.0, width=0.2):
    """The flat bar of docs/Design.md section 5: nu x nv points on length x width in the z = 0 plane."""
    u = np.linspace(0.0, length, nu)
    v = np.linspace(0.0, width, nv)
    uu, vv = np.meshgrid(u, v)  # rows: v, columns: u
    return np.column_stack([uu.ravel(), vv.ravel(), np.zeros(uu.size)])


def half_cylinder_points(nu=40, nv=8, length=1.0, width=0.2):
    """The bar bent isometrically into a half cylinder of radius length / pi (axis along y)."""
    bar = bar_points(nu, nv, length, width)
    radius = length / math.pi
    theta = bar[:, 0] / radius  # arc length -> angle in [0, pi]
    x = length / 2 - radius * np.cos(theta)
    z = radius * np.sin(theta)
    return np.column_stack([x, bar[:, 1], z])


def write_vtp(pd, path):
    writer = vtkXMLPolyDataWriter()
    writer.SetFileName(path)
    writer.SetInputData(pd)
    writer.SetDataModeToBinary()
    if not writer.Write():
        raise RuntimeError("could not write " + path)
    return path


def jittered_bar_pair(nu=40, nv=8, seed=3):
    """The bar with its points moved in the plane by up to 0.1% of the spacing (so that no two
    neighbours are equally far, and the morph of the bar in another point order is the same problem,
    equal to round-off), and that bar bent isometrically into the half cylinder: (bar, cylinder)."""
    bar = bar_points(nu, nv)
    bar[:, :2] += np.random.default_rng(seed).uniform(-1, 1, (nu * nv, 2)) * 2.5e-5
    radius = 1.0 / math.pi
    theta = bar[:, 0] / radius
    cylinder = np.column_stack([0.5 - radius * np.cos(theta), bar[:, 1], radius * np.sin(theta)])
    return bar, cylinder


def point_set(points, triangles=None, global_ids=None, arrays=None):
    """A vtkPolyData of the points: the given triangles, or one vertex cell per point; optional
    GlobalIds attribute (int64) and further point arrays ({name: values}: int64, or float64 for
    floating-point values)."""
    pd = vtkPolyData()
    pts = vtkPoints()
    pts.SetDataTypeToDouble()
    pts.SetData(numpy_support.numpy_to_vtk(np.ascontiguousarray(points, dtype=np.float64), deep=1))
    pd.SetPoints(pts)
    cells = vtkCellArray()
    if triangles is None:
        for i in range(len(points)):
            cells.InsertNextCell(1, (i,))
        pd.SetVerts(cells)
    else:
        for tri in triangles:
            cells.InsertNextCell(3, tri)
        pd.SetPolys(cells)
    if global_ids is not None:
        g = numpy_support.numpy_to_vtkIdTypeArray(np.ascontiguousarray(global_ids, dtype=np.int64), deep=1)
        g.SetName("GlobalIds")
        pd.GetPointData().SetGlobalIds(g)
    for name, values in (arrays or {}).items():
        values = np.asarray(values)
        kind = np.float64 if np.issubdtype(values.dtype, np.floating) else np.int64
        a = numpy_support.numpy_to_vtk(np.ascontiguousarray(values, dtype=kind), deep=1)
        a.SetName(name)
        pd.GetPointData().AddArray(a)
    return pd


def write_pvtp(path, pieces):
    """Write each polydata of pieces (with a GlobalIds attribute) as path's _<k>.vtp and the .pvtp at
    path that names them and declares the first piece's point arrays, as a partitioned writer leaves
    them; returns path."""
    base = os.path.splitext(path)[0]
    sources = []
    for k, pd in enumerate(pieces):
        sources.append(os.path.basename(write_vtp(pd, "%s_%d.vtp" % (base, k))))
    xml_types = {"double": "Float64", "float": "Float32", "long long": "Int64", "vtkIdType": "Int64", "idtype": "Int64",
                 "long": "Int64", "int": "Int32", "unsigned char": "UInt8"}
    point_data = pieces[0].GetPointData()
    arrays = "".join(
        '      <PDataArray type="%s" Name="%s" NumberOfComponents="%d"/>\n'
        % (xml_types[point_data.GetArray(a).GetDataTypeAsString()], point_data.GetArrayName(a),
           point_data.GetArray(a).GetNumberOfComponents())
        for a in range(point_data.GetNumberOfArrays()))
    with open(path, "w") as f:
        f.write('<?xml version="1.0"?>\n<VTKFile type="PPolyData" version="1.0" byte_order="LittleEndian">\n'
                '  <PPolyData GhostLevel="0">\n    <PPointData GlobalIds="GlobalIds">\n' + arrays +
                '    </PPointData>\n'
                '    <PPoints>\n      <PDataArray type="Float64" NumberOfComponents="3"/>\n    </PPoints>\n'
                + "".join('    <Piece Source="%s"/>\n' % s for s in sources) + "  </PPolyData>\n</VTKFile>\n")
    return path


def bar_pair_files(directory, nu=40, nv=8):
    """Write bar.vtp and half_cylinder.vtp into directory; return both paths."""
    os.makedirs(directory, exist_ok=True)
    src = write_vtp(grid_polydata(bar_points(nu, nv), nu, nv), os.path.join(directory, "bar.vtp"))
    tgt = write_vtp(
        grid_polydata(half_cylinder_points(nu, nv), nu, nv),
        os.path.join(directory, "half_cylinder.vtp"),
    )
    return src, tgt


def read_obj(path):
    """A vtkPolyData of an OBJ file (VTK's reader: one point per vertex for `f v v v` faces)."""
    from vtkmodules.vtkIOGeometry import vtkOBJReader

    reader = vtkOBJReader()
    reader.SetFileName(path)
    reader.Update()
    out = vtkPolyData()
    out.ShallowCopy(reader.GetOutput())
    return out


def arm_pair_files(directory, degrees=pointmorph_poses.DEGREES):
    """The main job's pair: the SMPL man (Data/human_man.obj) and the same man with his left arm
    raised by code (pointmorph_poses), written as man.vtp and man_arm_raised.vtp into directory;
    returns both paths."""
    os.makedirs(directory, exist_ok=True)
    man = read_obj(os.path.join(DATA_DIR, "human_man.obj"))
    src = write_vtp(man, os.path.join(directory, "man.vtp"))
    tgt = write_vtp(pointmorph_poses.posed_polydata(man, degrees),
                    os.path.join(directory, "man_arm_raised.vtp"))
    return src, tgt


def bar_pair():
    """The bar of issue "Core" and its half cylinder as polydata, their points (copies) and producers:
    (src_pd, tgt_pd, source, target, src, tgt)."""
    src_pd = grid_polydata(bar_points(), 40, 8)
    tgt_pd = grid_polydata(half_cylinder_points(), 40, 8)
    return (src_pd, tgt_pd, points_of(src_pd).copy(), points_of(tgt_pd).copy(),
            producer(src_pd), producer(tgt_pd))


def producer(pd):
    """A ParaView source proxy serving a given vtkPolyData (builtin sessions only)."""
    from paraview.simple import TrivialProducer

    tp = TrivialProducer()
    tp.GetClientSideObject().SetOutput(pd)
    tp.UpdatePipeline()
    return tp


def points_of(data):
    return numpy_support.vtk_to_numpy(data.GetPoints().GetData()).astype(np.float64)


def point_array(data, name):
    array = data.GetPointData().GetArray(name)
    return None if array is None else numpy_support.vtk_to_numpy(array).astype(np.float64)


def field_value(data, name):
    array = data.GetFieldData().GetArray(name)
    return None if array is None else array.GetTuple1(0)


def diagonal(xyz):
    return float(np.linalg.norm(xyz.max(axis=0) - xyz.min(axis=0)))


def rms(a, b):
    return float(np.sqrt(np.mean(np.sum((a - b) ** 2, axis=1))))


def fetch(proxy, t):
    from paraview import servermanager

    proxy.UpdatePipeline(t)
    return servermanager.Fetch(proxy)


class ErrorCatcher:
    """Collects the ErrorEvent and WarningEvent messages of a VTK object instead of printing them."""

    def __init__(self, vtk_object):
        self.errors = []
        self.warnings = []

        @calldata_type(VTK_STRING)
        def on_error(obj, event, message):
            self.errors.append(str(message))

        @calldata_type(VTK_STRING)
        def on_warning(obj, event, message):
            self.warnings.append(str(message))

        self._observers = (on_error, on_warning)  # keep the callbacks alive
        vtk_object.AddObserver(vtkCommand.ErrorEvent, on_error)
        vtk_object.AddObserver(vtkCommand.WarningEvent, on_warning)

    def clear(self):
        self.errors.clear()
        self.warnings.clear()


class ProgressRecorder:
    """Records the ProgressEvent values of a VTK algorithm. The filter maps the plan to progress
    0 - 0.5, the target forms to 0.5 - 0.6 and the frame (with the continuation, when it runs) to
    0.6 - 1: a frame served from the cached states reports nothing strictly inside (0, 1)."""

    def __init__(self, vtk_object):
        self.values = []
        self._tag = vtk_object.AddObserver(vtkCommand.ProgressEvent,
                                           lambda o, e: self.values.append(o.GetProgress()))
        self._object = vtk_object

    def inside(self, low=0.0, high=1.0):
        """The recorded values strictly between low and high."""
        return [v for v in self.values if low < v < high]

    def clear(self):
        self.values.clear()

    def remove(self):
        self._object.RemoveObserver(self._tag)


class Checker:
    """Counts failed checks; exit() returns non-zero if any failed."""

    def __init__(self):
        self.failures = 0

    def check(self, condition, message):
        if condition:
            print("ok   ", message)
        else:
            print("FAIL ", message)
            self.failures += 1
        sys.stdout.flush()
        return condition

    def exit(self, clean=False):
        """Exit with 1 on failure. clean=True returns normally on success instead of sys.exit(0):
        under mpiexec, pvbatch's other ranks are killed (and mpiexec fails) if rank 0 calls
        sys.exit, so a parallel script must end by falling off its end."""
        print("%d failure(s)" % self.failures)
        sys.stdout.flush()
        if self.failures or not clean:
            sys.exit(1 if self.failures else 0)


def resample_surface(data, count, seed):
    """An independent sampling of a triangle mesh (issue 11's ground truth, as Shapes::resampleSurface
    in the C++ tests): count points drawn on its triangles with probability proportional to area
    (fixed seed), in random order, as a vtkPolyData point cloud (vertex cells) whose point normals are
    those of the triangles. Shares no vertex with the mesh and no order."""
    xyz = points_of(data)
    polys = numpy_support.vtk_to_numpy(data.GetPolys().GetConnectivityArray()).reshape(-1, 3)
    a, b, c = xyz[polys[:, 0]], xyz[polys[:, 1]], xyz[polys[:, 2]]
    cross = np.cross(b - a, c - a)
    area = 0.5 * np.linalg.norm(cross, axis=1)
    rng = np.random.default_rng(seed)
    face = rng.choice(len(polys), size=count, p=area / area.sum())
    u, v = rng.random(count), rng.random(count)
    fold = u + v > 1.0  # fold the square onto the triangle: uniform in area
    u[fold], v[fold] = 1.0 - u[fold], 1.0 - v[fold]
    p = a[face] + u[:, None] * (b - a)[face] + v[:, None] * (c - a)[face]
    n = cross[face] / np.linalg.norm(cross[face], axis=1)[:, None]
    order = rng.permutation(count)
    pd = vtkPolyData()
    pts = vtkPoints()
    pts.SetDataTypeToDouble()
    pts.SetData(numpy_support.numpy_to_vtk(np.ascontiguousarray(p[order]), deep=1))
    pd.SetPoints(pts)
    verts = vtkCellArray()
    for i in range(count):
        verts.InsertNextCell(1, (i,))
    pd.SetVerts(verts)
    normals = numpy_support.numpy_to_vtk(np.ascontiguousarray(n[order]), deep=1)
    normals.SetName("Normals")
    pd.GetPointData().SetNormals(normals)
    return pd


# The keyframe series of the Physical Temporal Interpolator's tests: a strip (STRIP_NU x STRIP_NV points
# on 1 x 0.2, centred on x = 0) bent isometrically about the y axis.
STRIP_NU, STRIP_NV = 40, 8


def flat_strip():
    flat = bar_points(STRIP_NU, STRIP_NV, 1.0, 0.2)
    flat[:, 0] -= 0.5
    return flat


def bent_strip(degrees, flat=None):
    """The strip bent about the y axis into an arc of the given angle (isometric: the exact in-between
    of a bend, at its own angle)."""
    flat = flat_strip() if flat is None else flat
    theta = math.radians(degrees)
    if abs(theta) < 1e-12:
        return flat.copy()
    radius = 1.0 / theta
    phi = flat[:, 0] / radius
    return np.column_stack([radius * np.sin(phi), flat[:, 1], radius * (1 - np.cos(phi))])


def write_series(directory, frames, nv=STRIP_NV):
    """frames: (time, points of an nu x nv grid); a .pvd of one .vtp a time step, as a file series is."""
    os.makedirs(directory, exist_ok=True)
    entries = []
    for k, (time, points) in enumerate(frames):
        path = write_vtp(grid_polydata(points, len(points) // nv, nv), os.path.join(directory, "key%d.vtp" % k))
        entries.append('<DataSet timestep="%r" file="%s"/>' % (time, os.path.basename(path)))
    pvd = os.path.join(directory, "series.pvd")
    with open(pvd, "w") as f:
        f.write('<VTKFile type="Collection" version="0.1"><Collection>%s</Collection></VTKFile>' % "".join(entries))
    return pvd
