"""The Physical Temporal Interpolator under `mpiexec -n 2 pvbatch` gives the serial frames, and does
not hang: each segment's Point Morph is collective, and every early return (a bad piece, a failed
segment, an abort) is agreed by all processes (a process with an empty piece once left the other
waiting in a collective).

    pvbatch TestPhysicalTemporalParallel.py --write serial.npz          (reference, one process)
    mpiexec -n 2 pvbatch TestPhysicalTemporalParallel.py --compare serial.npz

The series is the strip of TestPhysicalTemporalInterpolator (0, 100, 120 degrees at t = 0, 1, 2) in
one-piece .vtp files: process 0 reads them whole and outputs the whole frame, process 1 an empty piece.
"""
import argparse
import math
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
NU, NV = 40, 8
flat = pmt.bar_points(NU, NV, 1.0, 0.2)
flat[:, 0] -= 0.5


def bent(degrees):
    theta = math.radians(degrees)
    if theta == 0.0:
        return flat.copy()
    radius = 1.0 / theta
    phi = flat[:, 0] / radius
    return np.column_stack([radius * np.sin(phi), flat[:, 1], radius * (1 - np.cos(phi))])


directory = os.path.join(os.environ.get("POINTMORPH_TEST_OUTPUT", tempfile.gettempdir()), "series-parallel")
os.makedirs(directory, exist_ok=True)
entries = []
for k, (time, degrees) in enumerate(((0, 0.0), (1, 100.0), (2, 120.0))):
    pmt.write_vtp(pmt.grid_polydata(bent(degrees), NU, NV), os.path.join(directory, "key%d.vtp" % k))
    entries.append('<DataSet timestep="%d" file="key%d.vtp"/>' % (time, k))
with open(os.path.join(directory, "series.pvd"), "w") as f:
    f.write('<VTKFile type="Collection" version="0.1"><Collection>%s</Collection></VTKFile>' % "".join(entries))
series = simple.PhysicalTemporalInterpolator(Input=simple.PVDReader(FileName=os.path.join(directory, "series.pvd")))
frames = {}
for t in (0.0, 0.37, 1.0, 1.5, 2.0):
    frames["t%.2f" % t] = pmt.points_of(pmt.fetch(series, t))
    ok.check(len(frames["t%.2f" % t]) == NU * NV, "t = %g: the whole frame, %d points" % (t, len(frames["t%.2f" % t])))
if args.write:
    np.savez(args.write, **frames)
    print("wrote", args.write)
if args.compare:
    reference = np.load(args.compare)
    for name, x in frames.items():
        d = float(np.abs(x - reference[name]).max()) if x.shape == reference[name].shape else float("inf")
        # Point Morph's own parallel frames equal the serial ones to 4e-12 relative (TestPointMorphPieces).
        ok.check(d < 1e-9, "%s on %d processes equals the serial frame (largest difference %.1e)" % (name, ranks, d))
ok.exit(clean=True)
