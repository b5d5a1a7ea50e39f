#!/usr/bin/python3
"""Issue 10, the poses: the fixed model's parameters swept on horse_ref -> horse-01 and
cat-reference -> cat-01 (node count by shape x continuation steps x Gauss-Newton iterations per step),
one PointMorphBench process per run, with the fixed 2048 x 5 x 2 model run again every few
configurations, so that each row's time is a ratio to reference runs close to it in time.

    /usr/bin/python3 Benchmarks/pose_sweep.py BENCH_EXE [POSES [NODES [STEPS [ITERS [EXTRA]]]]] > table.md

POSES: comma-separated horse,cat; NODES, STEPS, ITERS: comma-separated lists (512,1024,1536,2048;
1,2,3,4,5; 1,2,3). EXTRA: further bench arguments (space-separated) added to every non-reference run,
e.g. "placement=auto tol=1e-2". Prints one Markdown table per pose: set-up (build + setTarget),
continuation (the first frame), total, total / reference, mean edge distortion over 21 frames and its
ratio, factorisations, endpoint in place (of the diagonal). Rows within 1.2x distortion and at most half
the reference time are marked.

    /usr/bin/python3 Benchmarks/pose_sweep.py BENCH_EXE POSES N:S:I,N:S:I,... REPS

The candidates only (nodes:steps:iterations, the first one the reference), REPS rounds alternated,
medians: one table row per pose and candidate.
"""
import json
import statistics
import subprocess
import sys

exe = sys.argv[1]
poses = (sys.argv[2] if len(sys.argv) > 2 else "horse,cat").split(",")
nodes = [int(v) for v in (sys.argv[3] if len(sys.argv) > 3 and ":" not in sys.argv[3]
                          else "512,1024,1536,2048").split(",")]
steps = [int(v) for v in (sys.argv[4] if len(sys.argv) > 4 else "1,2,3,4,5").split(",")]
iters = [int(v) for v in (sys.argv[5] if len(sys.argv) > 5 else "1,2,3").split(",")]
extra = sys.argv[6].split() if len(sys.argv) > 6 else []
REF = ["nodes=2048", "steps=5", "iters=2"]
BASE = {"horse": ["case=horse", "pose=01"], "cat": ["case=cat", "pose=01"]}


def run(args):
    p = subprocess.run([exe, "frames=21"] + args, capture_output=True, text=True)
    try:
        return json.loads(p.stdout.strip().splitlines()[-1])
    except (IndexError, ValueError):
        return {"error": p.stderr.strip()[-200:]}




def candidates(configs, reps):
    print("| pose | nodes x steps x iterations | set-up s | continuation s | total s | total / reference | "
          "edge distortion | distortion / reference | factorisations | endpoint |")
    print("|---|---|---|---|---|---|---|---|---|---|")
    for pose in poses:
        runs = {c: [] for c in configs}
        for _ in range(reps):
            for c in configs:
                n, s, i = c.split(":")
                runs[c].append(run(BASE[pose] + ["nodes=" + n, "steps=" + s, "iters=" + i]))
        ref = statistics.median(r["setup_s"] + r["first_frame_s"] for r in runs[configs[0]])
        refe = runs[configs[0]][0]["edge_mean"]
        for c in configs:
            rs = runs[c]
            total = statistics.median(r["setup_s"] + r["first_frame_s"] for r in rs)
            setup = statistics.median(r["setup_s"] for r in rs)
            print("| %s | %s | %.3f | %.3f | %.3f | %.2f | %.4g | %.2f | %d | %.1e |" % (
                pose, c.replace(":", " x "), setup, total - setup, total, total / ref, rs[0]["edge_mean"],
                rs[0]["edge_mean"] / refe, rs[0]["factorizations"], rs[0]["endpoint_inplace"]))
            sys.stdout.flush()


if len(sys.argv) > 3 and ":" in sys.argv[3]:
    candidates(sys.argv[3].split(","), int(sys.argv[4]) if len(sys.argv) > 4 else 3)
    sys.exit(0)

for pose in poses:
    base = BASE[pose]
    configs = [(n, s, i) for n in nodes for s in steps for i in iters]
    refs, rows = [], []
    for k, (n, s, i) in enumerate(configs):
        if k % 5 == 0:
            refs.append(run(base + REF))
        rows.append(((n, s, i), run(base + ["nodes=%d" % n, "steps=%d" % s, "iters=%d" % i] + extra),
                     len(refs) - 1))
    refs.append(run(base + REF))
    reft = [r["setup_s"] + r["first_frame_s"] for r in refs]
    refe = refs[0]["edge_mean"]
    print("\n%s (reference 2048 x 5 x 2: median total %.3f s over %d runs, edge distortion %.4g)\n" % (
        pose, statistics.median(reft), len(refs), refe))
    print("| nodes | steps | iterations | set-up s | continuation s | total s | total / reference | "
          "edge distortion | distortion / reference | factorisations | endpoint | <=1.2x and >=2x |")
    print("|---|---|---|---|---|---|---|---|---|---|---|---|")
    for (n, s, i), r, j in rows:
        if "error" in r:
            print("| %d | %d | %d | | | | | %s | | | | |" % (n, s, i, r["error"]))
            continue
        total = r["setup_s"] + r["first_frame_s"]
        near = statistics.median(reft[j:j + 2])  # the references just before and after
        ok = r["edge_mean"] <= 1.2 * refe and total <= 0.5 * near
        print("| %d | %d | %d | %.3f | %.3f | %.3f | %.2f | %.4g | %.2f | %d | %.1e | %s |" % (
            n, s, i, r["setup_s"], r["first_frame_s"], total, total / near, r["edge_mean"],
            r["edge_mean"] / refe, r["factorizations"], r["endpoint_inplace"], "**yes**" if ok else ""))
        sys.stdout.flush()
