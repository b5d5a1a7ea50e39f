"""What the fine level (Core/Morph/FineLevel.h) costs: set-up plus 101 frames (t = 0, 0.01, ..., 1) with
FineLevel on (the default) and off (the shell's frames as they are), alternating in one run so that the
shared machine's load falls on both alike; with NumberOfNodes 1024 as well. Means over the repeats,
the ratio to FineLevel off at the default 2048 nodes. Benchmarks/FIDELITY.md, "What the fine level costs".

    pvpython Benchmarks/fine_level_cost.py [PAIRS=horse-01,cat-05,arm-150] [REPEATS=3]
"""
import os
import sys
import time
ROOT = os.path.dirname(os.path.dirname(os.path.abspath(__file__)))
sys.path.insert(0, os.path.join(ROOT, "Benchmarks"))

import fidelity as fd
from paraview import simple
simple.LoadPlugin(os.environ.get("POINTMORPH_PLUGIN") or open(os.path.join(ROOT, "build", "PointMorphPlugin.path")).read().strip(), ns=vars(simple))

pairs = (sys.argv[1] if len(sys.argv) > 1 else "horse-01,cat-05,arm-150").split(",")
repeats = int(sys.argv[2]) if len(sys.argv) > 2 else 3
data = os.environ.get("POINTMORPH_DATA_DIR", os.path.join(ROOT, "..", "shared", "data"))
CONFIGS = (("FineLevel off, 2048 nodes", {"FineLevel": 0}), ("FineLevel on, 2048 nodes", {}),
           ("FineLevel off, 1024 nodes", {"FineLevel": 0, "NumberOfNodes": 1024}),
           ("FineLevel on, 1024 nodes", {"NumberOfNodes": 1024}))


def run(src, tgt, props):
    m = simple.PointMorph(Input=src, Target=tgt)
    for k, v in props.items():
        setattr(m, k, v)
    start = time.perf_counter()
    m.UpdatePipeline(0.0)
    setup = time.perf_counter() - start
    start = time.perf_counter()
    for i in range(101):
        m.UpdatePipeline(i / 100.0)
    frames = time.perf_counter() - start
    simple.Delete(m)
    return setup, frames


print(fd.machine() if hasattr(fd, "machine") else "")
print("| pair | model | set-up s | 101 frames s | frame ms | set-up + 101 frames s | / FineLevel off, 2048 |")
print("|---|---|---|---|---|---|---|")
for pair in pairs:
    label, V0, V1, F, src, tgt = fd.load_pair(pair, data)
    sums = {name: [0.0, 0.0] for name, _ in CONFIGS}
    for _ in range(repeats):
        for name, props in CONFIGS:
            s, f = run(src, tgt, props)
            sums[name][0] += s / repeats
            sums[name][1] += f / repeats
    base = sum(sums[CONFIGS[0][0]])
    for name, _ in CONFIGS:
        s, f = sums[name]
        print("| %s | %s | %.3f | %.3f | %.2f | %.3f | %.2f |" % (label, name, s, f, 1000 * f / 101, s + f, (s + f) / base))
    sys.stdout.flush()
