"""README.md's pvpython block ("Using the plugin"), run exactly as written: it is taken from the
README, not copied here, and run in a folder where `build` and `Data` are links to this build and
to the sources' Data/, as they are at the repository root after the build. Afterwards the colour map
holds the path's LogBendingEnergyRange (set by ColorBy alone), the screenshot exists and Plot Global Variables Over Time
has the totals for the 101 time steps."""
import os
import re
import sys
import tempfile

import pointmorph_testing as pmt

ok = pmt.Checker()
readme = open(os.path.join(pmt.SOURCE_DIR, "README.md")).read()
section = readme[readme.index("## Using the plugin"):]
blocks = re.findall(r"```python\n(.*?)```", section, re.S)
ok.check(len(blocks) >= 1, "README's Using the plugin has a python block")
code = "\n".join(line[2:] if line.startswith("  ") else line for line in blocks[0].splitlines())
print("---- README block\n%s\n----" % code)

build = os.environ.get("POINTMORPH_BUILD_DIR", os.path.join(pmt.SOURCE_DIR, "build"))
pmt.require_data(os.path.join(pmt.DATA_DIR, "human_man.obj"), os.path.join(pmt.DATA_DIR, "human_woman.obj"))
root = tempfile.mkdtemp(prefix="pointmorph-readme-")
os.symlink(build, os.path.join(root, "build"))
os.symlink(pmt.DATA_DIR, os.path.join(root, "Data"))
os.chdir(root)
ns = {"__name__": "__main__"}
exec(compile(code, "README.md", "exec"), ns)

r = ns["m"].FieldData["LogBendingEnergyRange"]
lo, hi = r.GetRange(0)[0], r.GetRange(1)[0]
from paraview import simple  # noqa: E402

points = simple.GetColorTransferFunction("LogBendingEnergy").RGBPoints
print("LogBendingEnergyRange [%.4f, %.4f]; colour map [%.4f, %.4f]" % (lo, hi, points[0], points[-4]))
# ColorBy alone: the array reports the path's range as its own (ParaView's view time is 0 there,
# where every energy is 0, so the map is exactly the path's six decades).
ok.check(hi - lo > 5.99 and points[0] == lo and points[-4] == hi,
         "ColorBy alone gives the colour map the path's six-decade log range")
shot = os.path.join(root, "morph_t0.5.png")
ok.check(os.path.exists(shot) and os.path.getsize(shot) > 1000, "wrote morph_t0.5.png")
from paraview import servermanager  # noqa: E402

table = servermanager.Fetch(ns["totals"])
columns = [table.GetColumnName(i) for i in range(table.GetNumberOfColumns())]
rows = table.GetNumberOfRows()
print("Plot Global Variables Over Time: %d rows, columns %s" % (rows, columns))
ok.check(rows == 101 and "TotalBendingEnergy" in columns and "TotalStretchingEnergy" in columns,
         "the totals for 101 time steps")
bending = table.GetColumnByName("TotalBendingEnergy")
values = [bending.GetValue(i) for i in range(rows)]
print("TotalBendingEnergy at t = 0, 0.5, 1: %.3g %.3g %.3g" % (values[0], values[50], values[100]))
# 0 at the source (no strain), growing to the target's bending against the source
ok.check(values[0] == 0.0 and 0.0 < values[50] < values[100], "TotalBendingEnergy 0 at t = 0, growing")
# The Point Correspondence block, run after the first (it uses its src and tgt), as written.
ok.check(len(blocks) >= 2, "README's Using the plugin has the Point Correspondence block")
if len(blocks) >= 2:
    code2 = "\n".join(line[2:] if line.startswith("  ") else line for line in blocks[1].splitlines())
    print("---- README block 2\n%s\n----" % code2)
    exec(compile(code2, "README.md", "exec"), ns)
    import numpy as np  # noqa: E402

    placed = servermanager.Fetch(ns["corr"])
    woman = pmt.points_of(servermanager.Fetch(ns["tgt"]))
    p = pmt.points_of(placed)
    diag = pmt.diagonal(woman)
    # The man registered onto the woman (same topology): his vertex i lands near her vertex i (measured
    # 0.27% of the diagonal on the resampled woman in TestPointCorrespondence).
    err = np.linalg.norm(p - woman, axis=1).mean() / diag
    print("Point Correspondence: %d points, mean distance to the woman's vertex of the same id %.2e of the "
          "diagonal" % (placed.GetNumberOfPoints(), err))
    ok.check(placed.GetNumberOfPoints() == 6890 and err < 5e-3,
             "Point Correspondence places the man's 6890 points on the woman (mean %.2e)" % err)
    ns["morph"].UpdatePipeline(1.0)
    end = pmt.points_of(servermanager.Fetch(ns["morph"]))
    land = np.linalg.norm(end - p, axis=1).max() / diag
    # Measured 5.7e-16: the endpoint's round-off floor, as TestPointMorphBar's 1e-12.
    ok.check(land < 1e-12, "PointMorph onto it lands on it at t = 1 (max %.1e of the diagonal)" % land)
simple_view = ns.get("view")
if simple_view is not None:
    ns["Delete"](simple_view)  # pvbatch crashes at exit with live views
ok.exit()
