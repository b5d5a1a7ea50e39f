"""README.md's pvpython block ("Using the plugin"), run exactly as written: it is taken from the
README, not copied here, and run in a folder where `build` and `Data` are links to this build and
to the sources' Data/, as they are at the repository root after the build. Afterwards the colour map
holds the path's LogBendingEnergyRange, the screenshot exists and Plot Global Variables Over Time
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
points = ns["lut"].RGBPoints
print("LogBendingEnergyRange [%.4f, %.4f]; colour map [%.4f, %.4f]" % (lo, hi, points[0], points[-4]))
ok.check(hi - lo > 5.99 and points[0] == lo and points[-4] == hi,
         "the colour map holds the path's six-decade log range")
ok.check(ns["lut"].AutomaticRescaleRangeMode == "Never", "automatic rescale is off")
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
simple_view = ns.get("view")
if simple_view is not None:
    ns["Delete"](simple_view)  # pvbatch crashes at exit with live views
ok.exit()
