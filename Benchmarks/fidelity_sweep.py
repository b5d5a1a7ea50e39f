"""PointMorph's filter properties against ARAP-c on one pair (Benchmarks/FIDELITY.md, "Where the error
comes from"): each configuration's edge / edge' / bend / area means over t = 0.25, 0.5, 0.75, their ratios
to ARAP-c's, the set-up time, the EndpointError, and the bend error at t = 0.5 on the least-stretched half
and the most-stretched 1% of the edges.

    pvpython Benchmarks/fidelity_sweep.py PAIR OUT.json 'label:{"Prop": value, ...}' ...
    e.g. pvpython Benchmarks/fidelity_sweep.py horse-01 out/sweep.json 'default:{}' 'its3:{"IterationsPerStep": 3}'
         'thick2:{"Thickness": "2D"}'     (Thickness "xD": x times the default, 1% of the diagonal)
"""
import sys, os, json, time
ROOT = os.path.dirname(os.path.dirname(os.path.abspath(__file__)))
sys.path.insert(0, os.path.join(ROOT, "Benchmarks"))

import numpy as np
import fidelity as fd
from paraview import simple
simple.LoadPlugin(os.environ.get("POINTMORPH_PLUGIN") or open(os.path.join(ROOT, "build", "PointMorphPlugin.path")).read().strip(), ns=vars(simple))
import pointmorph_testing as pmt

pair, out = sys.argv[1], sys.argv[2]
configs = [(a.split(":", 1)[0], json.loads(a.split(":", 1)[1])) for a in sys.argv[3:]]
data = os.environ.get("POINTMORPH_DATA_DIR", os.path.join(ROOT, "..", "shared", "data"))
label, V0, V1, F, src, tgt = fd.load_pair(pair, data)
topo = fd.Topology(V0, V1, F)
diag = fd.arap_baseline.diagonal(V0)
res = {"pair": pair, "diag": diag, "h_default": 0.01 * diag, "runs": {}}
if os.path.exists(out):
    res = json.load(open(out))

def extras(X):
    d = {"spread": fd.spread(topo, X, 0.5)}
    if pair.startswith("arm-"):
        d["regions"] = fd.arm_regions(topo, V0, X, 0.5)
    return d

if "arap" not in res["runs"]:
    a = fd.run_arap(V0, V1, F, topo)
    res["runs"]["arap"] = {"mean": a["mean"], "setup_s": a["setup_s"], **extras(a["X"][0.5])}

for name, props in configs:
    props = dict(props)
    if isinstance(props.get("Thickness"), str):
        props["Thickness"] = float(props["Thickness"][:-1]) * 0.01 * diag
    r = fd.run_pointmorph(src, tgt, topo, F, frames=False, normals=False, **props)
    # residual energy at t=0.5 from a fresh fetch is costly; skip
    row = {"props": props, "mean": r["mean"], "rows": r["rows"], "setup_s": r["setup_s"],
           "endpoint": r["endpoint"], "nodes": r["nodes"], **extras(r["X"][0.5])}
    res["runs"][name] = row
    a = res["runs"]["arap"]["mean"]
    print("%-14s %s | setup %.2fs end %.1e | ratios %s | lowstrain %.4f high %.4f%s" % (
        name, " ".join("%.4g" % r["mean"][k] for k in fd.MEASURES), r["setup_s"], r["endpoint"],
        " ".join("%.2f" % (r["mean"][k] / a[k]) for k in fd.MEASURES),
        row["spread"]["low_strain"], row["spread"]["high_strain"],
        (" arm %.5f sh %.5f body %.5f" % (row["regions"]["arm"], row["regions"]["blend"], row["regions"]["body"]))
        if "regions" in row else ""), flush=True)
    json.dump(res, open(out, "w"), indent=1)
print("ARAP", " ".join("%.4g" % res["runs"]["arap"]["mean"][k] for k in fd.MEASURES), "lowstrain %.4f" % res["runs"]["arap"]["spread"]["low_strain"],
      ("arm %.5f" % res["runs"]["arap"]["regions"]["arm"]) if pair.startswith("arm-") else "")
