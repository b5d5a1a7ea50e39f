# Emulate PointMorph's surfel reconstruction y = P(x) + F(x) ((1-t) d0 + t dT) on GIVEN node positions
# (MLS quadratic, quartic spline, K nearest nodes, PCA chart: Core/Geometry/ShapeFunctions.cpp, Charts.cpp,
# Shell/Surfels.cpp), and measure what it does to a known good in-between mesh (ARAP-c's frame).
# Usage: pvpython Benchmarks/fidelity_reconstruction.py PAIR [K=24] [nodes=2048]   (Benchmarks/FIDELITY.md)
import os
import sys
ROOT = os.path.dirname(os.path.dirname(os.path.abspath(__file__)))
sys.path.insert(0, os.path.join(ROOT, "Benchmarks"))

import numpy as np
import fidelity as fd
from paraview import simple
simple.LoadPlugin(os.environ.get("POINTMORPH_PLUGIN") or open(os.path.join(ROOT, "build", "PointMorphPlugin.path")).read().strip(), ns=vars(simple))
import pointmorph_testing as pmt
from scipy.spatial import cKDTree
OUT = os.path.join(ROOT, "Benchmarks", "out")
os.makedirs(OUT, exist_ok=True)
pair = sys.argv[1]; K = int(sys.argv[2]) if len(sys.argv) > 2 else 24
nn = int(sys.argv[3]) if len(sys.argv) > 3 else 2048
label, V0, V1, F, src, tgt = fd.load_pair(pair, os.environ.get("POINTMORPH_DATA_DIR", os.path.join(ROOT, "..", "shared", "data")))
topo = fd.Topology(V0, V1, F)
m = simple.PointMorph(Input=src, Target=tgt); m.NumberOfNodes = nn; m.NeighborhoodSize = K
d = pmt.fetch(m, 0.5)
nodes = np.nonzero(pmt.point_array(d, "SimulationNode") > 0.5)[0]
Xpm = pmt.points_of(d)
simple.Delete(m)
N0 = V0[nodes]
dist, idx = cKDTree(N0).query(V0, K)
rK = dist.max(1)
nb = N0[idx]                                   # n K 3
mean = nb.mean(1)
C = np.einsum("nki,nkj->nij", nb - mean[:, None], nb - mean[:, None])
w_, U = np.linalg.eigh(C)
e1, nrm = U[:, :, 2], U[:, :, 0]
e2 = np.cross(nrm, e1)
loc = np.stack([np.einsum("nki,ni->nk", nb - V0[:, None], e1), np.einsum("nki,ni->nk", nb - V0[:, None], e2)], -1)
r0 = 1.05 * rK
xi = loc / r0[:, None, None]
dd = np.linalg.norm(xi, axis=2)
w = np.where(dd < 1, 1 - 6 * dd**2 + 8 * dd**3 - 3 * dd**4, 0)
g = -12 + 24 * dd - 12 * dd**2
dw = np.where(dd[..., None] < 1, g[..., None] * (0 - xi), 0)    # d/dxi of w(xi_eval - xiI) at xi_eval = 0
P = np.stack([np.ones_like(dd), xi[..., 0], xi[..., 1], xi[..., 0]**2, xi[..., 0] * xi[..., 1], xi[..., 1]**2], -1)
A = np.einsum("nk,nki,nkj->nij", w, P, P)
A1 = np.einsum("nk,nki,nkj->nij", dw[..., 0], P, P)
A2 = np.einsum("nk,nki,nkj->nij", dw[..., 1], P, P)
Ainv = np.linalg.pinv(A)
p0 = np.zeros((len(V0), 6)); p0[:, 0] = 1
p1 = np.zeros((len(V0), 6)); p1[:, 1] = 1
p2 = np.zeros((len(V0), 6)); p2[:, 2] = 1
gg = np.einsum("nij,nj->ni", Ainv, p0)
g1 = np.einsum("nij,nj->ni", Ainv, p1 - np.einsum("nij,nj->ni", A1, gg))
g2 = np.einsum("nij,nj->ni", Ainv, p2 - np.einsum("nij,nj->ni", A2, gg))
phi = np.einsum("nki,ni->nk", P, gg) * w
d1 = (np.einsum("nki,ni->nk", P, g1) * w + np.einsum("nki,ni->nk", P, gg) * dw[..., 0]) / r0[:, None]
d2 = (np.einsum("nki,ni->nk", P, g2) * w + np.einsum("nki,ni->nk", P, gg) * dw[..., 1]) / r0[:, None]
print("partition of unity err %.1e, linear reproduction err %.1e" % (np.abs(phi.sum(1) - 1).max(),
      np.abs(np.einsum("nk,nki->ni", phi, nb) - V0).max()))
def geom(X):
    Nx = X[nodes][idx]
    pos = np.einsum("nk,nki->ni", phi, Nx)
    a1 = np.einsum("nk,nki->ni", d1, Nx); a2 = np.einsum("nk,nki->ni", d2, Nx)
    n = np.cross(a1, a2); n /= np.linalg.norm(n, axis=1)[:, None]
    f1 = a1 / np.linalg.norm(a1, axis=1)[:, None]
    Fr = np.stack([f1, np.cross(n, f1), n], -1)   # columns
    return pos, Fr
pos0, F0 = geom(V0); pos1, F1 = geom(V1)
D0 = np.einsum("nji,nj->ni", F0, V0 - pos0); D1 = np.einsum("nji,nj->ni", F1, V1 - pos1)
diag = fd.arap_baseline.diagonal(V0)
print("detail offset |d0| / mean edge: median %.2f  p90 %.2f ; normal share %.2f" % (
    np.median(np.linalg.norm(D0, axis=1)) / topo.l0.mean(), np.percentile(np.linalg.norm(D0, axis=1), 90) / topo.l0.mean(),
    np.mean(np.abs(D0[:, 2])) / np.mean(np.linalg.norm(D0, axis=1))))
arap = fd.arap_baseline.ArapInterpolation(V0, V1, F, "mst")
key = {tuple(e): i for i, e in enumerate(topo.edges)}
strain = np.abs(np.log(topo.l1 / topo.l0))[[key[tuple(sorted(e))] for e in topo.iedge]]
low = strain <= np.median(strain)
def rec(X, t, mode="blend"):
    pos, Fr = geom(X)
    if mode == "blend":
        dt = (1 - t) * D0 + t * D1
    return pos + np.einsum("nij,nj->ni", Fr, dt)
for t in (0.0, 1.0):
    Y = rec(V0 if t == 0 else V1, t)
    print("t=%g: reconstruction of the input from its own nodes: max err / diag %.1e" % (t, np.abs(Y - (V0 if t == 0 else V1)).max() / diag))
rows = {"ARAP frame": [], "ARAP nodes -> recon": [], "PointMorph": []}
lows = {k: [] for k in rows}
for t in fd.TIMES:
    XA = arap.frame(t)
    Y = rec(XA, t)
    for k, X in (("ARAP frame", XA), ("ARAP nodes -> recon", Y)):
        rows[k].append(topo.measure(X, t)); lows[k].append(topo.bend_errors(X, t)[low].mean())
    if t == 0.5:
        print("recon vs ARAP frame at 0.5: rms dist/diag %.2e" % (np.sqrt(((Y - XA)**2).sum(1).mean()) / diag))
        rows["PointMorph"].append(topo.measure(Xpm, t)); lows["PointMorph"].append(topo.bend_errors(Xpm, t)[low].mean())
for k in rows:
    mm = fd.mean_over_t(rows[k])
    print("%-22s %s  low-strain bend %.4f %s" % (k, " ".join("%s %.4g" % (q, mm[q]) for q in fd.MEASURES), np.mean(lows[k]), "(t=0.5 only)" if k == "PointMorph" else ""))

if os.environ.get("NOINV"): sys.exit(0)
# ---- invert an output at t = 0.5 for its node positions (validates the emulation)
import scipy.sparse as sp, scipy.sparse.linalg as spl
t = 0.5
n = len(V0)
Phi = sp.csr_matrix((phi.ravel(), (np.repeat(np.arange(n), K), idx.ravel())), shape=(n, len(nodes)))
solve = spl.factorized((Phi.T @ Phi).tocsc())
Dt = (1 - t) * D0 + t * D1
from scipy.optimize import least_squares
rows_ = np.repeat(np.arange(n), K)
Sp = sp.lil_matrix((3 * n, 3 * len(nodes)), dtype=int)
for a in range(3):
    for b in range(3):
        Sp[3 * rows_ + a, 3 * idx.ravel() + b] = 1
Sp = Sp.tocsr()
def invert(Y, X_init):
    full = np.zeros_like(V0)
    def fun(z):
        full[nodes] = z.reshape(-1, 3)
        return ((rec(full, t) - Y) / diag).ravel()
    r = least_squares(fun, X_init.ravel(), jac_sparsity=Sp, method="trf", x_scale=diag, xtol=1e-14, ftol=1e-14, gtol=1e-14, max_nfev=30, tr_solver="lsmr")
    full[nodes] = r.x.reshape(-1, 3)
    res = rec(full, t) - Y
    print("inversion: nfev %d, residual / diag: rms %.2e max %.2e" % (r.nfev, np.sqrt((res**2).sum(1).mean()) / diag, np.abs(res).max() / diag), flush=True)
    return full
XA5 = arap.frame(0.5)
Ysyn = rec(XA5, 0.5)
if 0: Xs = invert(Ysyn, np.stack([solve(Phi.T @ (Ysyn - np.einsum('nij,nj->ni', geom(XA5)[1], Dt))[:, c]) for c in range(3)], 1) + 1e-3 * diag); print("  recovered nodes vs ARAP nodes: max %.1e" % (np.abs(Xs[nodes] - XA5[nodes]).max() / diag))
import os
if os.path.exists(os.path.join(OUT, "nodes_%s.npy" % pair)):
    Xp = np.zeros_like(V0); Xp[nodes] = np.load(os.path.join(OUT, "nodes_%s.npy" % pair)); print("PM nodes loaded; recon residual %.1e" % (np.abs(rec(Xp, t) - Xpm).max() / diag))
else:
    print("PointMorph frame:"); _, Fp = geom(Xpm); Xp = invert(Xpm, np.stack([solve(Phi.T @ (Xpm - np.einsum('nij,nj->ni', Fp, Dt))[:, c]) for c in range(3)], 1))
np.save(os.path.join(OUT, "nodes_%s.npy" % pair), Xp[nodes])

# ---- decomposition at t = 0.5
def polar_frames(X):
    """Per vertex: R = polar rotation of [a1 a2 n](X) [a1 a2 n](V0)^-1, applied to the source detail frame."""
    Nx = X[nodes][idx]; N0_ = V0[nodes][idx]
    def basis(Nn):
        a1 = np.einsum("nk,nki->ni", d1, Nn); a2 = np.einsum("nk,nki->ni", d2, Nn)
        nn_ = np.cross(a1, a2); nn_ /= np.linalg.norm(nn_, axis=1)[:, None]
        return np.stack([a1, a2, nn_], -1)
    Fg = basis(Nx) @ np.linalg.inv(basis(N0_))
    U, S, Vt = np.linalg.svd(Fg)
    R = U @ Vt
    return R
def rec_polar(X, t):
    pos, _ = geom(X)
    R1 = polar_frames(V1)
    R = polar_frames(X)
    # detail in world at the source and, brought back by the target's polar rotation, at the target
    w0 = V0 - pos0
    w1 = np.einsum("nji,nj->ni", R1, V1 - pos1)
    return pos + np.einsum("nij,nj->ni", R, (1 - t) * w0 + t * w1)
def Pmesh_err(X, t):
    P0_, _ = geom(V0); P1_, _ = geom(V1); Pt, _ = geom(X)
    tp = fd.Topology(P0_, P1_, F)
    return tp.bend_errors(Pt, t)
XA5 = arap.frame(0.5)
for name, X in (("PointMorph nodes", Xp), ("ARAP-c nodes", XA5)):
    b_rec = topo.bend_errors(rec(X, 0.5), 0.5)
    b_pol = topo.bend_errors(rec_polar(X, 0.5), 0.5)
    b_P = Pmesh_err(X, 0.5)
    print("%-18s t=0.5 bend: a1-frame recon %.4f (low %.4f) | polar-frame recon %.4f (low %.4f) | approximant mesh P alone %.4f (low %.4f)" % (
        name, b_rec.mean(), b_rec[low].mean(), b_pol.mean(), b_pol[low].mean(), b_P.mean(), b_P[low].mean()))
print("ARAP-c frame itself t=0.5 bend %.4f (low %.4f)" % (topo.bend_errors(XA5, 0.5).mean(), topo.bend_errors(XA5, 0.5)[low].mean()))
print("node positions PM vs ARAP at t=0.5 after rigid fit: rms/diag %.2e" % (np.sqrt((fd.np.linalg.norm((lambda a,b:(a-a.mean(0))@ (lambda U,S,Vt:(U@np.diag([1,1,np.sign(np.linalg.det(U@Vt))])@Vt))(*np.linalg.svd((a-a.mean(0)).T@(b-b.mean(0)))) - (b-b.mean(0)))(Xp[nodes], XA5[nodes]), axis=1)**2).mean()) / diag))
