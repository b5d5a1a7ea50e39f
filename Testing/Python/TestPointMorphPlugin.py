"""The plugin loads; the filter has its properties and defaults; it reports the morph as time
(TimestepValues) without the inputs' own time; a change of time does not re-execute upstream."""
import builtins
import os

from paraview.simple import *  # noqa: F401,F403
from paraview import servermanager

import pointmorph_testing as pmt

pmt.load_plugin(globals())
ok = pmt.Checker()

ok.check("PointMorph" in globals(), "PointMorph() is defined after LoadPlugin")

# A source with its own time steps (0, 2, 5): the filter must neither forward them nor make the
# source re-execute when the morph time changes.
src = ProgrammableSource(OutputDataSetType="vtkPolyData")
src.Script = """
from vtkmodules.vtkFiltersSources import vtkPlaneSource
plane = vtkPlaneSource()
plane.SetResolution(9, 9)
plane.Update()
self.GetPolyDataOutput().ShallowCopy(plane.GetOutput())
"""
src.ScriptRequestInformation = """
executive = self.GetExecutive()
info = executive.GetOutputInformation(0)
info.Remove(executive.TIME_STEPS())
for value in (0.0, 2.0, 5.0):
    info.Append(executive.TIME_STEPS(), value)
info.Remove(executive.TIME_RANGE())
info.Append(executive.TIME_RANGE(), 0.0)
info.Append(executive.TIME_RANGE(), 5.0)
"""
src.UpdatePipeline(2.0)
tgt = Transform(Input=src)
tgt.Transform.Rotate = [0, 0, 30]
morph = PointMorph(Input=src, Target=tgt)

expected = {
    "NumberOfFrames": 101,
    "NumberOfNodes": 0,
    "Tolerance": 1e-3,
    "DetectArticulation": 1,
    "NeighborhoodSize": 24,
    "YoungsModulus": 1.0,
    "PoissonRatio": 0.3,
    "Thickness": 0.0,
    "IncrementalSteps": 5,
    "IterationsPerStep": 2,
    "Method": "Physical",
    "CorrespondenceArrayName": "(by index)",
    "ComputeEnergies": 1,
    "DetailOffsets": 1,
    "Basis": "Quadratic",
}
names = morph.ListProperties()
for name, value in expected.items():
    if ok.check(name in names, "property %s exists" % name):
        actual = morph.GetPropertyValue(name)
        ok.check(actual == value, "default %s = %r (got %r)" % (name, value, actual))
ok.check("Input" in names and "Target" in names, "Input and Target input properties exist")

# documentation and panel visibility in the XML definition
prop = morph.GetProperty("NeighborhoodSize").SMProperty
ok.check(prop.GetDocumentation() is not None, "NeighborhoodSize is documented")
ok.check(prop.GetPanelVisibility() == "advanced", "NeighborhoodSize is an advanced property")
for name in expected:
    doc = morph.GetProperty(name).SMProperty.GetDocumentation()
    ok.check(doc is not None and doc.GetShortHelp(), "%s has a short help" % name)

steps = list(morph.TimestepValues)
ok.check(len(steps) == 101, "101 TimestepValues (got %d)" % len(steps))
ok.check(builtins.max(abs(a - i / 100.0) for i, a in enumerate(steps)) < 1e-12, "TimestepValues = 0, 0.01 .. 1")
# the quarter times are on the time toolbar exactly (i / 100 is what the filter computes)
ok.check(builtins.all(q in steps for q in (0.25, 0.5, 0.75)), "t = 0.25, 0.5, 0.75 are time steps")
time_range = list(morph.GetPropertyValue("TimeRange"))
ok.check(time_range == [0.0, 1.0], "TimeRange = [0, 1] (got %s)" % time_range)
morph.NumberOfFrames = 5
morph.UpdatePipelineInformation()
ok.check(list(morph.TimestepValues) == [0.0, 0.25, 0.5, 0.75, 1.0], "NumberOfFrames 5 -> 5 steps")
morph.NumberOfFrames = 11
# the animation scene picks up the time steps
scene = GetAnimationScene()
scene.UpdateAnimationUsingDataTimeSteps()
ok.check(len(GetTimeKeeper().TimestepValues) == 11, "time keeper sees 11 time steps")

# arbitrary t, and no upstream re-execution when only t changes
morph.Method = "Linear"  # this test is about the pipeline, not the solver
d = pmt.fetch(morph, 0.37)
ok.check(d.GetNumberOfPoints() == 100, "t = 0.37 gives 100 points (got %d)" % d.GetNumberOfPoints())
ok.check(abs(pmt.field_value(d, "MorphTime") - 0.37) < 1e-15, "MorphTime = 0.37")
upstream = src.GetClientSideObject().GetOutputDataObject(0).GetMTime()
transform = tgt.GetClientSideObject().GetOutputDataObject(0).GetMTime()
for t in (0.1, 0.5, 0.9, 2.0, 0.37):
    morph.UpdatePipeline(t)
ok.check(src.GetClientSideObject().GetOutputDataObject(0).GetMTime() == upstream,
         "changing t does not re-execute the Input's pipeline")
ok.check(tgt.GetClientSideObject().GetOutputDataObject(0).GetMTime() == transform,
         "changing t does not re-execute the Target's pipeline")
out = morph.GetClientSideObject().GetOutputDataObject(0)
ok.check(abs(out.GetInformation().Get(out.DATA_TIME_STEP()) - 0.37) < 1e-15, "DATA_TIME_STEP = t")

# outside [0, 1]: clamped with a warning
catcher = pmt.ErrorCatcher(morph.GetClientSideObject())
d = pmt.fetch(morph, 1.5)
ok.check(abs(pmt.field_value(d, "MorphTime") - 1.0) < 1e-15, "t = 1.5 is clamped to 1")
ok.check(any("clamped" in w for w in catcher.warnings), "clamping warns (%s)" % catcher.warnings)

# The panel hides what Method Linear does not use: a visibility decorator on Method = 0 (Physical).
physical_only = ("YoungsModulus", "PoissonRatio", "Thickness", "YoungsModulusScaleArrayName",
                 "ThicknessArrayName", "NumberOfNodes", "NeighborhoodSize", "Basis",
                 "DetailOffsets", "IncrementalSteps", "IterationsPerStep", "ComputeEnergies")
for name in physical_only + ("NumberOfFrames", "CorrespondenceArrayName"):
    hints = morph.GetProperty(name).SMProperty.GetHints()
    decorator = hints.FindNestedElementByName("PropertyWidgetDecorator") if hints else None
    hidden = (decorator is not None and decorator.GetAttribute("type") == "GenericDecorator"
              and decorator.GetAttribute("mode") == "visibility" and decorator.GetAttribute("property") == "Method"
              and decorator.GetAttribute("value") == "0")
    ok.check(hidden == (name in physical_only),
             "%s is %s with Method Linear" % (name, "hidden" if name in physical_only else "shown"))

# Every field-data value is explained in the filter's help, and the help is built for the "?" button
# when this ParaView's documentation tools are installed (see the top-level CMakeLists.txt).
doc = morph.SMProxy.GetDocumentation().GetDescription()
for word in ("MorphTime", "TotalStretchingEnergy", "TotalBendingEnergy", "TotalResidualEnergy", "Solves",
             "linear solves", "Normals"):
    ok.check(word in doc, "the filter's documentation explains %s" % word)
help_html = os.path.join(os.environ.get("POINTMORPH_BUILD_DIR", ""), "Plugin", "paraview_help",
                         "filters.PointMorph.html")
if os.environ.get("POINTMORPH_HELP_BUILT") == "ON":
    ok.check(os.path.isfile(help_html) and "linear solves" in open(help_html).read(),
             "the GUI help page is built (%s)" % help_html)
else:
    print("skip  the GUI help page: the Qt help tools were not found at configure time")

Delete(morph)
ok.exit()
