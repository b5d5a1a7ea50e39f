#!/usr/bin/python3
"""Issue 10's automatic model (NumberOfNodes = 0, Tolerance) against the fixed 2048-node model, one
PointMorphBench process per run, the configurations of a case alternated so that the machine's load hits
all alike.

    /usr/bin/python3 Benchmarks/automatic_model.py BENCH_EXE [REPS [scenes|bar|need [CASES]]] > table.md

(CASES: a comma-separated subset of the cases' case= values: strip, dent, rigid, horse, cat, human, torus,
sphere, cap, elbow, finger, twist, pinch, sheet, bar.)

Prints two Markdown tables (scenes, bar), or with need the table of Benchmarks/NODES_BY_NEED.md: the
same columns as the scenes for the fixed 2048-node model, nodes by need (GeometryOptions::placement =
Need) and, as the control, nodes by shape at the count the need chose.
1. The scenes of the issue: medians over REPS of set-up (build + setTarget) and continuation (the first
   frame, which runs the node loop and the path), their sum and its ratio to the fixed model, the error
   measure of the case (the RMS arc error against the exact shape for the strip, the mean edge
   distortion for the poses and the torus) and its ratio, the endpoint in place, the nodes kept and the
   node counts the loop solved.
2. The 180-degree bar 200 x 20 at Tolerance 1e-2 .. 1e-5 and the fixed 2048-node model: the worst
   distance over t = 0.05 .. 0.95 to the exact arc at t (the largest point distance after a
   least-squares alignment, over the diagonal), the largest EstimatedError over those frames and the
   ratio, the median time, the factorisations.
"""
import json
import statistics
import subprocess
import sys

exe = sys.argv[1]
reps = int(sys.argv[2]) if len(sys.argv) > 2 else 3

FIXED = ("nodes=2048",)
CASES = [
    ("partial bend 200x20", ["case=strip"], "arc_max",
     [FIXED, ("placement=auto", "tol=1e-3"), ("placement=auto", "tol=1.6e-3"), ("placement=auto", "tol=2e-3"),
      ("placement=auto", "tol=3e-3")]),
    ("torus 12000 rigid + dent", ["case=dent"], "edge_mean", [FIXED, ("placement=auto", "tol=1e-3")]),
    ("torus 12000 rigid (shortcut)", ["case=rigid"], "edge_mean", [FIXED, ("placement=auto", "tol=1e-3")]),
    ("horse_ref -> horse-01", ["case=horse", "pose=01"], "edge_mean",
     [FIXED, ("placement=auto", "tol=1e-2"), ("placement=auto", "tol=1e-3")]),
    ("cat-reference -> cat-01", ["case=cat", "pose=01"], "edge_mean",
     [FIXED, ("placement=auto", "tol=1e-2"), ("placement=auto", "tol=1e-3")]),
    # The other poses of ../shared/data (articulated as well) and the scenes near the articulated
    # boundary that are not (SMPL man -> woman, the Table 1 torus and sphere).
    ("horse_ref -> horse-03", ["case=horse", "pose=03"], "edge_mean", [FIXED, ("placement=auto", "tol=1e-3")]),
    ("horse_ref -> horse-08", ["case=horse", "pose=08"], "edge_mean", [FIXED, ("placement=auto", "tol=1e-3")]),
    ("cat-reference -> cat-05", ["case=cat", "pose=05"], "edge_mean", [FIXED, ("placement=auto", "tol=1e-3")]),
    ("cat-reference -> cat-07", ["case=cat", "pose=07"], "edge_mean", [FIXED, ("placement=auto", "tol=1e-3")]),
    ("SMPL man -> woman", ["case=human"], "edge_mean", [FIXED, ("placement=auto", "tol=1e-3")]),
    ("Table 1 torus 12000", ["case=torus"], "edge_mean", [FIXED, ("placement=auto", "tol=1e-3")]),
    ("Table 1 sphere 10088", ["case=sphere"], "edge_mean", [FIXED, ("placement=auto", "tol=1e-3")]),
    # A scene that placed none of the boundaries: a flat square into a spherical cap (its path starts as
    # sqrt(t): no step from the flat sheet converges, and the loop falls back to the fixed model).
    ("flat square -> cap 31x31", ["case=cap"], "edge_mean", [FIXED, ("placement=auto", "tol=1e-3")]),
    # Issue 23's scenes by code, none of which placed a boundary (PointMorphBench says what each is).
    ("tube bent 90 deg at an elbow", ["case=elbow"], "edge_mean", [FIXED, ("placement=auto", "tol=1e-3")]),
    ("finger: tube bent 40 deg at two joints", ["case=finger"], "edge_mean", [FIXED, ("placement=auto", "tol=1e-3")]),
    ("bar twisted 180 deg", ["case=twist"], "edge_mean", [FIXED, ("placement=auto", "tol=1e-3")]),
    ("sphere pinched at the equator", ["case=pinch"], "edge_mean", [FIXED, ("placement=auto", "tol=1e-3")]),
    ("sheet stretched 1.3", ["case=sheet"], "edge_mean", [FIXED, ("placement=auto", "tol=1e-3")]),
]

NEED_CASES = [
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


def scenes(cases):
    print("| case | model | nodes | levels | metric change | turn | set-up s | continuation s | total s | "
          "total / fixed | error | error / fixed | endpoint |")
    print("|---|---|---|---|---|---|---|---|---|---|---|---|---|")
    only = sys.argv[4].split(",") if len(sys.argv) > 4 else None  # case=... values to run
    for title, base, measure, configs in cases:
        if only and base[0].split("=")[1] not in only:
            continue
        runs = {c: [] for c in configs}
        for _ in range(reps):
            for c in configs:
                runs[c].append(run(base + list(c)))
        fixed = None
        for c in configs:
            rs = runs[c]
            if any("error" in r for r in rs):
                print("| %s | %s | | | | | | | %s | | |" % (title, " ".join(c), rs[0].get("error")))
                continue
            setup = statistics.median(r["setup_s"] for r in rs)
            cont = statistics.median(r["first_frame_s"] for r in rs)
            total = statistics.median(r["setup_s"] + r["first_frame_s"] for r in rs)
            err = rs[0][measure]
            if fixed is None:
                fixed = (total, err)
            levels = "/".join(str(int(v)) for v in rs[0].get("model_levels", [])) or "-"
            if rs[0].get("articulated"):
                levels += " articulated, K %d" % rs[0]["neighbors"]
            elif rs[0].get("fixed_model"):
                levels += " fixed model (stalled), K %d" % rs[0]["neighbors"]
            auto = "placement=auto" in c
            print("| %s | %s | %d | %s | %s | %s | %.3f | %.3f | %.3f | %.2f | %.3g | %.2f | %.1e |" % (
                title, " ".join(c), rs[0]["nodes_final"], levels,
                "%.3g" % rs[0]["metric_change"] if auto else "", "%.2f" % rs[0]["turn"] if auto else "",
                setup, cont, total, total / fixed[0], err,
                err / fixed[1] if fixed[1] else float("nan"), rs[0]["endpoint_inplace"]))
            sys.stdout.flush()


def bar():
    print()
    print("| model | nodes | levels | steps | factorisations | set-up + continuation s | worst error | "
          "largest estimate | estimate / error | estimate / error per frame |")
    print("|---|---|---|---|---|---|---|---|---|---|")
    configs = [("nodes=2048",)] + [("placement=auto", "tol=" + t) for t in ("1e-2", "1e-3", "1e-4", "1e-5")]
    runs = {c: [] for c in configs}
    for _ in range(reps):
        for c in configs:
            runs[c].append(run(["case=bar", "pathcheck=1", "pathref=exact"] + list(c)))
    for c in configs:
        rs = runs[c]
        r = rs[0]
        if "error" in r:
            print("| %s | | | | | | %s | | | |" % (" ".join(c), r["error"]))
            continue
        levels = "/".join(str(int(v)) for v in r.get("model_levels", [])) or "-"
        total = statistics.median(x["setup_s"] + x["first_frame_s"] for x in rs)
        est = r["estimated_max"]
        ratios = [e / d for e, d in zip(r["path_estimates"], r["path_errors"]) if d > 0 and e >= 0]
        print("| %s | %d | %s | %d | %d | %.3f | %.2e | %s | %s | %s |" % (
            " ".join(c), r["nodes_final"], levels, r["continuation_steps"], r["factorizations"], total,
            r["path_error_max"], "%.2e" % est if est > 0 else "-",
            "%.2f" % (est / r["path_error_max"]) if est > 0 else "-",
            "%.2f-%.2f" % (min(ratios), max(ratios)) if ratios else "-"))
        sys.stdout.flush()


if len(sys.argv) <= 3 or sys.argv[3] == "scenes":
    scenes(CASES)
if len(sys.argv) > 3 and sys.argv[3] == "need":
    scenes(NEED_CASES)
if len(sys.argv) <= 3 or sys.argv[3] == "bar":
    bar()
