#!/usr/bin/python3
"""Run the PointMorph benchmark configurations, one process each, into Benchmarks/out/.

    /usr/bin/python3 Benchmarks/bench.py BENCH_EXE OUTDIR [--quick] [--with-1m]

Each configuration is one PointMorphBench process (so ru_maxrss is that configuration's peak); its JSON
line goes to OUTDIR/results.jsonl with the group and label added. Also records the machine and its load.
"""
import json
import os
import platform
import subprocess
import sys
import time

exe, out = sys.argv[1], sys.argv[2]
quick = "--quick" in sys.argv
with1m = "--with-1m" in sys.argv
os.makedirs(out, exist_ok=True)
env = dict(os.environ)
# Core threads come from POINTMORPH_THREADS (OMP_NUM_THREADS is only a fallback; Core has no OpenMP)
env.setdefault("POINTMORPH_THREADS", str(os.cpu_count() or 2))
results_path = os.path.join(out, "results.jsonl")
open(results_path, "w").close()


def cpu_model():
    try:
        for line in open("/proc/cpuinfo"):
            if line.startswith("model name"):
                return line.split(":", 1)[1].strip()
    except OSError:
        pass
    return platform.processor()


def uptime():
    return subprocess.run(["uptime"], capture_output=True, text=True).stdout.strip()


machine = {"nproc": os.cpu_count(), "cpu": cpu_model(), "uptime_start": uptime(),
           "threads": env["POINTMORPH_THREADS"], "quick": quick, "date": time.strftime("%Y-%m-%d %H:%M:%S"),
           "mem_total_gb": round(os.sysconf("SC_PAGE_SIZE") * os.sysconf("SC_PHYS_PAGES") / 2**30, 1)}
here = os.path.dirname(os.path.abspath(__file__))
if os.environ.get("BENCH_GIT"):  # built from an exported tree: say which commit it is
    machine["git"], machine["core_dirty"] = os.environ["BENCH_GIT"], False
else:
    try:
        machine["git"] = subprocess.run(["git", "rev-parse", "--short", "HEAD"], capture_output=True,
                                        text=True, cwd=here).stdout.strip()
        machine["core_dirty"] = bool(subprocess.run(["git", "status", "--porcelain", "Core"], capture_output=True,
                                                    text=True, cwd=os.path.join(here, "..")).stdout.strip())
    except OSError:
        pass


def run(group, label, timeout=300, extra_env=None, **kw):
    if group == "sweep" and not kw.get("solver") == "cg":
        kw["dump"] = os.path.join(out, "mid_%s_%s.bin" % (kw["case"], label.replace(" ", "_").replace("=", "")))
    args = [exe] + ["%s=%s" % (k, v) for k, v in kw.items()] + ["label=" + label]
    t0 = time.time()
    try:
        p = subprocess.run(args, capture_output=True, text=True, timeout=timeout, env=dict(env, **(extra_env or {})))
        line = p.stdout.strip().splitlines()[-1] if p.stdout.strip() else "{}"
        d = json.loads(line)
        if p.returncode != 0 and "error" not in d:
            d["error"] = "exit %d: %s" % (p.returncode, p.stderr[-300:])
    except subprocess.TimeoutExpired:
        d = {"case": kw.get("case"), "error": "timed out after %d s" % timeout, "timeout_s": timeout}
    d["group"], d["label"], d["wall_s"] = group, label, time.time() - t0
    d["args"] = kw
    d["env"] = extra_env or {}
    with open(results_path, "a") as f:
        f.write(json.dumps(d) + "\n")
    msg = d.get("error") or "setup %.2fs first %.2fs frame %.3fs" % (
        d.get("setup_s", 0), d.get("first_frame_s", 0), d.get("further_frame_median_s", 0))
    print("[%6.1fs] %-7s %-28s %s" % (d["wall_s"], group, label, msg), flush=True)
    return d


paper_rows = [("bar", 512), ("torus", 1024), ("sphere", 2048)]
F = 10 if quick else 100
# --- Table 1 rows: ours (defaults, the paper's node count), the paper's reading, the paper's reading
# with our solver (CG is its bi-conjugate-gradient stand-in; it is slow, so fewer frames + a time limit).
for case, nodes in paper_rows:
    if quick and case == "sphere":
        continue
    run("table", "ours", case=case, nodes=nodes, frames=F, lowerbound=1)
    # the automatic model (issue 10: NumberOfNodes = 0, Tolerance 1e-3): it picks its own nodes and steps
    run("table", "auto", case=case, nodes=0, placement="auto", tol="1e-3", frames=F)
    run("table", "paper-cholmod", case=case, nodes=nodes, frames=F, basis="linear", update="naive", steps=10)
    run("table", "paper-cg", timeout=40, case=case, nodes=nodes, frames=3, basis="linear",
        update="naive", steps=10, solver="cg")

# --- the same rows with POINTMORPH_THREADS=1 and with the default thread count, back to back: the
# machine is shared, and under load two fork-join threads may lose to one
for case, nodes in paper_rows[:1 if quick else 3]:
    for lab, e in [("ours 1 thread", {"POINTMORPH_THREADS": "1"}),
                   ("ours default threads", {"POINTMORPH_THREADS": env["POINTMORPH_THREADS"]})]:
        run("threads", lab, extra_env=e, case=case, nodes=nodes, frames=10 if quick else 20, lowerbound=1)

# --- real pairs (default options: automatic nodes)
for case in (["human"] if quick else ["horse", "cat", "human"]):
    run("real", "ours", case=case, frames=5 if quick else 15)

# --- sweeps around the default at the paper's node count (one parameter at a time)
sweeps = {
    "bar": dict(base=dict(nodes=512), nodes=[256, 512, 1024, 2048, 4000], steps=[1, 2, 5, 10, 20],
                iters=[1, 2, 3], final=[0, 1, 2], K=[12, 16, 24, 32, 40],
                solver=["supernodal", "simplicial", "cg"]),
    "torus": dict(base=dict(nodes=1024), nodes=[256, 512, 1024, 2048], steps=[1, 2, 5, 10, 20],
                  iters=[1, 2, 3], final=[0, 1, 2], K=[12, 16, 24, 32, 40],
                  solver=["supernodal", "simplicial", "cg"]),
}
if quick:
    sweeps = {"bar": dict(base=dict(nodes=512), nodes=[256, 1024], steps=[1, 5, 10], iters=[1], final=[0], K=[16],
                          solver=["simplicial"])}
# Core defaults (MorphOptions.h): 5 steps x 2 iterations, no extra final iteration (the last step iterates
# to convergence anyway), K 24, supernodal
defaults = dict(nodes=None, steps=5, iters=2, final=0, K=24, solver="supernodal")
for case, sw in sweeps.items():
    base = sw["base"]
    run("sweep", "default", case=case, frames=10 if quick else 20, **base)
    if case == "torus":
        # the torus has no closed-form in-betweens: a finer, more converged run is the reference
        run("sweep", "reference", timeout=400, case=case, frames=3, nodes=2048, steps=10, iters=3, final=2,
            K=24)
    for param in ["nodes", "steps", "iters", "final", "K", "solver"]:
        for v in sw[param]:
            if v == base.get(param, defaults[param]):
                continue
            kw = dict(base)
            kw[param] = v
            # combinations that cost more than the budget allows on 2 cores: cut by time
            tmo = 30 if param == "solver" and v == "cg" else 240
            run("sweep", "%s=%s" % (param, v), timeout=tmo, case=case, frames=3 if v == "cg" else (10 if quick or case == "torus" else 20),
                **kw)
    # the automatic model (issue 10) at three tolerances: its own nodes and steps, no base options
    for tol in ["1e-2", "1e-3", "1e-4"]:
        run("sweep", "auto tol=%s" % tol, case=case, frames=10 if quick or case == "torus" else 20, nodes=0,
            placement="auto", tol=tol)
    if not quick:
        # a few combined points toward the fast corner (candidates for the Pareto front)
        for kw in [dict(nodes=256, steps=2, iters=1), dict(nodes=512, steps=5, iters=1),
                   dict(nodes=256, steps=1, iters=1, K=16)]:
            label = " ".join("%s=%s" % i for i in kw.items())
            run("sweep", label, case=case, frames=10, **dict(base, **kw))

# --- scale: setup, memory and per-frame cost against surfels (8192 nodes; one continuation step so that
# the 20 factorisations of the default continuation do not eat the budget; a frame's cost does not
# depend on the number of steps)
if not quick:
    for n in [12000, 100000]:
        run("scale", "n=%d" % n, timeout=400, case="scale", n=n, nodes=8192, steps=1, iters=1, frames=6,
            metrics=0)
if with1m:
    run("scale", "n=1000000 setup only", timeout=900, case="scale", n=1000000, nodes=8192, setuponly=1,
        metrics=0)

machine["uptime_end"] = uptime()
with open(os.path.join(out, "machine.json"), "w") as f:
    json.dump(machine, f, indent=1)
