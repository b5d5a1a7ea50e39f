#!/usr/bin/python3
"""Issue 10, the poses: fixed-model variants with the neighbour count K as well (nodes by shape x
continuation steps x Gauss-Newton iterations per step x K nearest nodes per surfel), REPS rounds of all
variants alternated, medians; the first variant is the reference (the fixed model, 2048 x 5 x 2, K 24).

    /usr/bin/python3 Benchmarks/neighbours_sweep.py BENCH_EXE REPS POSES [N:S:I:K,...] > table.md

POSES: comma-separated case-pose pairs, e.g. horse-01,cat-01 or horse-03,horse-08,cat-05,cat-07.
Prints one Markdown table: set-up (build + setTarget), continuation (the first frame), total, total /
reference, mean edge distortion over 21 frames and its ratio, factorisations, endpoint in place.
"""
import json
import statistics
import subprocess
import sys

exe = sys.argv[1]
reps = int(sys.argv[2])
poses = [p.split("-") for p in sys.argv[3].split(",")]
variants = (sys.argv[4] if len(sys.argv) > 4 else
            "2048:5:2:24,2048:2:3:24,2048:2:3:16,2048:5:2:16,2048:3:3:16,1536:2:3:16,2048:2:3:20").split(",")
configs = []
for v in variants:
    n, s, i, k = v.split(":")
    configs.append(("%s x %s x %s, K %s" % (n, s, i, k), ["nodes=" + n, "steps=" + s, "iters=" + i, "K=" + k]))
print("| pose | nodes x steps x iterations, neighbours | set-up s | continuation s | total s | total / reference "
      "| edge distortion | distortion / reference | factorisations | endpoint |")
print("|---|---|---|---|---|---|---|---|---|---|")
for case, num in poses:
    runs = {c: [] for c, _ in configs}
    for _ in range(reps):
        for c, args in configs:
            p = subprocess.run([exe, "case=" + case, "pose=" + num, "frames=21"] + args, capture_output=True, text=True)
            runs[c].append(json.loads(p.stdout.strip().splitlines()[-1]))
    ref = statistics.median(d["total_s"] for d in runs[configs[0][0]])
    refe = runs[configs[0][0]][0]["edge_mean"]
    for c, _ in configs:
        ds = runs[c]
        med = lambda key: statistics.median(d[key] for d in ds)
        print("| %s-%s | %s | %.3f | %.3f | %.3f | %.2f | %.4g | %.2f | %d | %.1e |" % (
            case, num, c, med("setup_s"), med("first_frame_s"), med("total_s"), med("total_s") / ref,
            ds[0]["edge_mean"], ds[0]["edge_mean"] / refe, ds[0]["factorizations"], ds[0]["endpoint_inplace"]))
