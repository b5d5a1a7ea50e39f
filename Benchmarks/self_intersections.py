# pvbatch: self-intersections of the physical morph against the linear blend (issue 13), per frame, on the
# horse and cat poses of ../shared/data and the shipped SMPL pair, with the cost of the count per frame.
#   pvbatch Benchmarks/self_intersections.py [PLUGIN.so] [--quick] [--data DIR] [--no-report] [--from-json]
# Counts with the filter's CountSelfIntersections (field data SelfIntersections: intersecting pairs of
# triangles sharing no point) at t = 0, 0.05, ..., 1, and from its cell array SelfIntersecting also the
# issue's measure, self-intersecting edges (see edges_through_triangles). Times a frame with the count
# off and on, alternating, at t = 0.25, 0.5, 0.75. Writes Benchmarks/out/self_intersections.json,
# Benchmarks/self_intersections.md, and that table into Benchmarks/REPORT.md between its markers
# (replaced on a rerun; report.py rewrites REPORT.md without it, so after run.sh rerun this, with
# --from-json to rewrite the tables from Benchmarks/out/self_intersections.json without measuring).
import json
import os
import platform
import subprocess
import sys
import time

import numpy as np
from paraview.simple import Delete, LoadPlugin, OpenDataFile
from vtkmodules.util import numpy_support

HERE = os.path.dirname(os.path.abspath(__file__))
ROOT = os.path.dirname(HERE)
args = sys.argv[1:]
quick = "--quick" in args
write_report = "--no-report" not in args
data = os.path.join(ROOT, "..", "shared", "data")
if "--data" in args:
    data = args[args.index("--data") + 1]
from_json = "--from-json" in args  # rewrite the tables from the last run's JSON, without measuring
out_dir = os.path.join(HERE, "out")
plugin = next((a for a in args if a.endswith(".so")), os.environ.get("POINTMORPH_PLUGIN", ""))
if not plugin:
    path_file = os.path.join(ROOT, "build", "PointMorphPlugin.path")
    plugin = open(path_file).read().strip() if os.path.exists(path_file) else ""
if not from_json:
    if not os.path.exists(plugin):
        raise SystemExit("PointMorph plugin not found: pass PLUGIN.so or set POINTMORPH_PLUGIN")
    LoadPlugin(plugin, ns=globals())

PAIRS = [("horse_ref -> horse-01", "horse/horse_ref.obj", "horse/horse-01.obj"),
         ("horse_ref -> horse-03", "horse/horse_ref.obj", "horse/horse-03.obj"),
         ("horse_ref -> horse-08", "horse/horse_ref.obj", "horse/horse-08.obj"),
         ("cat-reference -> cat-01", "cat/cat-reference.obj", "cat/cat-01.obj"),
         ("cat-reference -> cat-05", "cat/cat-reference.obj", "cat/cat-05.obj"),
         ("cat-reference -> cat-07", "cat/cat-reference.obj", "cat/cat-07.obj"),
         ("human_man -> human_woman", "DATA:human_man.obj", "DATA:human_woman.obj")]
if quick:
    PAIRS = [PAIRS[4]]
STEP_TIMES = [round(0.05 * i, 2) for i in range(21)]
QUARTERS = [0.25, 0.5, 0.75]
REPEATS = 3 if quick else 7


def resolve(path):
    return os.path.join(ROOT, "Data", path[5:]) if path.startswith("DATA:") else os.path.join(data, path)


def triangles_of(mesh):
    """(n, 3) point ids of the polygons (all triangles in these OBJ files) and the first polygon's cell id."""
    polys = mesh.GetPolys()
    offsets = numpy_support.vtk_to_numpy(polys.GetOffsetsArray())
    if np.any(np.diff(offsets) != 3):
        raise SystemExit("a polygon that is not a triangle: edges_through_triangles assumes triangles")
    ids = numpy_support.vtk_to_numpy(polys.GetConnectivityArray()).reshape(-1, 3)
    return ids, mesh.GetNumberOfVerts() + mesh.GetNumberOfLines()


def edges_through_triangles(xyz, tris, marked):
    """The issue's measure: mesh edges that pass through a triangle containing neither end point. Only the
    triangles the filter marked (SelfIntersecting > 0) are searched, edges and triangles alike: an edge
    through a triangle B belongs to two triangles A, and B is marked with the A that shares no point with
    it. (An edge whose two triangles both share a point with B is missed; those pairs are excluded from
    the pair count too.)"""
    if len(marked) == 0:
        return 0
    m = tris[marked]
    edges = np.unique(np.sort(np.concatenate([m[:, [0, 1]], m[:, [1, 2]], m[:, [2, 0]]]), axis=1), axis=0)
    p0, p1 = xyz[edges[:, 0]][:, None, :], xyz[edges[:, 1]][:, None, :]  # (E, 1, 3)
    a, b, c = (xyz[m[:, k]][None, :, :] for k in range(3))  # (1, T, 3)
    # Moller-Trumbore for the segment p0 + s (p1 - p0), s in [0, 1]
    d = p1 - p0
    e1, e2 = b - a, c - a
    h = np.cross(d, e2)
    det = np.sum(e1 * h, axis=2)
    ok = np.abs(det) > 1e-300
    inv = np.where(ok, 1.0 / np.where(ok, det, 1.0), 0.0)
    sv = p0 - a
    u = inv * np.sum(sv * h, axis=2)
    q = np.cross(sv, e1)
    v = inv * np.sum(d * q, axis=2)
    s = inv * np.sum(e2 * q, axis=2)
    hit = ok & (u >= 0) & (v >= 0) & (u + v <= 1) & (s >= 0) & (s <= 1)
    touches = (edges[:, 0][:, None, None] == m[None, :, :]).any(axis=2) | \
        (edges[:, 1][:, None, None] == m[None, :, :]).any(axis=2)
    return int(np.count_nonzero((hit & ~touches).any(axis=1)))


def frame(morph, t):
    # the proxy's own UpdatePipeline: paraview.simple.UpdatePipeline(time=0.0) drops the time (it tests
    # "if time:") and serves the frame of the time requested before
    morph.UpdatePipeline(t)
    out = morph.GetClientSideObject().GetOutputDataObject(0)
    assert out.GetFieldData().GetArray("MorphTime").GetValue(0) == t
    return out


def counts(morph, t):
    out = frame(morph, t)
    pairs = int(out.GetFieldData().GetArray("SelfIntersections").GetValue(0))
    partners = numpy_support.vtk_to_numpy(out.GetCellData().GetArray("SelfIntersecting"))
    tris, first = triangles_of(out)
    marked = np.nonzero(partners[first:first + len(tris)] > 0)[0]
    xyz = numpy_support.vtk_to_numpy(out.GetPoints().GetData()).astype(np.float64)
    return {"t": t, "pairs": pairs, "triangles_marked": int(len(marked)),
            "edges": edges_through_triangles(xyz, tris, marked)}, len(tris), set(marked.tolist())


def timed(morph, t, count):
    morph.CountSelfIntersections = count  # a property change re-executes the filter: a new FillOutput
    start = time.perf_counter()
    morph.UpdatePipeline(t)
    return time.perf_counter() - start


def median(v):
    v = sorted(v)
    return v[len(v) // 2] if len(v) % 2 else 0.5 * (v[len(v) // 2 - 1] + v[len(v) // 2])


def machine():
    cpu = platform.processor()
    for line in open("/proc/cpuinfo"):
        if line.startswith("model name"):
            cpu = line.split(":", 1)[1].strip()
            break
    git = subprocess.run(["git", "rev-parse", "--short", "HEAD"], capture_output=True, text=True,
                         cwd=ROOT).stdout.strip()
    dirty = bool(subprocess.run(["git", "status", "--porcelain", "Filters"], capture_output=True, text=True,
                                cwd=ROOT).stdout.strip())
    return {"nproc": os.cpu_count(), "cpu": cpu, "date": time.strftime("%Y-%m-%d %H:%M:%S UTC", time.gmtime()),
            "git": git + (" (Filters modified)" if dirty else ""),
            "threads": os.environ.get("POINTMORPH_THREADS", os.environ.get("OMP_NUM_THREADS", "default")),
            "load_start": subprocess.run(["uptime"], capture_output=True, text=True).stdout.strip()}


def measure():
    info = machine()
    results = []
    for name, src_path, tgt_path in PAIRS:
        src = OpenDataFile(resolve(src_path))
        tgt = OpenDataFile(resolve(tgt_path))
        morph = PointMorph(Input=src, Target=tgt)  # noqa: F821 (from the plugin)
        morph.CountSelfIntersections = 1
        row = {"pair": name}
        marks = {}  # method -> t -> the triangles marked (SelfIntersecting > 0)
        for method in ("Physical", "Linear"):
            morph.Method = method
            start = time.perf_counter()
            morph.UpdatePipeline(0.0)  # the physical continuation runs here, once
            row[method + "_first_frame_s"] = time.perf_counter() - start
            row[method], marks[method] = [], {}
            for t in STEP_TIMES:
                c, row["triangles"], marks[method][t] = counts(morph, t)
                row[method].append(c)
            # cost: the same frame with the count off and on, alternating (a ratio within one run)
            off, on = [], []
            for t in QUARTERS:
                for _ in range(REPEATS):
                    off.append(timed(morph, t, 0))
                    on.append(timed(morph, t, 1))
            row[method + "_frame_off_s"] = median(off)
            row[method + "_frame_on_s"] = median(on)
            morph.CountSelfIntersections = 1
        # triangles marked at t that are marked in neither input (the blend's ends are the inputs themselves)
        inputs = marks["Linear"][0.0] | marks["Linear"][1.0]
        for method in ("Physical", "Linear"):
            for c in row[method]:
                c["new_triangles"] = len(marks[method][c["t"]] - inputs)
        results.append(row)
        print(json.dumps({k: v for k, v in row.items() if not isinstance(v, list)}), flush=True)
        for p in (morph, tgt, src):
            Delete(p)
    info["load_end"] = subprocess.run(["uptime"], capture_output=True, text=True).stdout.strip()

    os.makedirs(out_dir, exist_ok=True)
    with open(os.path.join(out_dir, "self_intersections.json"), "w") as f:
        json.dump({"machine": info, "results": results, "quarters": QUARTERS, "repeats": REPEATS}, f, indent=1)
    return info, results


if from_json:
    with open(os.path.join(out_dir, "self_intersections.json")) as f:
        saved = json.load(f)
    info, results = saved["machine"], saved["results"]
    QUARTERS, REPEATS = saved.get("quarters", QUARTERS), saved.get("repeats", REPEATS)
else:
    info, results = measure()


def at(series, t):
    return next(c for c in series if abs(c["t"] - t) < 1e-9)


BEGIN = "<!-- self-intersections: written by Benchmarks/self_intersections.py -->"
END = "<!-- end of self-intersections -->"
both = [(c["pairs"], c["edges"]) for r in results for m in ("Physical", "Linear") for c in r[m]]
ratio = sum(p for p, e in both) / max(1, sum(e for p, e in both))
md = [BEGIN, "## Self-intersections: physical morph against the linear blend (issue 13)", "",
      "Generated by `pvbatch Benchmarks/self_intersections.py` (raw JSON in `Benchmarks/out/`), default "
      "options, counted by the filter's CountSelfIntersections.", "",
      "- *pairs*: field data SelfIntersections, the pairs of triangles that intersect (cross, touch or "
      "overlap) and share no point.",
      "- *edges*: the issue's hand measure, mesh edges passing through a triangle that contains neither end "
      "point (searched among the triangles the cell array SelfIntersecting marks). Two triangles that cross "
      "have an edge of one through the other, so pairs and edges are 0 together; over all frames here "
      "there are %.2f pairs per edge." % ratio,
      "- *new*: triangles marked at t that are marked in neither input: the inputs themselves intersect "
      "(column *inputs*), and a morph that keeps their contacts shows them in between.", "",
      "- machine: %s CPUs (`nproc`), `%s`, Core threads %s; commit %s; run %s" % (
          info["nproc"], info["cpu"], info["threads"], info["git"], info["date"]),
      "- load at start: `%s`; at end: `%s`" % (info["load_start"], info["load_end"]),
      "- The machine is shared with other engineers compiling: compare the cost columns as ratios.", "",
      "Values at t = 0.25 / 0.5 / 0.75:", "",
      "| pair | triangles | inputs: pairs t = 0 / 1 | physical pairs | blend pairs | physical edges | "
      "blend edges | physical new | blend new | physical max pairs (t) | blend max pairs (t) |",
      "|---|---|---|---|---|---|---|---|---|---|---|"]
for r in results:
    ph, li = r["Physical"], r["Linear"]
    q = lambda s, key: " / ".join(str(at(s, t)[key]) for t in QUARTERS)
    inner = lambda s: max((c for c in s if 0.0 < c["t"] < 1.0), key=lambda c: c["pairs"])
    md.append("| %s | %d | %d / %d | %s | %s | %s | %s | %s | %s | %d (%.2f) | %d (%.2f) |" % (
        r["pair"], r["triangles"], at(li, 0.0)["pairs"], at(li, 1.0)["pairs"], q(ph, "pairs"), q(li, "pairs"),
        q(ph, "edges"), q(li, "edges"), q(ph, "new_triangles"), q(li, "new_triangles"), inner(ph)["pairs"],
        inner(ph)["t"], inner(li)["pairs"], inner(li)["t"]))
md += ["", "*max*: the most pairs over t = 0.05, 0.1, ..., 0.95."]
cat5 = next((r for r in results if r["pair"] == "cat-reference -> cat-05"), None)
if cat5:
    edges = lambda m: " / ".join(str(at(cat5[m], t)["edges"]) for t in QUARTERS)
    md += ["", "Against the issue's hand count on cat-reference -> cat-05 (self-intersecting edges at t = 0.25 / "
           "0.5 / 0.75: physical 0 / 0 / 0, blend 1 / 0 / 6): here physical %s, blend %s edges. The blend's 0 "
           "at t = 0.5 agrees, and the physical morph is below the blend at t = 0.25 and 0.75, but neither "
           "is 0: the inputs intersect themselves (%d pairs at t = 0, %d at t = 1; cat-reference's sit at "
           "the closed mouth, where the lips cross, as a render coloured by SelfIntersecting shows), and a "
           "morph that keeps that contact counts it in between. A count by eye misses crossings a few "
           "triangles wide; *new* leaves the inputs' triangles out." % (
               edges("Physical"), edges("Linear"), at(cat5["Linear"], 0.0)["pairs"],
               at(cat5["Linear"], 1.0)["pairs"])]
md += ["", "Cost of the count per frame: medians over t = 0.25, 0.5, 0.75 x %d repeats of one frame request "
       "(the filter re-executed by toggling the property; the physical frame is served from the cached path), "
       "count off and on alternating." % REPEATS, "",
       "| pair | triangles | method | frame, count off, s | frame, count on, s | count s | on / off |",
       "|---|---|---|---|---|---|---|"]
for r in results:
    for method in ("Physical", "Linear"):
        off, on = r[method + "_frame_off_s"], r[method + "_frame_on_s"]
        md.append("| %s | %d | %s | %.2e | %.2e | %.2e | %.1f |" % (
            r["pair"], r["triangles"], method, off, on, on - off, on / off))
costs = [r[m + "_frame_on_s"] - r[m + "_frame_off_s"] for r in results for m in ("Physical", "Linear")]
ratios = [r[m + "_frame_on_s"] / r[m + "_frame_off_s"] for r in results for m in ("Physical", "Linear")]
md += ["", "A count costs %.3f to %.3f s here, %.0f to %.0f times the frame without it: CountSelfIntersections "
       "is off by default." % (min(costs), max(costs), min(ratios), max(ratios))]
md += ["", "Every 0.05 (pairs physical / blend):", ""]
for r in results:
    md.append("- %s: %s" % (r["pair"], ", ".join(
        "%.2f: %d / %d" % (p["t"], p["pairs"], l["pairs"]) for p, l in zip(r["Physical"], r["Linear"]))))
md += ["", END]
section = "\n".join(md) + "\n"
with open(os.path.join(HERE, "self_intersections.md"), "w") as f:
    f.write(section)
report = os.path.join(HERE, "REPORT.md")
if write_report and not quick:
    text = open(report).read() if os.path.exists(report) else ""
    if BEGIN in text and END in text:
        text = text[:text.index(BEGIN)] + section + text[text.index(END) + len(END):].lstrip("\n")
    else:
        text = text.rstrip("\n") + "\n\n" + section
    open(report, "w").write(text)
print(section)
