"""Point Morph spread over MPI processes: time of the set-up and of a new frame, on a torus of n points
read in two pieces (issue 12). Driven by Benchmarks/distributed.sh, which runs it under
`/usr/bin/time` (peak memory per process) on one process and under `mpiexec -n 2`.

    pvbatch Benchmarks/distributed.py make DIR N     # DIR/source.pvtp, DIR/target.pvtp (2 pieces each, GlobalIds)
    pvbatch Benchmarks/distributed.py run DIR [NODES] [BUDGET] # prints one JSON line (rank 0)

BUDGET is the FrameCacheBudget in MiB (default: the filter's, 256). It is per process: at 1M points the
jets of every cached state do not fit one process's 256 MiB, but half of them fit each of two.

The torus (R = 1, r = 0.4) is an nu x nv grid triangulated with wrap-around in u; the target is the same
torus squeezed to half its height (the paper's Figure 7). The source is split into two pieces of nv / 2
rows each, with disjoint points (the triangles between the two boundary rows are left out, on one process
and on two alike), so that the same files are read whole by one process and piecewise by two. The
target is split across the other direction (the even and the odd points), so that its pieces do not
match the source's: every process's target points come from both target pieces, by global id. A target
read whole by one process (a single .vtp under two processes) would put all of it on rank 0.
"""
import json
import math
import os
import sys
import time

import numpy as np

sys.path.insert(0, os.path.join(os.path.dirname(os.path.abspath(__file__)), "..", "Testing", "Python"))
import pointmorph_testing as pmt  # noqa: E402


def torus_grid(n):
    nv = max(8, int(round(math.sqrt(n / 1.5625))))
    nu = max(8, int(round(n / nv)))
    u = np.arange(nu) * (2 * math.pi / nu)
    v = np.arange(nv) * (2 * math.pi / nv)
    vv, uu = np.meshgrid(v, u, indexing="ij")  # row j = v index, u fastest
    R, r = 1.0, 0.4
    x = (R + r * np.cos(vv)) * np.cos(uu)
    y = (R + r * np.cos(vv)) * np.sin(uu)
    z = r * np.sin(vv)
    return np.column_stack([x.ravel(), y.ravel(), z.ravel()]), nu, nv


def polydata(points, triangles, global_ids):
    from vtkmodules.util import numpy_support
    from vtkmodules.vtkCommonCore import vtkPoints
    from vtkmodules.vtkCommonDataModel import vtkCellArray, vtkPolyData

    pd = vtkPolyData()
    pts = vtkPoints()
    pts.SetDataTypeToDouble()
    pts.SetData(numpy_support.numpy_to_vtk(np.ascontiguousarray(points), deep=1))
    pd.SetPoints(pts)
    cells = vtkCellArray()
    offsets = numpy_support.numpy_to_vtkIdTypeArray(np.arange(0, 3 * len(triangles) + 1, 3, dtype=np.int64), deep=1)
    conn = numpy_support.numpy_to_vtkIdTypeArray(np.ascontiguousarray(triangles.ravel(), dtype=np.int64), deep=1)
    cells.SetData(offsets, conn)
    pd.SetPolys(cells)
    g = numpy_support.numpy_to_vtkIdTypeArray(np.ascontiguousarray(global_ids, dtype=np.int64), deep=1)
    g.SetName("GlobalIds")
    pd.GetPointData().SetGlobalIds(g)
    return pd


def band_triangles(nu, rows):
    """Triangles between consecutive rows (local row indices 0 .. rows-1), wrapping in u."""
    j, i = np.meshgrid(np.arange(rows - 1), np.arange(nu), indexing="ij")
    a = j * nu + i
    b = j * nu + (i + 1) % nu
    c = b + nu
    d = a + nu
    return np.concatenate([np.stack([a, b, c], -1).reshape(-1, 3), np.stack([a, c, d], -1).reshape(-1, 3)])


def make(directory, n):
    os.makedirs(directory, exist_ok=True)
    points, nu, nv = torus_grid(n)
    half = nv // 2
    pieces = []
    for rows in (range(0, half), range(half, nv)):
        ids = np.arange(rows.start * nu, rows.stop * nu)
        pieces.append(polydata(points[ids], band_triangles(nu, len(rows)), ids))
    pmt.write_pvtp(os.path.join(directory, "source.pvtp"), pieces)
    target = points.copy()
    target[:, 2] *= 0.5
    # Target pieces: the even and the odd points, as vertex-free point sets (correspondence by global id
    # needs no cells).
    target_pieces = []
    for parity in (0, 1):
        ids = np.arange(parity, len(points), 2)
        target_pieces.append(polydata(target[ids], np.zeros((0, 3), dtype=np.int64), ids))
    pmt.write_pvtp(os.path.join(directory, "target.pvtp"), target_pieces)
    print("wrote %d points (%d x %d) into %s" % (len(points), nu, nv, directory))


def run(directory, nodes, budget=None):
    from paraview import servermanager, simple

    pmt.load_plugin(vars(simple))
    controller = servermanager.vtkProcessModule.GetProcessModule().GetGlobalController()
    ranks = controller.GetNumberOfProcesses() if controller else 1
    src = simple.XMLPartitionedPolydataReader(FileName=[os.path.join(directory, "source.pvtp")])
    tgt = simple.XMLPartitionedPolydataReader(FileName=[os.path.join(directory, "target.pvtp")])
    src.UpdatePipeline()
    tgt.UpdatePipeline()
    morph = simple.PointMorph(Input=src, Target=tgt, NumberOfNodes=nodes)
    if budget is not None:
        morph.FrameCacheBudget = budget
    start = time.perf_counter()
    morph.UpdatePipeline(0.5)  # gather, plan, target, continuation and the first frame
    first = time.perf_counter() - start
    frames = []
    for t in (0.11, 0.23, 0.37, 0.61, 0.79):
        start = time.perf_counter()
        morph.UpdatePipeline(t)
        frames.append(time.perf_counter() - start)
    info = morph.GetDataInformation()
    print(json.dumps({"ranks": ranks, "points": info.GetNumberOfPoints(), "nodes": nodes,
                      "frame_cache_budget": morph.FrameCacheBudget,
                      "first_frame_s": first, "frame_s": sorted(frames)[len(frames) // 2],
                      "frames_s": frames}))


if __name__ == "__main__":
    if len(sys.argv) >= 4 and sys.argv[1] == "make":
        make(sys.argv[2], int(sys.argv[3]))
    elif len(sys.argv) >= 3 and sys.argv[1] == "run":
        run(sys.argv[2], int(sys.argv[3]) if len(sys.argv) > 3 else 8192,
            int(sys.argv[4]) if len(sys.argv) > 4 else None)
    else:
        print(__doc__)
        sys.exit(2)
