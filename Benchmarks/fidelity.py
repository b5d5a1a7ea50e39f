# pvpython: mesh-scale fidelity of the PointMorph path against ARAP-c / Poisson interpolation
# (Benchmarks/arap_baseline.py) and the linear blend, on the horse and cat poses of ../shared/data and the
# SMPL man raising his left arm (Plugin/Scripts/pointmorph_poses.py). Writes a Markdown report to stdout
# (and --json PATH, the raw numbers).
#
#   pvpython Benchmarks/fidelity.py [--pairs horse-01,cat-05,...] [--methods pointmorph,arap,arap-bfs,linear]
#                                   [--nodes [512,1024,2048,4096,all]] [--no-vertices] [--no-probe]
#                                   [--data DIR] [--plugin PointMorph.so] [--json PATH]
#
# Pairs: horse-NN (horse_ref -> horse-NN.obj, every one present by default), cat-NN (cat-reference ->
# cat-NN.obj, likewise), arm-DEG (the SMPL man of Data/human_man.obj -> the same man with the left arm
# raised DEG degrees; arm-150 and arm-90 by default). Methods: PointMorph at its default properties, ARAP-c
# with the rotation walk on the minimum spanning tree of relative rotations (arap) and on the face adjacency
# breadth first (arap-bfs), the linear blend. Measures at t = 0.25, 0.5, 0.75, against the values
# interpolated between the inputs (l0, l1 edge lengths, theta0, theta1 signed dihedral angles, a0, a1
# triangle areas):
#   edge   mean over edges |l - l_t| / l_t, l_t = (1 - t) l0 + t l1 (Shapes::edgeLengthDeviation's measure)
#   edge'  the same against sqrt((1 - t) l0^2 + t l1^2)
#   bend   mean over interior edges of |theta - theta_t| (radians), theta_t = (1 - t) theta0 + t theta1,
#          theta the signed angle between the two triangles' normals about the edge (a fold counts)
#   area   mean over triangles |a - a_t| / a_t, a_t = (1 - t) a0 + t a1
# and self-intersections at t = 0.5: the filter's own count (CountSelfIntersections, field data
# SelfIntersections: intersecting pairs of triangles sharing no point), obtained for every method's frame
# by passing the frame as Input and Target of a PointMorph with Method Linear at t = 0.
# PointMorph alone: normals (its Normals array against the frame mesh's own area-weighted vertex normals),
# EndpointError, and its run on the same points given as vertex cells only (no triangles, the point data
# kept), measured on the mesh afterwards.
# Where the error sits, at t = 0.5: the spread of the bend error over the edges (every pair and method;
# on the SMPL pairs also by the pose's skinning weight: body, arm, shoulder) and, on horse-01 and cat-05
# (off with --no-probe), the bend error on edges touching a point whose output normal is > 26 degrees from
# the mesh normal against the other edges, PointMorph with every point a node and with DetailOffsets off.
# --nodes: the node study on horse-01 and cat-05 (NumberOfNodes 512 .. every point).
# The default run takes about a minute on 2 shared cores, --nodes adds some 20 s.
import argparse
import glob
import json
import os
import subprocess
import sys
import time

import numpy as np

HERE = os.path.dirname(os.path.abspath(__file__))
ROOT = os.path.dirname(HERE)
sys.path.insert(0, HERE)
sys.path.insert(0, os.path.join(ROOT, "Testing", "Python"))  # pointmorph_testing (adds Plugin/Scripts)
import arap_baseline  # noqa: E402
import pointmorph_testing as pmt  # noqa: E402  (puts Plugin/Scripts on the path)
import pointmorph_poses  # noqa: E402

from paraview import simple  # noqa: E402
from vtkmodules.vtkCommonDataModel import vtkCellArray, vtkPolyData  # noqa: E402

TIMES = (0.25, 0.5, 0.75)
MEASURES = ("edge", "edge'", "bend", "area")
PROBE_PAIRS = ("horse-01", "cat-05")


def parse_arguments(argv):
    p = argparse.ArgumentParser(description="PointMorph against ARAP-c and the linear blend: mesh fidelity")
    p.add_argument("--data", default=os.path.join(ROOT, "..", "shared", "data"))
    p.add_argument("--pairs", help="comma-separated: horse-NN, cat-NN, arm-DEG (default: all poses present, "
                                   "arm-150, arm-90)")
    p.add_argument("--methods", default="pointmorph,arap,arap-bfs,linear")
    p.add_argument("--nodes", nargs="?", const="512,1024,2048,4096,all",
                   help="node study on horse-01 and cat-05 (NumberOfNodes list; 'all' = every point)")
    p.add_argument("--no-vertices", action="store_true", help="skip the vertices-only runs")
    p.add_argument("--no-probe", action="store_true",
                   help="skip the error-location probe (normal split, every point as a node, DetailOffsets off)")
    p.add_argument("--plugin", default=os.environ.get("POINTMORPH_PLUGIN", ""))
    p.add_argument("--json", help="write the raw numbers here")
    return p.parse_args(argv)


# ---- the mesh measures (numpy)

def face_normals(X, F):
    """Unnormalised normals (twice the area) of the triangles."""
    return np.cross(X[F[:, 1]] - X[F[:, 0]], X[F[:, 2]] - X[F[:, 0]])


def vertex_normals(X, F):
    """Area-weighted vertex normals (unit) of the mesh X, F."""
    fn = face_normals(X, F)
    vn = np.zeros_like(X)
    for k in range(3):
        np.add.at(vn, F[:, k], fn)
    return vn / np.maximum(np.linalg.norm(vn, axis=1), 1e-300)[:, None]


def angles_deg(a, b):
    a = a / np.linalg.norm(a, axis=1)[:, None]
    b = b / np.linalg.norm(b, axis=1)[:, None]
    return np.degrees(np.arctan2(np.linalg.norm(np.cross(a, b), axis=1), np.sum(a * b, axis=1)))


def wrap(x):
    return (x + np.pi) % (2.0 * np.pi) - np.pi


class Topology:
    """Edges, interior edges with their two triangles and the reference values of both inputs (and the
    target's positions, for its normals)."""

    def __init__(self, V0, V1, F):
        self.F, self.V1 = F, V1
        e = np.concatenate([F[:, [0, 1]], F[:, [1, 2]], F[:, [2, 0]]])  # directed, as in the face
        face = np.tile(np.arange(len(F)), 3)
        key = np.sort(e, axis=1)
        order = np.lexsort((key[:, 1], key[:, 0]))
        key, e, face = key[order], e[order], face[order]
        first = np.ones(len(key), dtype=bool)
        first[1:] = np.any(key[1:] != key[:-1], axis=1)
        self.edges = key[first]
        starts = np.nonzero(first)[0]
        count = np.diff(np.append(starts, len(key)))
        two = starts[count == 2]
        if np.any(count > 2):
            raise ValueError("non-manifold edges")
        self.iedge = e[two]  # directed as in the first triangle
        self.f1, self.f2 = face[two], face[two + 1]
        # a second triangle that runs the edge the same way (inconsistent orientation) has its normal flipped
        self.flip = np.where(np.all(e[two + 1] == e[two], axis=1), -1.0, 1.0)
        self.l0, self.l1 = self.lengths(V0), self.lengths(V1)
        self.th0 = self.dihedral(V0)
        self.th1 = self.th0 + wrap(self.dihedral(V1) - self.th0)  # no jump across +-pi between the inputs
        self.a0, self.a1 = self.areas(V0), self.areas(V1)

    def lengths(self, X):
        return np.linalg.norm(X[self.edges[:, 1]] - X[self.edges[:, 0]], axis=1)

    def areas(self, X):
        return 0.5 * np.linalg.norm(face_normals(X, self.F), axis=1)

    def dihedral(self, X):
        fn = face_normals(X, self.F)
        n1, n2 = fn[self.f1], fn[self.f2] * self.flip[:, None]
        d = X[self.iedge[:, 1]] - X[self.iedge[:, 0]]
        d /= np.linalg.norm(d, axis=1)[:, None]
        return np.arctan2(np.sum(np.cross(n1, n2) * d, axis=1), np.sum(n1 * n2, axis=1))

    def bend_errors(self, X, t):
        return np.abs(wrap(self.dihedral(X) - ((1 - t) * self.th0 + t * self.th1)))

    def measure(self, X, t):
        l = self.lengths(X)
        lt = (1 - t) * self.l0 + t * self.l1
        lq = np.sqrt((1 - t) * self.l0 ** 2 + t * self.l1 ** 2)
        a = self.areas(X)
        at = (1 - t) * self.a0 + t * self.a1
        return {"edge": float(np.mean(np.abs(l - lt) / lt)), "edge'": float(np.mean(np.abs(l - lq) / lq)),
                "bend": float(np.mean(self.bend_errors(X, t))), "area": float(np.mean(np.abs(a - at) / at))}


def mean_over_t(rows):
    return {k: float(np.mean([r[k] for r in rows])) for k in MEASURES}


# ---- the pairs

def pair_list(args):
    data = args.data
    if args.pairs:
        names = args.pairs.split(",")
    else:
        names = ["horse-" + os.path.basename(p)[6:-4] for p in sorted(glob.glob(os.path.join(data, "horse", "horse-*.obj")))]
        names += ["cat-" + os.path.basename(p)[4:-4] for p in sorted(glob.glob(os.path.join(data, "cat", "cat-*.obj")))
                  if "reference" not in p]
        names += ["arm-150", "arm-90"]
    return names


def load_pair(name, data):
    """(label, V0, V1, F, source proxy, target proxy)."""
    kind, tag = name.split("-", 1)
    if kind in ("horse", "cat"):
        ref = "horse_ref" if kind == "horse" else "cat-reference"
        s, t = os.path.join(data, kind, ref + ".obj"), os.path.join(data, kind, "%s-%s.obj" % (kind, tag))
        V0, F = arap_baseline.read_obj(s)
        V1, F1 = arap_baseline.read_obj(t)
        if not np.array_equal(F, F1):
            raise SystemExit("%s: the faces differ" % name)
        src, tgt = simple.OpenDataFile(s), simple.OpenDataFile(t)
        for proxy, V in ((src, V0), (tgt, V1)):  # the reader's points are the OBJ's vertices, in order
            got = pmt.points_of(simple.servermanager.Fetch(proxy))
            if got.shape != V.shape or np.abs(got - V).max() > 1e-6 * arap_baseline.diagonal(V):
                raise SystemExit("%s: the OBJ reader's points are not the file's vertices" % name)
        return "%s -> %s-%s" % (ref, kind, tag), V0, V1, F, src, tgt
    if kind == "arm":
        degrees = float(tag)
        man = pmt.read_obj(os.path.join(ROOT, "Data", "human_man.obj"))
        V0 = pmt.points_of(man)
        W, F = arap_baseline.read_obj(os.path.join(ROOT, "Data", "human_man.obj"))
        if W.shape != V0.shape or np.abs(W - V0).max() > 1e-6 * arap_baseline.diagonal(V0):
            raise SystemExit("%s: the OBJ reader's points are not the file's vertices" % name)
        posed = pointmorph_poses.posed_polydata(man, degrees)
        return ("SMPL man -> left arm raised %g deg" % degrees, V0, pointmorph_poses.raise_left_arm(V0, degrees), F,
                pmt.producer(man), pmt.producer(posed))
    raise SystemExit("unknown pair " + name)


def vertices_only(proxy):
    """A producer of the proxy's points and point data with one vertex cell per point, no triangles."""
    data = simple.servermanager.Fetch(proxy)
    n = data.GetNumberOfPoints()
    out = vtkPolyData()
    out.SetPoints(data.GetPoints())
    out.GetPointData().ShallowCopy(data.GetPointData())
    verts = vtkCellArray()
    for i in range(n):
        verts.InsertNextCell(1, (i,))
    out.SetVerts(verts)
    return pmt.producer(out)


def self_intersections(X, F):
    """The filter's count (field data SelfIntersections) of the mesh X, F: the frame as Input and Target
    of a PointMorph with Method Linear, at t = 0."""
    p = pmt.producer(pmt.point_set(X, F))
    m = simple.PointMorph(Input=p, Target=p)
    m.Method = "Linear"
    m.CountSelfIntersections = 1
    count = int(pmt.field_value(pmt.fetch(m, 0.0), "SelfIntersections"))
    simple.Delete(m)
    simple.Delete(p)
    return count


# ---- the methods

def run_pointmorph(src, tgt, topo, F, times=TIMES, frames=True, normals=True, **properties):
    """PointMorph at its default properties (or the given ones): set-up (the first UpdatePipeline, which
    runs the solve), 101 frames timed, the measures at `times`, the normals."""
    m = simple.PointMorph(Input=src, Target=tgt)
    for k, v in properties.items():
        setattr(m, k, v)
    start = time.perf_counter()
    m.UpdatePipeline(0.0)
    r = {"setup_s": time.perf_counter() - start}
    if frames:
        start = time.perf_counter()
        for i in range(101):
            m.UpdatePipeline(i / 100.0)
        r["frame_s"] = (time.perf_counter() - start) / 101
    r["rows"], r["X"], r["normals"] = [], {}, {}
    for t in tuple(times) + ((0.0, 1.0) if normals else ()):
        d = pmt.fetch(m, t)
        X = pmt.points_of(d)
        r["X"][t] = X
        if t in times:
            r["rows"].append(topo.measure(X, t))
        if normals:
            nrm = pmt.point_array(d, "Normals")
            a = angles_deg(nrm, vertex_normals(X, F))
            r["normals"][t] = {"angles": a, "gt20": float(np.mean(a > 20)), "gt26": float(np.mean(a > 26)),
                               "gt60": float(np.mean(a > 60))}
            if t == 1.0:
                r["normals"][t]["max_vs_target"] = float(angles_deg(nrm, vertex_normals(topo.V1, F)).max())
            r["normals"][t]["median"] = float(np.median(a))
    d = pmt.fetch(m, 1.0)
    r["endpoint"] = pmt.field_value(d, "EndpointError")  # the filter's: largest point distance / diagonal
    r["nodes"] = int(pmt.point_array(d, "SimulationNode").sum())
    r["mean"] = mean_over_t(r["rows"])
    simple.Delete(m)
    return r


def run_arap(V0, V1, F, topo, tree="mst"):
    arap = arap_baseline.ArapInterpolation(V0, V1, F, tree)
    start = time.perf_counter()
    for i in range(101):
        arap.frame(i / 100.0)
    r = {"setup_s": arap.setup_seconds, "frame_s": (time.perf_counter() - start) / 101,
         "beyond_pi": arap.beyond_pi, "X": {t: arap.frame(t) for t in TIMES}}
    r["rows"] = [topo.measure(r["X"][t], t) for t in TIMES]
    r["mean"] = mean_over_t(r["rows"])
    e0, e1 = arap_baseline.endpoint_errors(arap)
    r["endpoint"] = max(e0, e1)
    return r


def run_linear(V0, V1, topo):
    start = time.perf_counter()
    for i in range(101):
        arap_baseline.linear_blend(V0, V1, i / 100.0)
    r = {"setup_s": 0.0, "frame_s": (time.perf_counter() - start) / 101,
         "X": {t: arap_baseline.linear_blend(V0, V1, t) for t in TIMES}}
    r["rows"] = [topo.measure(r["X"][t], t) for t in TIMES]
    r["mean"] = mean_over_t(r["rows"])
    return r


def split_bend(topo, X, normal_angles, t, threshold=26.0):
    """Bend error on the interior edges touching a point whose normal is > threshold degrees off the
    mesh's, against the other interior edges."""
    far = normal_angles > threshold
    touch = far[topo.iedge[:, 0]] | far[topo.iedge[:, 1]]
    b = topo.bend_errors(X, t)
    return {"points": int(far.sum()), "edges_near": int(touch.sum()), "edges_other": int((~touch).sum()),
            "bend_near": float(b[touch].mean()) if touch.any() else float("nan"),
            "bend_other": float(b[~touch].mean()), "share_near": float(b[touch].sum() / b.sum())}


def spread(topo, X, t):
    """How the bend error spreads over the interior edges: median, 99th percentile, the share of the sum
    on the worst 1% of the edges, and the mean on the half of the edges whose length changes least between
    the inputs (the parts that move nearly rigidly) and on the 1% that change most."""
    b = topo.bend_errors(X, t)
    worst = np.sort(b)[::-1]
    key = {tuple(e): i for i, e in enumerate(topo.edges)}
    strain = np.abs(np.log(topo.l1 / topo.l0))[[key[tuple(sorted(e))] for e in topo.iedge]]
    low, high = strain <= np.median(strain), strain >= np.percentile(strain, 99)
    return {"mean": float(b.mean()), "median": float(np.median(b)), "p99": float(np.percentile(b, 99)),
            "top1_share": float(worst[:len(b) // 100].sum() / b.sum()), "low_strain": float(b[low].mean()),
            "high_strain": float(b[high].mean())}


def arm_regions(topo, V0, X, t):
    """The SMPL arm pairs: mean bend error on the interior edges of the body (skinning weight 0 at both
    ends: not moved by the pose), of the arm (weight 1: turned rigidly) and of the shoulder blend between."""
    w = pointmorph_poses.arm_weights(V0)[topo.iedge]
    body, arm = (w == 0).all(axis=1), (w == 1).all(axis=1)
    b = topo.bend_errors(X, t)
    blend = ~body & ~arm
    return {"body": float(b[body].mean()), "arm": float(b[arm].mean()), "blend": float(b[blend].mean()),
            "edges": [int(body.sum()), int(arm.sum()), int(blend.sum())], "share_blend": float(b[blend].sum() / b.sum())}


# ---- report

def machine():
    cpu = "?"
    for line in open("/proc/cpuinfo"):
        if line.startswith("model name"):
            cpu = line.split(":", 1)[1].strip()
            break
    git = subprocess.run(["git", "rev-parse", "--short", "HEAD"], capture_output=True, text=True, cwd=ROOT).stdout.strip()
    return {"nproc": os.cpu_count(), "cpu": cpu, "git": git,
            "date": time.strftime("%Y-%m-%d %H:%M UTC", time.gmtime()),
            "load_start": subprocess.run(["uptime"], capture_output=True, text=True).stdout.strip()}


def fmt(x):
    return "%.4g" % x


def main(argv):
    args = parse_arguments(argv)
    plugin = args.plugin or open(os.path.join(ROOT, "build", "PointMorphPlugin.path")).read().strip()
    simple.LoadPlugin(plugin, ns=vars(simple))
    methods = args.methods.split(",")
    info = machine()
    wall = time.perf_counter()
    results = []
    for name in pair_list(args):
        label, V0, V1, F, src, tgt = load_pair(name, args.data)
        topo = Topology(V0, V1, F)
        row = {"name": name, "label": label, "points": len(V0), "triangles": len(F)}
        runs = {}
        if "pointmorph" in methods:
            runs["pointmorph"] = run_pointmorph(src, tgt, topo, F)
        if "arap" in methods:
            runs["arap"] = run_arap(V0, V1, F, topo)
        if "arap-bfs" in methods:
            runs["arap-bfs"] = run_arap(V0, V1, F, topo, "bfs")
        if "linear" in methods:
            runs["linear"] = run_linear(V0, V1, topo)
        for method, r in runs.items():
            r["si_0.5"] = self_intersections(r["X"][0.5], F)
        row["runs"] = runs
        if "pointmorph" in methods and not args.no_vertices:
            vs, vt = vertices_only(src), vertices_only(tgt)
            r = run_pointmorph(vs, vt, topo, F, frames=False, normals=False)
            row["vertices"] = {"mean": r["mean"], "setup_s": r["setup_s"], "endpoint": r["endpoint"]}
            simple.Delete(vs)
            simple.Delete(vt)
        row["spread"] = {m: spread(topo, r["X"][0.5], 0.5) for m, r in runs.items()}
        if name.startswith("arm-"):
            row["regions"] = {m: arm_regions(topo, V0, r["X"][0.5], 0.5) for m, r in runs.items()}
        if "pointmorph" in methods and not args.no_probe and name in PROBE_PAIRS:
            pm = runs["pointmorph"]
            row["split"] = split_bend(topo, pm["X"][0.5], pm["normals"][0.5]["angles"], 0.5)
            probe = {}
            for key, props in (("every point", {"NumberOfNodes": len(V0)}), ("DetailOffsets off", {"DetailOffsets": 0})):
                r = run_pointmorph(src, tgt, topo, F, frames=False, **props)
                probe[key] = {"mean": r["mean"], "setup_s": r["setup_s"], "nodes": r["nodes"], "endpoint": r["endpoint"],
                              "normals": {t: {k: v for k, v in r["normals"][t].items() if k != "angles"} for t in r["normals"]},
                              "split": split_bend(topo, r["X"][0.5], r["normals"][0.5]["angles"], 0.5),
                              "spread": spread(topo, r["X"][0.5], 0.5), "si_0.5": self_intersections(r["X"][0.5], F)}
            row["probe"] = probe
        if args.nodes and name in PROBE_PAIRS and "pointmorph" in methods:
            study = []
            for n in args.nodes.split(","):
                count = len(V0) if n == "all" else int(n)
                r = run_pointmorph(src, tgt, topo, F, frames=False, normals=False, NumberOfNodes=count)
                study.append({"nodes": count, "nodes_used": r["nodes"], "setup_s": r["setup_s"], "mean": r["mean"],
                              "endpoint": r["endpoint"], "si_0.5": self_intersections(r["X"][0.5], F)})
            row["node_study"] = study
        for r in runs.values():
            r.pop("X", None)
            for v in r.get("normals", {}).values():
                v.pop("angles", None)
        results.append(row)
        simple.Delete(src)
        simple.Delete(tgt)
        print("done %s in %.0f s" % (name, time.perf_counter() - wall), file=sys.stderr, flush=True)
    info["load_end"] = subprocess.run(["uptime"], capture_output=True, text=True).stdout.strip()
    info["wall_s"] = time.perf_counter() - wall
    if args.json:
        with open(args.json, "w") as f:
            json.dump({"machine": info, "methods": methods, "results": results}, f, indent=1)
    print(report(info, methods, results, argv))
    return 0


NAMES = {"pointmorph": "PointMorph", "arap": "ARAP-c", "arap-bfs": "ARAP-c, BFS walk", "linear": "linear blend"}


def report(info, methods, results, argv):
    md = ["Run `pvpython Benchmarks/fidelity.py%s` on %s: %d CPUs (`%s`), commit %s, %.0f s wall." % (
        "".join(" " + a for a in argv), info["date"], info["nproc"], info["cpu"], info["git"], info["wall_s"]),
          "Load at start `%s`, at end `%s`." % (info["load_start"], info["load_end"]), ""]
    md += ["### Distortion: mean over t = 0.25, 0.5, 0.75", "",
           "| pair | method | edge | edge' | bend (rad) | area | self-intersections t = 0.5 | endpoint |",
           "|---|---|---|---|---|---|---|---|"]
    for row in results:
        for m in methods:
            r = row["runs"][m]
            end = "%.1e" % r["endpoint"] if "endpoint" in r else "0"
            md.append("| %s | %s | %s | %s | %s | %s | %d | %s |" % (
                row["label"], NAMES[m], *(fmt(r["mean"][k]) for k in MEASURES), r["si_0.5"], end))
    md += ["", "*endpoint*: PointMorph's field data EndpointError (largest point distance at t = 1 to the Target over "
               "the diagonal); ARAP-c's largest point distance at t = 0 and 1 to the inputs after removing the mean "
               "translation, over the diagonal."]
    if "pointmorph" in methods and "arap" in methods:
        bfs = "arap-bfs" in methods
        md += ["", "### PointMorph / ARAP-c (means over t; below 1: PointMorph closer to the interpolated values)", "",
               "| pair | edge | edge' | bend | area |" + (" against the BFS walk: edge / edge' / bend / area |" if bfs else ""),
               "|---|---|---|---|---|" + ("---|" if bfs else "")]
        ratios = {k: [] for k in MEASURES}
        rb = {k: [] for k in MEASURES}
        for row in results:
            p, a = row["runs"]["pointmorph"]["mean"], row["runs"]["arap"]["mean"]
            for k in MEASURES:
                ratios[k].append(p[k] / a[k])
            line = "| %s | %s |" % (row["label"], " | ".join("%.2f" % (p[k] / a[k]) for k in MEASURES))
            if bfs:
                b = row["runs"]["arap-bfs"]["mean"]
                for k in MEASURES:
                    rb[k].append(p[k] / b[k])
                line += " %s |" % " / ".join("%.2f" % (p[k] / b[k]) for k in MEASURES)
            md.append(line)
        gm = lambda v: np.exp(np.mean(np.log(v)))
        md.append("| geometric mean | %s |" % " | ".join("%.2f" % gm(ratios[k]) for k in MEASURES) +
                  (" %s |" % " / ".join("%.2f" % gm(rb[k]) for k in MEASURES) if bfs else ""))
        if "linear" in methods:
            md += ["", "Linear blend / ARAP-c, for scale (edge / edge' / bend / area): " + "; ".join(
                "%s %s" % (row["name"], " / ".join("%.1f" % (row["runs"]["linear"]["mean"][k] / row["runs"]["arap"]["mean"][k])
                                                 for k in MEASURES)) for row in results) + "."]
        md.append("")
        md.append("ARAP-c triangles whose rotation the walk took past 180 degrees (MST walk" + (" / BFS walk" if bfs else "") +
                  "): " + ", ".join("%s %d%s" % (row["name"], row["runs"]["arap"]["beyond_pi"],
                                                 " / %d" % row["runs"]["arap-bfs"]["beyond_pi"] if bfs else "")
                                    for row in results) + ".")
    if "pointmorph" in methods:
        md += ["", "### PointMorph normals: share of points whose Normals are more than 20 / 26 / 60 degrees from the frame "
                   "mesh's area-weighted vertex normals, and the median angle", "",
               "| pair | t = 0 | t = 0.25 | t = 0.5 | t = 0.75 | t = 1 | max angle at t = 1 to the target's normals (deg) |",
               "|---|---|---|---|---|---|---|"]
        cell = lambda v: "%.1f%% / %.1f%% / %.2f%%, %.1f deg" % (100 * v["gt20"], 100 * v["gt26"], 100 * v["gt60"], v["median"])
        for row in results:
            nr = row["runs"]["pointmorph"]["normals"]
            md.append("| %s | %s | %.1f |" % (row["label"], " | ".join(cell(nr[t]) for t in (0.0,) + TIMES + (1.0,)),
                                              nr[1.0]["max_vs_target"]))
    if "pointmorph" in methods and "arap" in methods:
        md += ["", "### Time (ratios within this run: the 2 cores are shared, absolute seconds are inflated by the load)", "",
               "| pair | PointMorph set-up s | PointMorph frame s | ARAP-c set-up s | ARAP-c frame s | set-up PM / ARAP | "
               "frame PM / ARAP | set-up + 101 frames, PM / ARAP |", "|---|---|---|---|---|---|---|---|"]
        tot = []
        for row in results:
            p, a = row["runs"]["pointmorph"], row["runs"]["arap"]
            tot.append((p["setup_s"] + 101 * p["frame_s"]) / (a["setup_s"] + 101 * a["frame_s"]))
            md.append("| %s | %.3f | %.2e | %.3f | %.2e | %.2f | %.2f | %.2f |" % (
                row["label"], p["setup_s"], p["frame_s"], a["setup_s"], a["frame_s"], p["setup_s"] / a["setup_s"],
                p["frame_s"] / a["frame_s"], tot[-1]))
        md += ["", "PointMorph set-up: the first UpdatePipeline (plan and continuation solve, Core threads on both cores); "
                   "frame: the mean of 101 UpdatePipeline(t), t = 0, 0.01, ..., 1, served from the cached path, with the "
                   "default energy arrays. ARAP-c (numpy / scipy, SuperLU) set-up: the per-triangle maps, polar "
                   "decompositions, the rotation walk and the factorisation; frame: the mean of 101 Poisson solves."]
    vrows = [row for row in results if "vertices" in row]
    if vrows:
        md += ["", "### Points only: the same points as vertex cells (no triangles, the point data kept) through PointMorph, "
                   "measured on the mesh; ratio to the mesh input's distortion", "",
               "| pair | edge | edge' | bend | area | endpoint | set-up s (points / mesh) |", "|---|---|---|---|---|---|---|"]
        for row in vrows:
            v, p = row["vertices"]["mean"], row["runs"]["pointmorph"]["mean"]
            md.append("| %s | %s | %.1e | %.3f / %.3f |" % (
                row["label"], " | ".join("%.3f" % (v[k] / p[k]) for k in MEASURES), row["vertices"]["endpoint"],
                row["vertices"]["setup_s"], row["runs"]["pointmorph"]["setup_s"]))
    prows = [row for row in results if "probe" in row]
    if prows:
        md += ["", "### Where PointMorph's error sits (t = 0.5): bend error on interior edges touching a point whose "
                   "output normal is more than 26 degrees from the mesh normal (*near*), against the other interior edges", "",
               "| pair | run | nodes | points > 26 deg | edges near / other | bend near | bend other | near / other | "
               "share of the bend error near |", "|---|---|---|---|---|---|---|---|---|"]
        for row in prows:
            for key, sp_, nodes in [("default", row["split"], row["runs"]["pointmorph"]["nodes"])] + [
                    (k, v["split"], v["nodes"]) for k, v in row["probe"].items()]:
                md.append("| %s | %s | %d | %d | %d / %d | %.4f | %.4f | %.1f | %.0f%% |" % (
                    row["label"], key, nodes, sp_["points"], sp_["edges_near"], sp_["edges_other"], sp_["bend_near"],
                    sp_["bend_other"], sp_["bend_near"] / sp_["bend_other"], 100 * sp_["share_near"]))
        md += ["", "The same pairs: means over t = 0.25, 0.5, 0.75, the normals at t = 0.5 (> 20 / 26 / 60 degrees), "
                   "self-intersections at t = 0.5, EndpointError:", "",
               "| pair | run | edge | edge' | bend | area | normals t = 0.5 | self-int. | endpoint | set-up s |",
               "|---|---|---|---|---|---|---|---|---|---|"]
        for row in prows:
            pm = row["runs"]["pointmorph"]
            runs = [("default", dict(pm))] + list(row["probe"].items())
            for key, r in runs:
                nr = r["normals"][0.5]
                md.append("| %s | %s | %s | %.1f%% / %.1f%% / %.2f%% | %d | %.1e | %.2f |" % (
                    row["label"], key, " | ".join(fmt(r["mean"][k]) for k in MEASURES), 100 * nr["gt20"], 100 * nr["gt26"],
                    100 * nr["gt60"], r["si_0.5"], r["endpoint"], r["setup_s"]))
            if "arap" in row["runs"]:
                a = row["runs"]["arap"]
                md.append("| %s | ARAP-c | %s | | %d | %.1e | %.2f |" % (
                    row["label"], " | ".join(fmt(a["mean"][k]) for k in MEASURES), a["si_0.5"], a["endpoint"], a["setup_s"]))
    md += ["", "### Spread of the bend error over the interior edges at t = 0.5 (radians)", "",
           "*low strain*: the half of the edges whose length changes least between the inputs (parts moving nearly "
           "rigidly); *high strain*: the 1% that change most (joints); *top 1%*: the share of the summed error on the "
           "worst 1% of the edges.", "",
           "| pair | method | mean | median | 99th percentile | top 1% share | low strain | high strain |",
           "|---|---|---|---|---|---|---|---|"]
    for row in results:
        lines = [(NAMES[m], v) for m, v in row["spread"].items()] + [
            ("PointMorph, " + k, v["spread"]) for k, v in row.get("probe", {}).items()]
        for key, v in lines:
            md.append("| %s | %s | %.4f | %.4f | %.3f | %.0f%% | %.4f | %.4f |" % (
                row["label"], key, v["mean"], v["median"], v["p99"], 100 * v["top1_share"], v["low_strain"],
                v["high_strain"]))
    arows = [row for row in results if "regions" in row]
    if arows:
        md += ["", "SMPL arm pairs at t = 0.5, mean bend error (radians) by the pose's skinning weight: *body* (weight 0 at "
                   "both ends of the edge: not moved), *arm* (weight 1: turned rigidly), *shoulder* (the blend between):", "",
               "| pair | method | body | arm | shoulder | share of the error on the shoulder |", "|---|---|---|---|---|---|"]
        for row in arows:
            for m, v in row["regions"].items():
                md.append("| %s (edges %d / %d / %d) | %s | %.5f | %.5f | %.5f | %.0f%% |" % (
                    row["label"], *v["edges"], NAMES[m], v["body"], v["arm"], v["blend"], 100 * v["share_blend"]))
    srows = [row for row in results if "node_study" in row]
    if srows:
        md += ["", "### Node study (means over t = 0.25, 0.5, 0.75)", "",
               "| pair | NumberOfNodes | nodes | edge | edge' | bend | area | self-int. t = 0.5 | endpoint | set-up s |",
               "|---|---|---|---|---|---|---|---|---|---|"]
        for row in srows:
            for st in row["node_study"]:
                md.append("| %s | %d | %d | %s | %d | %.1e | %.2f |" % (
                    row["label"], st["nodes"], st["nodes_used"], " | ".join(fmt(st["mean"][k]) for k in MEASURES),
                    st["si_0.5"], st["endpoint"], st["setup_s"]))
    return "\n".join(md)


if __name__ == "__main__":
    sys.exit(main(sys.argv[1:]))
