#!/usr/bin/python3
"""Issue 10's node-placement comparison: the fixed 2048-node model against nodes by need (and, as the
control, nodes by shape at the count the need chose), one PointMorphBench process per run, the
configurations of a case alternated (A/B/C, A/B/C, ...) so that the machine's load hits all alike.

    /usr/bin/python3 Benchmarks/nodes_by_need.py BENCH_EXE [REPS] > table.md

Prints a Markdown table: medians over REPS of set-up (build + setTarget) and continuation (the first
frame, t = 0), their sum and its ratio to the fixed model, the error measure of the case (the arc error
against the exact shape for the strips and the bar, the mean edge distortion for the poses and the
torus) and its ratio, the endpoint, the node count.
"""
import json
import statistics
import subprocess
import sys

exe = sys.argv[1]
reps = int(sys.argv[2]) if len(sys.argv) > 2 else 3

CASES = [
    ("partial bend 200x20", ["case=strip"], "arc_max", [("nodes=2048",), ("placement=need",), ("nodes=265",)]),
    ("bar 180 deg 200x20", ["case=bar"], "arc_max", [("nodes=2048",), ("placement=need",), ("nodes=288",)]),
    ("horse_ref -> horse-01", ["case=horse", "pose=01"], "edge_mean",
     [("nodes=2048",), ("placement=need",), ("placement=need", "nodes=1024"), ("nodes=1024",)]),
    ("cat-reference -> cat-01", ["case=cat", "pose=01"], "edge_mean",
     [("nodes=2048",), ("placement=need",), ("placement=need", "nodes=1024"), ("nodes=1024",)]),
    ("torus 12000 rigid + dent", ["case=dent"], "edge_mean", [("nodes=2048",), ("placement=need",), ("nodes=256",)]),
    ("torus 12000 rigid (shortcut)", ["case=rigid"], "edge_mean", [("nodes=2048",), ("placement=need",)]),
]


def run(args):
    p = subprocess.run([exe, "frames=21"] + list(args), capture_output=True, text=True)
    return json.loads(p.stdout.strip().splitlines()[-1])


print("| case | model | nodes | set-up s | continuation s | total s | total / fixed | error | error / fixed | endpoint |")
print("|---|---|---|---|---|---|---|---|---|---|")
for title, base, measure, configs in CASES:
    runs = {c: [] for c in configs}
    for _ in range(reps):
        for c in configs:
            runs[c].append(run(base + list(c)))
    fixed = None
    for c in configs:
        rs = runs[c]
        if any("error" in r for r in rs):
            print("| %s | %s | | | | | | %s | | |" % (title, " ".join(c), rs[0].get("error")))
            continue
        setup = statistics.median(r["setup_s"] for r in rs)
        cont = statistics.median(r["first_frame_s"] for r in rs)
        total = statistics.median(r["setup_s"] + r["first_frame_s"] for r in rs)
        err = rs[0][measure]
        if fixed is None:
            fixed = (total, err)
        ratio_err = err / fixed[1] if fixed[1] else float("nan")
        print("| %s | %s | %d | %.3f | %.3f | %.3f | %.2f | %.3g | %.2f | %.1e |" % (
            title, " ".join(c), rs[0]["nodes"], setup, cont, total, total / fixed[0], err, ratio_err,
            rs[0]["endpoint_inplace"]))
    sys.stdout.flush()
