"""How well can any normal computed from a point cloud's positions alone match a mesh's vertex normals?
A plane fitted (PCA) to each vertex and its k nearest source vertices, at the source's positions (t = 0)
and at the target's (t = 1, where the morph's positions are exact), against the mean of the polygons' unit
normals (vtkPolyDataNormals without splitting), unsigned. The bound a point cloud's Normals face
(Benchmarks/FIDELITY.md, "Normals").
    /usr/bin/python3 Benchmarks/normals_from_points.py [DATA_DIR]"""
import os
import sys

import numpy as np
from scipy.spatial import cKDTree

data = sys.argv[1] if len(sys.argv) > 1 else os.path.join(os.path.dirname(__file__), "..", "..", "shared", "data")


def read_obj(path):
    v, f = [], []
    for line in open(path):
        if line.startswith("v "):
            v.append([float(x) for x in line.split()[1:4]])
        elif line.startswith("f "):
            f.append([int(x.split("/")[0]) - 1 for x in line.split()[1:4]])
    return np.array(v), np.array(f)


def mesh_normals(v, f):
    fn = np.cross(v[f[:, 1]] - v[f[:, 0]], v[f[:, 2]] - v[f[:, 0]])
    fn /= np.linalg.norm(fn, axis=1)[:, None] + 1e-300
    n = np.zeros_like(v)
    for k in range(3):
        np.add.at(n, f[:, k], fn)
    return n / (np.linalg.norm(n, axis=1)[:, None] + 1e-300)


for src_file, tgt_file in (("horse/horse_ref.obj", "horse/horse-03.obj"), ("cat/cat-reference.obj", "cat/cat-07.obj")):
    s, f = read_obj(os.path.join(data, src_file))
    t, _ = read_obj(os.path.join(data, tgt_file))
    for k in (8, 12, 16, 24):
        _, idx = cKDTree(s).query(s, k + 1)
        row = []
        for x, ref in ((s, mesh_normals(s, f)), (t, mesh_normals(t, f))):
            p = x[idx] - x[idx].mean(axis=1, keepdims=True)
            n = np.linalg.eigh(np.einsum("nki,nkj->nij", p, p))[1][:, :, 0]
            angle = np.degrees(np.arccos(np.clip(np.abs((n * ref).sum(axis=1)), 0.0, 1.0)))
            row.append("%.1f%% / %.1f%%" % (100 * (angle > 20).mean(), 100 * (angle > 60).mean()))
        print("%s -> %s, k = %d: more than 20 / 60 degrees off at t = 0: %s, at t = 1: %s" % (
            os.path.basename(src_file), os.path.basename(tgt_file), k, row[0], row[1]))
