"""Each MPI process outputs its own piece (issue 12): under `mpiexec -n 2 pvbatch` the morph gathers the
whole input positions, builds and evaluates only each process's own points (the node problem on every
process alike, global sums reduced), and outputs them with the process's own cells. The union of the
pieces must equal the serial frame, with every point a node and with 96 nodes.

    pvbatch TestPointMorphPieces.py --write serial.npz           (reference: one process, whole inputs)
    mpiexec -n 2 pvbatch TestPointMorphPieces.py --compare serial.npz

The bar 40 x 8 (jittered by 0.1% of its spacing, so that no two neighbours are equally far and a
reordered problem is the same problem) bent into the half cylinder. Cases under MPI, each compared with
the serial frame point by point through the GlobalIds (original point index) every point carries:
- pieces: a two-piece .pvtp (columns 0-20 and 20-39: the points of column 20 are in both pieces, as a
  partitioned writer leaves them), target a one-piece .vtp with a correspondence array of global ids;
- redistributed: the one-piece .vtp through Redistribute DataSet (spatial pieces), target by GlobalIds.
The spread plan (NumberOfNodes > 0) gathers only points, global ids, named arrays and the pieces'
area and normal sums (PointMorphGather without cells); the automatic model gathers the whole data sets.
Bounds, relative to the largest value: positions 5e-13 and normals 1e-12, 7x and 3x what the reordered
sums reach (measured at most 6.6e-14 and 3.0e-13). Energies: 2e-11 for the spread plan (measured 3.8e-12
with every point a node, 2.0e-12 with 96 nodes and the per-point stiffness), and the issue's ceiling 1e-10 for the automatic model,
whose whole frame amplifies the other order of sums most (stretching at t = 0.37: 3.1e-11, and 5.2e-11
once D was computed in closed form: its round-off moved, as the frames did by 1e-12). Energies square
strain differences, and an unconverged Gauss-Newton path carries the difference along. With 96 nodes
the comparison needs the gathered whole in the order of the global ids (PointMorphWholeInput): in piece
order the node numbering differs from the serial one, and the single-precision shape functions round
differently (energies 2e-7 apart, measured before the fix).
"""
import argparse
import os
import sys
import tempfile

import numpy as np
from paraview import servermanager, simple

import pointmorph_testing as pmt

parser = argparse.ArgumentParser()
parser.add_argument("--write")
parser.add_argument("--compare")
args = parser.parse_args([a for a in sys.argv[1:] if not a.endswith(".so")])

pmt.load_plugin(vars(simple))
ok = pmt.Checker()
ranks = servermanager.vtkProcessModule.GetProcessModule().GetNumberOfLocalPartitions()
print("processes:", ranks)
workdir = os.path.join(os.environ.get("POINTMORPH_TEST_OUTPUT", tempfile.gettempdir()),
                       "pieces-%s" % ("serial" if args.write else "mpi"))
os.makedirs(workdir, exist_ok=True)

NU, NV = 40, 8
bar, cyl = pmt.jittered_bar_pair(NU, NV)
TIMES = (0.0, 0.37, 1.0)
ARRAYS = ("StretchingEnergy", "BendingEnergy", "Normals")


def polydata(points, ids, triangles, extra=None):
    return pmt.point_set(points, triangles, global_ids=ids, arrays=extra)


def grid_triangles(columns):
    """The grid's triangles in the cells whose left column is in columns, as original indices."""
    tris = []
    for j in range(NV - 1):
        for i in columns:
            a = j * NU + i
            tris += [(a, a + 1, a + NU + 1), (a, a + NU + 1, a + NU)]
    return tris


everything = np.arange(NU * NV)
# A per-point material (YoungsModulusScaleArrayName), so that the gather of named arrays is compared too.
STIFFNESS = 1.0 + 0.5 * np.sin(0.3 * everything)


def piece(points, columns, cell_columns):
    ids = np.array([j * NU + i for j in range(NV) for i in columns])
    local = {g: k for k, g in enumerate(ids)}
    tris = [tuple(local[g] for g in t) for t in grid_triangles(cell_columns)]
    return polydata(points[ids], ids, tris, {"Stiffness": STIFFNESS[ids]})


whole_tris = grid_triangles(range(NU - 1))
src_vtp = pmt.write_vtp(polydata(bar, everything, whole_tris, {"Stiffness": STIFFNESS}),
                        os.path.join(workdir, "bar.vtp"))
tgt_vtp = pmt.write_vtp(polydata(cyl, everything, whole_tris, {"SourceId": everything}),
                        os.path.join(workdir, "half_cylinder.vtp"))


# Three models, as (NumberOfNodes, YoungsModulusScaleArrayName): every point a node (2048 > 320 points:
# every surfel a quadrature point, so each process stores them all and evaluates its own), 96 nodes with
# a per-point stiffness (192 quadrature points: each process builds only its own surfels and the
# quadrature points, and the quadrature weights and node masses are sums over both processes), and the
# automatic model (NumberOfNodes 0), which computes the whole frame on every process.
MODELS = {"all": (2048, "(none)"), "n96": (96, "Stiffness"), "auto": (0, "(none)")}


def frames_of(morph, model):
    """{key: values in original point order} at every t; each point's values from any piece holding it
    (duplicates must agree, checked)."""
    out = {}
    for t in TIMES:
        morph.UpdatePipeline(t)
        d = servermanager.Fetch(morph)
        gids = pmt.point_array(d, "GlobalIds")
        n = d.GetNumberOfPoints()
        if not ok.check(gids is not None and n >= NU * NV, "t = %.2f: %d points with GlobalIds" % (t, n)):
            return out
        gids = gids.astype(np.int64)
        for name, values in [("points", pmt.points_of(d))] + [(a, pmt.point_array(d, a)) for a in ARRAYS]:
            if not ok.check(values is not None, "t = %.2f: array %s" % (t, name)):
                continue
            ordered = np.full((NU * NV,) + values.shape[1:], np.nan)
            ordered[gids] = values
            spread = np.abs(ordered[gids] - values).max()
            ok.check(spread == 0.0, "t = %.2f %s: points in two pieces agree (%.1e)" % (t, name, spread))
            ok.check(not np.isnan(ordered).any(), "t = %.2f %s: every point is in some piece" % (t, name))
            out["%s/%s_%.2f" % (model, name, t)] = ordered
    return out


if args.write:
    src = simple.XMLPolyDataReader(FileName=[src_vtp])
    tgt = simple.XMLPolyDataReader(FileName=[tgt_vtp])
    frames = {}
    for model, (nodes, stiffness) in MODELS.items():
        frames.update(frames_of(simple.PointMorph(Input=src, Target=tgt, NumberOfNodes=nodes,
                                                  YoungsModulusScaleArrayName=stiffness), model))
    np.savez(args.write, **frames)
    print("wrote", args.write, len(frames), "arrays")


def compare_pieces():
    ok.check(ranks == 2, "running on 2 processes (%d)" % ranks)
    reference = np.load(args.compare)
    # Two pieces: columns 0-20 and 20-39 (column 20 in both).
    pvtp = pmt.write_pvtp(os.path.join(workdir, "bar.pvtp"),
                          [piece(bar, columns, cells)
                           for columns, cells in ((range(0, 21), range(0, 20)), (range(20, NU), range(20, NU - 1)))])

    cases = {
        "pieces": (simple.XMLPartitionedPolydataReader(FileName=[pvtp]),
                   simple.XMLPolyDataReader(FileName=[tgt_vtp]), "SourceId"),
        "redistributed": (simple.RedistributeDataSet(Input=simple.XMLPolyDataReader(FileName=[src_vtp])),
                          simple.XMLPolyDataReader(FileName=[tgt_vtp]), "(by index)"),
    }
    for (label, (src, tgt, array)), (model, (nodes, stiffness)) in [(c, m) for c in cases.items()
                                                                     for m in MODELS.items()]:
        morph = simple.PointMorph(Input=src, Target=tgt, CorrespondenceArrayName=array, NumberOfNodes=nodes,
                                  YoungsModulusScaleArrayName=stiffness)
        label = "%s, %s" % (label, model)
        # Every process outputs a non-empty piece: count points per process.
        morph.UpdatePipeline(0.37)
        ids = simple.ProcessIdScalars(Input=morph)
        ids.UpdatePipeline(0.37)
        per = pmt.point_array(servermanager.Fetch(ids), "ProcessId")
        counts = np.bincount(per.astype(np.int64), minlength=2) if per is not None else np.zeros(2)
        print("%s: points per process %s" % (label, counts.tolist()))
        ok.check(len(counts) == 2 and counts.min() > 0, "%s: both processes output a non-empty piece %s"
                 % (label, counts.tolist()))
        simple.Delete(ids)
        frames = frames_of(morph, model)
        for key, ref in [(k, r) for k, r in reference.items() if k.startswith(model + "/")]:
            if ok.check(key in frames, "%s: %s computed" % (label, key)):
                err = np.abs(frames[key] - ref).max() / max(1e-300, np.abs(ref).max())
                energy_bound = 1e-10 if model == "auto" else 2e-11
                bound = energy_bound if "Energy" in key else (1e-12 if "Normals" in key else 5e-13)
                ok.check(err <= bound, "%s: %s equals serial (relative max difference %.1e, bound %.0e)"
                         % (label, key, err, bound))
        simple.Delete(morph)
    # A per-point array that no piece has: the error lists the point arrays the Input has on this
    # process (it listed "none" before: the gathered whole holds only GlobalIds and the named arrays).
    morph = simple.PointMorph(Input=simple.XMLPartitionedPolydataReader(FileName=[pvtp]),
                              Target=simple.XMLPolyDataReader(FileName=[tgt_vtp]),
                              CorrespondenceArrayName="SourceId", YoungsModulusScaleArrayName="NoSuchArray")
    caught = pmt.ErrorCatcher(morph.GetClientSideObject())
    morph.UpdatePipeline(0.37)
    message = " ".join(caught.errors)
    print("missing array: %s" % message)
    ok.check("NoSuchArray" in message and "Stiffness" in message,
             "a missing YoungsModulusScaleArrayName names the Input's own point arrays (Stiffness)")
    ok.check(servermanager.Fetch(morph).GetNumberOfPoints() == 0, "a missing array gives an empty output")
    simple.Delete(morph)


if args.compare:
    compare_pieces()
ok.exit(clean=True)
