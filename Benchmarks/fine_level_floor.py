"""The fine level's own floor (Benchmarks/FIDELITY.md, "The fine level's own floor"): Core's FineLevel
(Benchmarks/FineLevelBench) refines given frames of each pair at t = 0.25, 0.5, 0.75, once the shell's
frames (the filter with FineLevel off) and once ARAP-c's. Ratios to ARAP-c of edge / edge' / bend / area
(means over t) for the filter itself, the level on the shell's frames and the level on ARAP-c's frames;
then where the filter's bend error exceeds ARAP-c's (over the three t), by the change of the dihedral angle
between the inputs.

    pvpython Benchmarks/fine_level_floor.py [PAIRS=horse-01,cat-01,cat-05,arm-150] [BENCH=build/Benchmarks/FineLevelBench]
"""
import os
import subprocess
import sys
import tempfile
ROOT = os.path.dirname(os.path.dirname(os.path.abspath(__file__)))
sys.path.insert(0, os.path.join(ROOT, "Benchmarks"))

import numpy as np
import fidelity as fd
from paraview import simple
simple.LoadPlugin(os.environ.get("POINTMORPH_PLUGIN") or open(os.path.join(ROOT, "build", "PointMorphPlugin.path")).read().strip(), ns=vars(simple))

pairs = (sys.argv[1] if len(sys.argv) > 1 else "horse-01,cat-01,cat-05,arm-150").split(",")
bench = sys.argv[2] if len(sys.argv) > 2 else os.path.join(ROOT, "build", "Benchmarks", "FineLevelBench")
data = os.environ.get("POINTMORPH_DATA_DIR", os.path.join(ROOT, "..", "shared", "data"))
KEYS = ("edge", "edge'", "bend", "area")


def refined(V0, V1, frames, work, F=None):
    """FineLevel on each frames[t] (with the triangles F, as the filter gives a mesh's): the refined frames."""
    V0.astype(np.float64).tofile(os.path.join(work, "source"))
    V1.astype(np.float64).tofile(os.path.join(work, "target"))
    args = [bench, str(len(V0)), os.path.join(work, "source"), os.path.join(work, "target")]
    if F is not None:
        F.astype(np.uint32).tofile(os.path.join(work, "triangles"))
        args += ["--triangles", os.path.join(work, "triangles")]
    for t in fd.TIMES:
        frames[t].astype(np.float64).tofile(os.path.join(work, "in%g" % t))
        args += ["%g" % t, os.path.join(work, "in%g" % t), os.path.join(work, "out%g" % t)]
    subprocess.run(args, check=True, capture_output=True)
    return {t: np.fromfile(os.path.join(work, "out%g" % t)).reshape(-1, 3) for t in fd.TIMES}


print("| pair | the filter | the level on the shell's frames | the level on ARAP-c's frames |")
print("|---|---|---|---|")
spreads = []
for pair in pairs:
    label, V0, V1, F, src, tgt = fd.load_pair(pair, data)
    topo = fd.Topology(V0, V1, F)
    arap = fd.run_arap(V0, V1, F, topo)
    pm = fd.run_pointmorph(src, tgt, topo, F, frames=False, normals=False)
    shell = fd.run_pointmorph(src, tgt, topo, F, frames=False, normals=False, FineLevel=0)
    with tempfile.TemporaryDirectory() as work:
        on_shell = refined(V0, V1, shell["X"], work, F)
        on_arap = refined(V0, V1, arap["X"], work, F)
    a = arap["mean"]
    cells = [pm["mean"]] + [fd.mean_over_t([topo.measure(X[t], t) for t in fd.TIMES]) for X in (on_shell, on_arap)]
    print("| %s | %s |" % (label, " | ".join(" / ".join("%.2f" % (m[k] / a[k]) for k in KEYS) for m in cells)), flush=True)
    change = np.abs(fd.wrap(topo.th1 - topo.th0))
    bp = sum(topo.bend_errors(pm["X"][t], t) for t in fd.TIMES)
    ba = sum(topo.bend_errors(arap["X"][t], t) for t in fd.TIMES)
    rows = []
    for lo, hi in ((0.0, 0.05), (0.05, 0.15), (0.15, 0.7), (0.7, 4.0)):
        m = (change >= lo) & (change < hi)
        rows.append((lo, hi, m.mean(), bp[m].mean() / ba[m].mean(), (bp[m] - ba[m]).sum() / (bp - ba).sum()))
    spreads.append((label, rows))

print("\nThe filter's bend error against ARAP-c's (summed over t = 0.25, 0.5, 0.75), by the change of the dihedral angle between the inputs (radians): share of the interior edges, PointMorph / ARAP-c, share of the excess\n")
print("| pair | " + " | ".join("[%g, %g)" % (lo, hi) for lo, hi, *_ in spreads[0][1]) + " |")
print("|---|" + "---|" * len(spreads[0][1]))
for label, rows in spreads:
    print("| %s | %s |" % (label, " | ".join("%.0f%%, %.2f, %.0f%%" % (100 * s, r, 100 * e) for lo, hi, s, r, e in rows)))
