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
NU, NV = pmt.STRIP_NU, pmt.STRIP_NV
directory = os.path.join(os.environ.get("POINTMORPH_TEST_OUTPUT", tempfile.gettempdir()), "series-parallel")
pvd = pmt.write_series(directory, [(0.0, pmt.bent_strip(0.0)), (1.0, pmt.bent_strip(100.0)),
                                   (2.0, pmt.bent_strip(120.0))])
series = simple.PhysicalTemporalInterpolator(Input=simple.PVDReader(FileName=pvd))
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
