"""The Physical Temporal Interpolator's cost against the number of keyframes (issue 26): the SMPL man
(Data/human_man.obj, 6890 points) raising his left arm from 0 to 100 degrees through K key poses made
by code (pointmorph_poses.raise_left_arm, evenly spaced angles at t = 0, 1, ..., K - 1; the arm stays
clear of the head), ResampleFactor 4. Per K: the set-up (the first frame: every segment's plan and
path, and the warps) and then all 4 (K - 1) + 1 frames, against ParaView's Temporal Interpolator on
the same series (its first frame and all frames), in one pvpython process.

    pvpython Benchmarks/temporal_series.py [--plugin PointMorph.so] [K ...]     (default K: 3 10 30)
"""
import os
import sys
import tempfile
import time

ROOT = os.path.dirname(os.path.dirname(os.path.abspath(__file__)))
sys.path.insert(0, os.path.join(ROOT, "Plugin", "Scripts"))

import numpy as np  # noqa: E402
from paraview import simple  # noqa: E402

import render_morph  # noqa: E402
import render_series  # noqa: E402

args = sys.argv[1:]
plugin = None
if "--plugin" in args:
    plugin = args[args.index("--plugin") + 1]
    del args[args.index("--plugin"):args.index("--plugin") + 2]
render_morph.load_plugin(plugin)
counts = [int(a) for a in args] or [3, 10, 30]
print("| K | frames | set-up s | all frames s | per segment s | Temporal Interpolator: first, all frames s |")
print("| --- | --- | --- | --- | --- | --- |")
for K in counts:
    root = tempfile.mkdtemp(prefix="pointmorph-series-%d-" % K)
    reader = simple.PVDReader(FileName=render_series.write_series(root, list(np.linspace(0.0, 100.0, K))))
    reader.UpdatePipelineInformation()
    rows = []
    for make in (simple.PhysicalTemporalInterpolator, simple.TemporalInterpolator):
        f = make(Input=reader, ResampleFactor=4)
        f.UpdatePipelineInformation()
        steps = list(f.TimestepValues)
        t0 = time.time()
        f.UpdatePipeline(steps[1])
        t1 = time.time()
        for t in steps:
            f.UpdatePipeline(t)
        t2 = time.time()
        rows.append((t1 - t0, t2 - t1, len(steps)))
        simple.Delete(f)
    (setup, frames, n), (lin_first, lin_all, _) = rows
    print("| %d | %d | %.2f | %.2f | %.3f | %.3f, %.2f |" % (K, n, setup, frames, setup / (K - 1), lin_first, lin_all))
    sys.stdout.flush()
    simple.Delete(reader)
