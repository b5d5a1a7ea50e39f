# pvpython: a new time step of PointMorph against a new time step of ParaView's TemporalInterpolator,
# in one pvpython process, on the same two static datasets (the paper's torus and bar rows).
#   pvpython Benchmarks/pv_temporal.py PLUGIN.so OUTDIR [--quick]
import json
import math
import os
import sys
import time

from paraview.simple import (LoadPlugin, XMLPolyDataReader, TemporalInterpolator, UpdatePipeline,
                             Delete)
from vtkmodules.vtkCommonCore import vtkPoints
from vtkmodules.vtkCommonDataModel import vtkPolyData, vtkCellArray
from vtkmodules.vtkIOXML import vtkXMLPolyDataWriter

plugin, outdir = sys.argv[1], sys.argv[2]
quick = "--quick" in sys.argv
# one pass with the default Core threads (POINTMORPH_THREADS); POINTMORPH_THREADS=1 gives the serial pass
threads = os.environ.get("POINTMORPH_THREADS", "")
suffix = "_1thread" if threads == "1" else ""
LoadPlugin(plugin, ns=globals())
os.makedirs(os.path.join(outdir, "pv"), exist_ok=True)


def torus(nu, nv, squeeze, R=1.0, r=0.4):
    pts = []
    for j in range(nv):
        for i in range(nu):
            u, v = 2 * math.pi * i / nu, 2 * math.pi * j / nv
            pts.append(((R + r * math.cos(v)) * math.cos(u), (R + r * math.cos(v)) * math.sin(u),
                        squeeze * r * math.sin(v)))
    idx = lambda i, j: ((j + nv) % nv) * nu + (i + nu) % nu
    tris = []
    for j in range(nv):
        for i in range(nu):
            tris.append((idx(i, j), idx(i + 1, j), idx(i + 1, j + 1)))
            tris.append((idx(i, j), idx(i + 1, j + 1), idx(i, j + 1)))
    return pts, tris


def bar(nx, ny, bend):
    pts = []
    L, W = 1.0, 0.1
    k = math.pi / L
    for j in range(ny):
        for i in range(nx):
            s, y = -0.5 * L + L * i / (nx - 1), -0.5 * W + W * j / (ny - 1)
            if bend:
                pts.append((math.sin(s * k) / k, y, (1 - math.cos(s * k)) / k))
            else:
                pts.append((s, y, 0.0))
    idx = lambda i, j: j * nx + i
    tris = []
    for j in range(ny - 1):
        for i in range(nx - 1):
            tris.append((idx(i, j), idx(i + 1, j), idx(i + 1, j + 1)))
            tris.append((idx(i, j), idx(i + 1, j + 1), idx(i, j + 1)))
    return pts, tris


def write(path, pts, tris):
    pd = vtkPolyData()
    p = vtkPoints()
    p.SetNumberOfPoints(len(pts))
    for i, x in enumerate(pts):
        p.SetPoint(i, x)
    cells = vtkCellArray()
    for t in tris:
        cells.InsertNextCell(3, t)
    pd.SetPoints(p)
    pd.SetPolys(cells)
    w = vtkXMLPolyDataWriter()
    w.SetFileName(path)
    w.SetInputData(pd)
    w.Write()


def timed(proxy, t):
    a = time.perf_counter()
    UpdatePipeline(time=t, proxy=proxy)
    return time.perf_counter() - a


def median(v):
    v = sorted(v)
    n = len(v)
    return v[n // 2] if n % 2 else 0.5 * (v[n // 2 - 1] + v[n // 2])


cases = [("bar", bar(200, 20, False), bar(200, 20, True), 512),
         ("torus", torus(150, 80, 1.0), torus(150, 80, 0.5), 1024)]
results = []
nt = 8 if quick else 20
for name, (p0, tris), (p1, _), nodes in cases:
    f0 = os.path.join(outdir, "pv", name + "_0.vtp")
    f1 = os.path.join(outdir, "pv", name + "_1.vtp")
    write(f0, p0, tris)
    write(f1, p1, tris)
    src = XMLPolyDataReader(FileName=[f0])
    tgt = XMLPolyDataReader(FileName=[f1])
    UpdatePipeline(proxy=src)
    UpdatePipeline(proxy=tgt)
    morph = PointMorph(Input=src, Target=tgt)  # noqa: F821 (from the plugin)
    morph.NumberOfFrames = 100
    morph.NumberOfNodes = nodes
    setup = timed(morph, 0.0)  # build + target + continuation + frame 0
    # new, never-requested times between the cached continuation steps
    ts = [(i + 0.37) / (nt + 1) for i in range(nt)]
    pm = [timed(morph, t) for t in ts]
    series = XMLPolyDataReader(FileName=[f0, f1])  # two time steps, t = 0 and 1
    ti = TemporalInterpolator(Input=series)
    warm = timed(ti, 0.5)
    ti_times = [timed(ti, t + 0.001) for t in ts]
    lin = PointMorph(Input=src, Target=tgt)  # noqa: F821
    lin.Method = "Linear"
    timed(lin, 0.0)
    lin_times = [timed(lin, t + 0.002) for t in ts]
    r = {"case": name, "surfels": len(p0), "nodes": nodes, "pointmorph_setup_and_first_s": setup,
         "pointmorph_new_frame_median_s": median(pm), "pointmorph_new_frame_max_s": max(pm),
         "temporal_interpolator_first_s": warm,
         "temporal_interpolator_new_frame_median_s": median(ti_times),
         "pointmorph_linear_new_frame_median_s": median(lin_times)}
    r["ratio_pointmorph_over_ti"] = r["pointmorph_new_frame_median_s"] / r[
        "temporal_interpolator_new_frame_median_s"]
    results.append(r)
    print(json.dumps(r), flush=True)
    for p in (lin, ti, series, morph, tgt, src):
        Delete(p)
with open(os.path.join(outdir, "pv_temporal%s.json" % suffix), "w") as f:
    json.dump(results, f, indent=1)
