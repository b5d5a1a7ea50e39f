#!/usr/bin/env bash
# Point Morph on one process and on two MPI processes (issue 12): peak memory per process, the first
# frame (gather, plan, target, continuation) and a new frame, on a torus of N points read in two pieces.
# Writes Benchmarks/distributed_mpi.md (the table; DISTRIBUTED.md quotes it) and prints it.
#   bash Benchmarks/distributed.sh [N=1000000] [NODES=8192] [BUDGET: FrameCacheBudget in MiB, per process]
set -euo pipefail
here="$(cd "$(dirname "${BASH_SOURCE[0]}")/.." && pwd)"
build="${POINTMORPH_BUILD_DIR:-$here/build}"
export POINTMORPH_PLUGIN="$(cat "$build/PointMorphPlugin.path")"
n="${1:-1000000}"
nodes="${2:-8192}"
budget="${3:-}"
work="$(mktemp -d)"
trap 'rm -rf "$work"' EXIT
pvbatch "$here/Benchmarks/distributed.py" make "$work" "$n"
run() { # label, command...: each process's peak memory from /usr/bin/time, the JSON line from rank 0
  local label="$1"
  shift
  "$@" >"$work/$label.out" 2>"$work/$label.err" || { cat "$work/$label.err" >&2; exit 1; }
}
run serial /usr/bin/time -f "peak_kb %M" pvbatch "$here/Benchmarks/distributed.py" run "$work" "$nodes" $budget
run two mpiexec --allow-run-as-root --oversubscribe -n 2 /usr/bin/time -f "peak_kb %M" \
  pvbatch "$here/Benchmarks/distributed.py" run "$work" "$nodes" $budget
/usr/bin/python3 - "$work" "$here/Benchmarks/distributed_mpi.md" "$n" "$nodes" <<'EOF'
import json, os, re, sys, time
work, out, n, nodes = sys.argv[1], sys.argv[2], int(sys.argv[3]), int(sys.argv[4])
rows = {}
for label in ("serial", "two"):
    text = open(os.path.join(work, label + ".out")).read() + open(os.path.join(work, label + ".err")).read()
    result = json.loads([l for l in text.splitlines() if l.startswith("{")][0])
    result["peak_mb"] = [int(k) / 1024.0 for k in re.findall(r"peak_kb (\d+)", text)]
    rows[label] = result
s, t = rows["serial"], rows["two"]
load = open("/proc/loadavg").read().split()[:3]
lines = [
    "# Point Morph over MPI processes: measured (issue 12)",
    "",
    "`bash Benchmarks/distributed.sh %d %d` at %s UTC, load average %s (2 cores, shared: compare the"
    " ratios)." % (n, nodes, time.strftime("%Y-%m-%d %H:%M", time.gmtime()), " ".join(load)),
    "Torus of %d points (the paper's Figure 7 squeeze), source and target each read from a two-piece .pvtp with GlobalIds;"
    " %d nodes; peak memory of each pvbatch process (`/usr/bin/time`); first frame = gather, plan,"
    " target, continuation and the frame at t = 0.5; new frame = median of 5 further times; FrameCacheBudget"
    " %d MiB per process." % (n, nodes, s["frame_cache_budget"]),
    "",
    "| processes | points out | peak memory per process (MB) | first frame (s) | new frame (s) |",
    "| --- | --- | --- | --- | --- |",
    "| 1 | %d | %s | %.1f | %.3f |" % (s["points"], " / ".join("%.0f" % m for m in s["peak_mb"]),
                                       s["first_frame_s"], s["frame_s"]),
    "| 2 | %d | %s | %.1f | %.3f |" % (t["points"], " / ".join("%.0f" % m for m in t["peak_mb"]),
                                       t["first_frame_s"], t["frame_s"]),
    "",
    "Ratios (2 processes / 1): peak memory per process %.2f (largest process), new frame %.2f, first"
    " frame %.2f (the continuation is replicated, and two processes share the 2 cores)." % (
        max(t["peak_mb"]) / max(s["peak_mb"]), t["frame_s"] / s["frame_s"],
        t["first_frame_s"] / s["first_frame_s"]),
    "",
]
open(out, "w").write("\n".join(lines))
print("\n".join(lines))
EOF
