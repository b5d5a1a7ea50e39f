"""The morph under `mpiexec -n 2 pvbatch` gives the same frames as serial pvbatch.

    pvbatch TestPointMorphParallel.py --write serial.npz          (reference, one process)
    mpiexec -n 2 pvbatch TestPointMorphParallel.py --compare serial.npz

The inputs are one-piece .vtp files, so process 0 reads them whole and process 1 gets an empty piece;
the morph gathers the whole inputs on every process and each outputs its own points, so process 0
carries the whole frame and the gathered output has each point once, in the serial order
(TestPointMorphPieces.py covers inputs in several pieces).
"""
import argparse
import os
import sys
import tempfile

import numpy as np
from paraview import simple, servermanager

import pointmorph_testing as pmt

parser = argparse.ArgumentParser()
parser.add_argument("--write")
parser.add_argument("--compare")
args = parser.parse_args([a for a in sys.argv[1:] if not a.endswith(".so")])

pmt.load_plugin(vars(simple))
ok = pmt.Checker()
pm = servermanager.vtkProcessModule.GetProcessModule()
ranks = pm.GetNumberOfLocalPartitions()
print("processes:", ranks)

workdir = os.path.join(os.environ.get("POINTMORPH_TEST_OUTPUT", tempfile.gettempdir()),
                       "parallel-input")
src_file, tgt_file = pmt.bar_pair_files(workdir)
src = simple.XMLPolyDataReader(FileName=[src_file])
tgt = simple.XMLPolyDataReader(FileName=[tgt_file])
frames = {}
for method in ("Physical", "Linear"):
    morph = simple.PointMorph(Input=src, Target=tgt, Method=method)
    for t in (0.0, 0.37, 0.5, 1.0):
        morph.UpdatePipeline(t)
        info = morph.GetDataInformation()
        ok.check(info.GetNumberOfPoints() == 320,
                 "%s t = %.2f: 320 points over all processes (%d)" % (method, t, info.GetNumberOfPoints()))
        d = servermanager.Fetch(morph)
        key = "%s_%.2f" % (method, t)
        frames[key] = pmt.points_of(d)
        if method == "Physical":
            frames[key + "_bending"] = pmt.point_array(d, "BendingEnergy")
    simple.Delete(morph)

if args.write:
    np.savez(args.write, **frames)
    print("wrote", args.write)
if args.compare:
    ok.check(ranks > 1, "running on more than one process (%d)" % ranks)
    reference = np.load(args.compare)
    for key, value in frames.items():
        ref = reference[key]
        same_shape = ok.check(ref.shape == value.shape, "%s: shape %s" % (key, value.shape))
        if same_shape:
            err = np.abs(ref - value).max() / max(1e-300, np.abs(ref).max())
            # Measured 0 (bit-identical); 1e-12 is the round-off floor should a rank sum in another order.
            ok.check(err <= 1e-12, "%s equals serial (relative max difference %.1e)" % (key, err))
ok.exit(clean=True)
