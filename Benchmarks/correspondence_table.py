"""Markdown table of Benchmarks/out/correspondence.txt (the key=value lines of correspondence.sh)."""
import shlex
import sys

path = sys.argv[1] if len(sys.argv) > 1 else "Benchmarks/out/correspondence.txt"
cols = [("case", "case"), ("points", "points"), ("targetPoints", "target"), ("turn", "turned"),
        ("landmarks", "landmarks"), ("isometric", "poses of one shape"), ("spectral", "ZoomOut"),
        ("nodes", "nodes"), ("factorizations", "factorisations"),
        ("seconds", "s"), ("rigidError", "rigid start error"),
        ("spectralError", "ZoomOut map error"), ("error", "error"), ("far", "far"),
        ("residual", "distance to target"), ("targetToOutput", "target to output"),
        ("coverage", "coverage"), ("normalsAgree", "normals agree"),
        ("untangle", "fold removal"), ("folded", "facing against")]
print("| " + " | ".join(c[1] for c in cols) + " |")
print("|" + " --- |" * len(cols))
for line in (l for l in open(path) if l.startswith("case=") and "seconds=" in l):
    kv = dict(t.split("=", 1) for t in shlex.split(line) if "=" in t)
    row = []
    for key, _ in cols:
        v = kv.get(key, "")
        if key in ("error", "rigidError", "far", "spectralError") and (
                kv.get(key, "-").startswith("-") or kv.get("error", "").startswith("-")):
            v = "-"
        elif key in ("error", "rigidError", "far", "spectralError"):
            v = "%.2f%%" % (100 * float(v))
        elif key in ("isometric", "spectral"):
            v = "yes" if v == "1" else ""
        elif key == "untangle":
            v = "off" if v == "0" else ""
        elif key == "turn":
            v = "yes" if v == "1" else ""
        elif key == "landmarks" and kv.get("placement") in ("paws", "ids"):
            v += " (%s)" % kv["placement"]
        elif key == "seconds":
            v = "%.1f" % float(v)
        row.append(v)
    print("| " + " | ".join(row) + " |")
