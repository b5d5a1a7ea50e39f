#!/usr/bin/python3
"""ARAP-c / Poisson shape interpolation of two triangle meshes with the same connectivity: the baseline
that Benchmarks/fidelity.py compares PointMorph with.

After Alexa, Cohen-Or and Levin, "As-rigid-as-possible shape interpolation" (SIGGRAPH 2000), with the
Poisson (gradient-domain) reconstruction of Xu, Zhang, Wang and Shum, "Poisson shape interpolation"
(SPM 2005):

1. Per triangle, the affine map A of the source onto the target, made 3 x 3 by a fourth vertex along the
   normal scaled by 1 / sqrt(|e1 x e2|) (as in deformation transfer), so A = Q P^-1 with P = [e1 e2 n0],
   Q = [e1' e2' n1'].
2. Its polar decomposition A = R S (SVD A = U D W^T, R = U W^T with det R = +1, S = W D W^T).
3. R as a rotation vector, made consistent across the surface: a breadth-first walk of a spanning
   tree of the face adjacency from the least-rotated face of each connected piece, where every face
   takes, of the rotation vectors equivalent to its own ((theta + 2 pi k) along the axis; negative
   multiples are the axis flip), the one closest to its parent's. A part that turns past 180 degrees is
   then not taken the short way round, and a twist of more than a full turn along a tail stays a twist.
   The tree (tree="mst", the default) is the minimum spanning tree of the adjacency weighted by the
   angle of the relative rotation R_i^T R_j of the two faces, so the walk runs through smoothly turning
   regions and reaches a face whose rotation jumps against its neighbours' (a strongly compressed
   triangle) last, as a leaf; tree="bfs" walks the adjacency itself breadth first, and such a face then
   passes its branch choice on to a whole region (on the cat poses, where a few hundred neighbouring
   pairs differ by more than 90 degrees, that multiplies the edge distortion by 1.5 to 5: see
   Benchmarks/FIDELITY.md).
4. A(t) = exp(t log R) ((1 - t) I + t S) per triangle.
5. Per frame, one area-weighted least-squares solve for the vertex positions whose per-triangle
   gradients are A(t) restricted to the source triangle's plane: (G^T W G) X = G^T W B(t), G the
   piecewise-linear gradient on the source, W the triangle areas. G^T W G (the cotangent Laplacian) is
   factorised once, with one vertex of each connected piece fixed; the translation of each piece is then
   set by moving its vertex mean linearly from the source's to the target's.

At t = 0 and t = 1 the gradients are the source's and target's own, so the frames are the inputs up to
round-off (check with --check).

    /usr/bin/python3 Benchmarks/arap_baseline.py SOURCE.obj TARGET.obj [--t 0.5 ...] [--out PREFIX] [--tree bfs]
    /usr/bin/python3 Benchmarks/arap_baseline.py --check [--data DIR]

The first form writes PREFIX_t0.500.obj etc. (default: prints the set-up and per-frame times only); the
second runs the checks: endpoints on the horse and cat poses, a rigid rotation and a twist past 180
degrees.
"""
import argparse
import os
import sys
import time

import numpy as np
import scipy.sparse as sp
import scipy.sparse.csgraph as csgraph
import scipy.sparse.linalg as spla
from scipy.spatial.transform import Rotation

HERE = os.path.dirname(os.path.abspath(__file__))
ROOT = os.path.dirname(HERE)
DEFAULT_DATA = os.path.join(ROOT, "..", "shared", "data")
TWO_PI = 2.0 * np.pi


def read_obj(path):
    """Vertices (n x 3 float64) and triangles (m x 3 int64, 0-based) of a triangle-only OBJ file; of each
    face token 'v/vt/vn' only the vertex index is taken."""
    verts, faces = [], []
    with open(path) as f:
        for line in f:
            if line.startswith("v "):
                verts.append([float(x) for x in line.split()[1:4]])
            elif line.startswith("f "):
                ids = [int(tok.split("/")[0]) for tok in line.split()[1:]]
                if len(ids) != 3:
                    raise ValueError("%s: a face that is not a triangle" % path)
                faces.append(ids)
    V = np.array(verts, dtype=np.float64)
    F = np.array(faces, dtype=np.int64)
    F = np.where(F < 0, F + len(V), F - 1)  # OBJ indices are 1-based; negative ones count from the end
    return V, F


def write_obj(path, V, F):
    with open(path, "w") as f:
        f.writelines("v %.17g %.17g %.17g\n" % tuple(p) for p in V)
        f.writelines("f %d %d %d\n" % tuple(t + 1) for t in F)


def diagonal(V):
    return float(np.linalg.norm(V.max(axis=0) - V.min(axis=0)))


def face_adjacency(F):
    """Sparse symmetric face adjacency (faces sharing an edge) of a triangle mesh."""
    m = len(F)
    e = np.concatenate([F[:, [0, 1]], F[:, [1, 2]], F[:, [2, 0]]])
    e.sort(axis=1)
    owner = np.tile(np.arange(m), 3)
    order = np.lexsort((e[:, 1], e[:, 0]))
    e, owner = e[order], owner[order]
    same = np.all(e[1:] == e[:-1], axis=1)  # consecutive equal edges: the two faces of an interior edge
    a, b = owner[:-1][same], owner[1:][same]
    adj = sp.coo_matrix((np.ones(len(a)), (a, b)), shape=(m, m))
    return (adj + adj.T).tocsr()


def frames_of(V, F):
    """Per triangle the 3 x 3 frame [e1 e2 n / sqrt|n|] (columns), n = e1 x e2."""
    e1 = V[F[:, 1]] - V[F[:, 0]]
    e2 = V[F[:, 2]] - V[F[:, 0]]
    n = np.cross(e1, e2)
    n = n / np.sqrt(np.linalg.norm(n, axis=1))[:, None]
    return np.stack([e1, e2, n], axis=2)


def gradient_operator(V, F):
    """G (3m x n): the gradient of a piecewise-linear function on each triangle (rows 3f .. 3f + 2), the
    triangle areas, and the unit normals."""
    p0, p1, p2 = V[F[:, 0]], V[F[:, 1]], V[F[:, 2]]
    n = np.cross(p1 - p0, p2 - p0)
    dbl = np.linalg.norm(n, axis=1)
    unit = n / dbl[:, None]
    # grad of the hat function of vertex i: (unit x e_i) / (2 area), e_i the edge opposite i (ccw)
    grads = [np.cross(unit, p2 - p1), np.cross(unit, p0 - p2), np.cross(unit, p1 - p0)]
    m = len(F)
    rows = (3 * np.arange(m)[:, None] + np.arange(3)[None, :])  # m x 3
    ri, ci, vals = [], [], []
    for i in range(3):
        ri.append(rows.ravel())
        ci.append(np.repeat(F[:, i], 3))
        vals.append((grads[i] / dbl[:, None]).ravel())
    G = sp.csr_matrix((np.concatenate(vals), (np.concatenate(ri), np.concatenate(ci))), shape=(3 * m, len(V)))
    return G, 0.5 * dbl, unit


def consistent_rotation_vectors(rotvec, adjacency, angle=None):
    """Rotation vectors equivalent to the given ones (each rotvec row's rotation unchanged) chosen along a
    breadth-first spanning tree of the face adjacency: each face takes the equivalent (theta + 2 pi k) a
    closest to its parent's. Returns the chosen vectors and the number of faces that left the principal
    range (|theta| > pi)."""
    m = len(rotvec)
    theta = np.linalg.norm(rotvec, axis=1) if angle is None else angle
    axis = np.zeros_like(rotvec)
    nz = theta > 1e-12
    axis[nz] = rotvec[nz] / theta[nz][:, None]
    out = rotvec.copy()
    done = np.zeros(m, dtype=bool)
    ncomp, label = csgraph.connected_components(adjacency, directed=False)
    for c in range(ncomp):
        members = np.nonzero(label == c)[0]
        root = members[np.argmin(theta[members])]  # the least-rotated face keeps its principal value
        order, pred = csgraph.breadth_first_order(adjacency, root, directed=False, return_predecessors=True)
        depth = np.zeros(m, dtype=np.int64)
        for f in order[1:]:  # depths in BFS order (parents come first)
            depth[f] = depth[pred[f]] + 1
        done[root] = True
        levels = depth[order]
        for d in range(1, int(levels.max()) + 1 if len(order) > 1 else 1):
            f = order[levels == d]
            parent = out[pred[f]]
            a = axis[f].copy()
            small = ~nz[f]
            if np.any(small):  # no axis of its own: take the parent's, so that 2 pi k can follow it
                pn = np.linalg.norm(parent[small], axis=1)
                a[small] = np.where(pn[:, None] > 1e-12, parent[small] / np.maximum(pn, 1e-300)[:, None], 0.0)
            # |s a - p|^2 is smallest for s = a.p; s ranges over theta + 2 pi k
            k = np.round((np.sum(a * parent, axis=1) - theta[f]) / TWO_PI)
            out[f] = (theta[f] + TWO_PI * k)[:, None] * a
            done[f] = True
    assert done.all()
    return out, int(np.count_nonzero(np.linalg.norm(out, axis=1) > np.pi + 1e-9))


class ArapInterpolation:
    """ARAP-c / Poisson interpolation of V0 -> V1 (same triangles F). frame(t) gives the positions.
    tree: "mst" (walk the minimum spanning tree of the relative rotations) or "bfs" (the adjacency)."""

    def __init__(self, V0, V1, F, tree="mst"):
        start = time.perf_counter()
        self.V0 = np.asarray(V0, dtype=np.float64)
        self.V1 = np.asarray(V1, dtype=np.float64)
        self.F = np.asarray(F, dtype=np.int64)
        n, m = len(self.V0), len(self.F)
        # 1. per-triangle affine maps
        P, Q = frames_of(self.V0, self.F), frames_of(self.V1, self.F)
        A = Q @ np.linalg.inv(P)
        # 2. polar decomposition A = R S
        U, D, Wt = np.linalg.svd(A)
        flip = np.linalg.det(U @ Wt) < 0  # cannot happen with both normals along e1 x e2; kept as a guard
        U[flip, :, 2] *= -1.0
        D[flip, 2] *= -1.0
        R = U @ Wt
        self.S = np.transpose(Wt, (0, 2, 1)) @ (D[:, :, None] * Wt)
        self.reflections = int(np.count_nonzero(flip))
        # 3. consistent rotation vectors
        self.adjacency = face_adjacency(self.F)
        rotations = Rotation.from_matrix(R)
        principal = rotations.as_rotvec()
        if tree == "mst":
            adj = sp.triu(self.adjacency).tocoo()
            relative = (rotations[adj.row].inv() * rotations[adj.col]).magnitude() + 1e-9  # 0 = no edge
            mst = csgraph.minimum_spanning_tree(sp.csr_matrix((relative, (adj.row, adj.col)), shape=(m, m)))
            walk = (mst + mst.T).tocsr()
        elif tree == "bfs":
            walk = self.adjacency
        else:
            raise ValueError("tree must be mst or bfs")
        self.tree = tree
        self.rotvec, self.beyond_pi = consistent_rotation_vectors(principal, walk)
        # 5. the Poisson system, factorised once; one vertex fixed per connected piece
        self.G, self.area, unit = gradient_operator(self.V0, self.F)
        self.Pt = np.eye(3)[None, :, :] - unit[:, :, None] * unit[:, None, :]  # tangent projector
        w = np.repeat(self.area, 3)
        self.GtW = (self.G.T.multiply(w[None, :])).tocsr()
        L = (self.GtW @ self.G).tocsc()
        vgraph = sp.coo_matrix((np.ones(3 * m), (np.repeat(self.F[:, 0], 3), self.F.ravel())), shape=(n, n))
        self.npieces, self.piece = csgraph.connected_components(vgraph + vgraph.T, directed=False)
        pins = np.array([np.nonzero(self.piece == c)[0][0] for c in range(self.npieces)])
        self.free = np.setdiff1d(np.arange(n), pins)
        self.solve = spla.factorized(L[self.free][:, self.free].tocsc())
        counts = np.bincount(self.piece, minlength=self.npieces).astype(np.float64)
        self.counts = counts
        self.c0 = np.stack([np.bincount(self.piece, self.V0[:, k], self.npieces) for k in range(3)], 1) / counts[:, None]
        self.c1 = np.stack([np.bincount(self.piece, self.V1[:, k], self.npieces) for k in range(3)], 1) / counts[:, None]
        self.setup_seconds = time.perf_counter() - start

    def maps(self, t):
        """A(t) = exp(t log R) ((1 - t) I + t S) per triangle (m x 3 x 3)."""
        Rt = Rotation.from_rotvec(t * self.rotvec).as_matrix()
        return Rt @ ((1.0 - t) * np.eye(3)[None, :, :] + t * self.S)

    def frame(self, t):
        """The vertex positions at t (n x 3)."""
        D = self.maps(t) @ self.Pt  # wanted gradient of coordinate c: row c of D
        rhs = self.GtW @ np.transpose(D, (0, 2, 1)).reshape(-1, 3)  # row 3f + k, column c: D[f, c, k]
        X = np.zeros_like(self.V0)
        X[self.free] = np.column_stack([self.solve(np.ascontiguousarray(rhs[self.free, k])) for k in range(3)])
        mean = np.stack([np.bincount(self.piece, X[:, k], self.npieces) for k in range(3)], 1) / self.counts[:, None]
        want = (1.0 - t) * self.c0 + t * self.c1
        return X + (want - mean)[self.piece]


def linear_blend(V0, V1, t):
    return (1.0 - t) * V0 + t * V1


# ---- checks

def kabsch_residual(X, Y):
    """Largest point distance between Y and the best rigid motion of X onto Y."""
    Xc, Yc = X - X.mean(axis=0), Y - Y.mean(axis=0)
    U, _, Wt = np.linalg.svd(Xc.T @ Yc)
    d = np.sign(np.linalg.det(U @ Wt))
    R = U @ np.diag([1.0, 1.0, d]) @ Wt
    return float(np.linalg.norm(Xc @ R - Yc, axis=1).max())


def endpoint_errors(arap):
    """Largest point distance of the frames at t = 0 and 1 to the inputs, after removing the mean
    translation, over the source's bounding-box diagonal."""
    diag = diagonal(arap.V0)
    errs = []
    for t, ref in ((0.0, arap.V0), (1.0, arap.V1)):
        X = arap.frame(t)
        d = (X - X.mean(axis=0)) - (ref - ref.mean(axis=0))
        errs.append(float(np.linalg.norm(d, axis=1).max()) / diag)
    return errs


def twisted_tube(turns_deg, nu=24, nv=80, length=4.0, radius=0.3):
    """A closed-side tube along z (open ends), and the same tube twisted by turns_deg at its far end
    (linearly along z). Returns V0, V1, F."""
    u = TWO_PI * np.arange(nu) / nu
    z = np.linspace(0.0, length, nv)
    U, Z = np.meshgrid(u, z)
    V0 = np.column_stack([radius * np.cos(U).ravel(), radius * np.sin(U).ravel(), Z.ravel()])
    phi = np.radians(turns_deg) * Z.ravel() / length
    V1 = np.column_stack([radius * np.cos(U.ravel() + phi), radius * np.sin(U.ravel() + phi), Z.ravel()])
    F = []
    for j in range(nv - 1):
        for i in range(nu):
            a, b = j * nu + i, j * nu + (i + 1) % nu
            c, d = b + nu, a + nu
            F += [(a, b, c), (a, c, d)]
    return V0, V1, np.array(F, dtype=np.int64)


def check(data):
    ok = True
    print("ARAP-c checks (errors over the source's bounding-box diagonal)")

    def report(good, text):
        print("  %s  %s" % (text, "ok" if good else "FAIL"))
        return good

    for tree in ("mst", "bfs"):
        for name, s, t in (("horse_ref -> horse-01", "horse/horse_ref.obj", "horse/horse-01.obj"),
                           ("cat-reference -> cat-05", "cat/cat-reference.obj", "cat/cat-05.obj")):
            V0, F = read_obj(os.path.join(data, s))
            V1, F1 = read_obj(os.path.join(data, t))
            assert np.array_equal(F, F1)
            arap = ArapInterpolation(V0, V1, F, tree)
            e0, e1 = endpoint_errors(arap)
            ok &= report(max(e0, e1) < 1e-8, "tree %s, %s: t = 0 off by %.1e, t = 1 off by %.1e (up to a translation); "
                         "%d faces past 180 degrees; set-up %.2f s" % (tree, name, e0, e1, arap.beyond_pi,
                                                                      arap.setup_seconds))
        # a rigid rotation (150 degrees about a tilted axis) and a translation: every frame rigid, turned t * 150
        V0, F = read_obj(os.path.join(data, "horse", "horse_ref.obj"))
        axis = np.array([1.0, 2.0, 0.5]) / np.linalg.norm([1.0, 2.0, 0.5])
        V1 = V0 @ Rotation.from_rotvec(np.radians(150.0) * axis).as_matrix().T + np.array([0.3, -0.2, 0.1])
        arap = ArapInterpolation(V0, V1, F, tree)
        diag = diagonal(V0)
        rigid, turn = 0.0, 0.0
        for t in (0.25, 0.5, 0.75):
            X = arap.frame(t)
            rigid = max(rigid, kabsch_residual(V0, X) / diag)
            want = V0 @ Rotation.from_rotvec(t * np.radians(150.0) * axis).as_matrix().T
            turn = max(turn, float(np.linalg.norm((X - X.mean(0)) - (want - want.mean(0)), axis=1).max()) / diag)
        ok &= report(rigid < 1e-8 and turn < 1e-8,
                     "tree %s, rigid 150-degree rotation of horse_ref: frames at t = 0.25 / 0.5 / 0.75 rigid to %.1e, "
                     "at the rotation t * 150 degrees (about the vertex mean) to %.1e" % (tree, rigid, turn))
        # a twist past 180 degrees: the far end must turn t * 270 degrees, not t * (-90)
        V0, V1, F = twisted_tube(270.0)
        arap = ArapInterpolation(V0, V1, F, tree)
        X = arap.frame(0.5)
        end = V0[:, 2] > V0[:, 2].max() - 1e-9
        ang = np.degrees(np.arctan2(np.cross(V0[end, :2], X[end, :2]), np.sum(V0[end, :2] * X[end, :2], axis=1)))
        ok &= report(abs(np.median(ang) - 135.0) < 2.0,
                     "tree %s, tube twisted 270 degrees: far end at t = 0.5 turned %.1f degrees (135 wanted; the "
                     "principal logarithm alone gives -45); %d faces past 180 degrees" % (tree, np.median(ang),
                                                                                          arap.beyond_pi))
    return ok


def main(argv):
    parser = argparse.ArgumentParser(description=__doc__.splitlines()[0])
    parser.add_argument("source", nargs="?")
    parser.add_argument("target", nargs="?")
    parser.add_argument("--t", type=float, nargs="*", default=[0.25, 0.5, 0.75])
    parser.add_argument("--out", help="write PREFIX_t<t>.obj for each --t")
    parser.add_argument("--check", action="store_true", help="run the checks")
    parser.add_argument("--tree", choices=("mst", "bfs"), default="mst", help="the rotation walk's tree")
    parser.add_argument("--data", default=DEFAULT_DATA, help="the shared data folder (horse/, cat/)")
    args = parser.parse_args(argv)
    if args.check:
        return 0 if check(args.data) else 1
    if not (args.source and args.target):
        parser.error("give SOURCE and TARGET, or --check")
    V0, F = read_obj(args.source)
    V1, F1 = read_obj(args.target)
    if len(V0) != len(V1) or not np.array_equal(F, F1):
        sys.exit("arap_baseline.py: source and target need the same vertices and triangles")
    arap = ArapInterpolation(V0, V1, F, args.tree)
    print("set-up (maps, polar decompositions, rotation walk, factorisation): %.3f s; %d faces past 180 "
          "degrees" % (arap.setup_seconds, arap.beyond_pi))
    for t in args.t:
        start = time.perf_counter()
        X = arap.frame(t)
        print("t = %g: %.4f s" % (t, time.perf_counter() - start))
        if args.out:
            write_obj("%s_t%.3f.obj" % (args.out, t), X, F)
    return 0


if __name__ == "__main__":
    sys.exit(main(sys.argv[1:]))
