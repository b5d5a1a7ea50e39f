"""GUI smoke test: the paraview client, started under xvfb with PV_PLUGIN_PATH pointing at the
plugin, has the Point Morph filter; creating it as the active source (which builds its properties
panel), showing it and animating to t = 0.5 gives the morph; scrubbing t = 0, 0.25, 0.5, 0.75 keeps
the path's StretchingEnergyRange (not degenerate at t = 0, where every energy is 0) and the point
normals. Run with
`POINTMORPH_GUI_QUIT=1 paraview --dr --script=<this>` (--test-script does not run Python here).
The verdict is written to $POINTMORPH_TEST_OUTPUT/gui-smoke.txt (the client's exit code does not
carry a Python failure) and checked by the ctest command."""
import os
import traceback

out = os.path.join(os.environ.get("POINTMORPH_TEST_OUTPUT", "."), "gui-smoke.txt")
lines = []
try:
    from paraview import simple

    if not hasattr(simple, "PointMorph"):  # PV_PLUGIN_PATH should have loaded it at start-up
        lines.append("plugin not auto-loaded from PV_PLUGIN_PATH; loading it explicitly")
        simple.LoadPlugin(os.environ["POINTMORPH_PLUGIN"], ns=vars(simple))
    else:
        lines.append("plugin auto-loaded from PV_PLUGIN_PATH")
    plane = simple.Plane(XResolution=19, YResolution=9)
    bent = simple.Transform(Input=plane)
    bent.Transform.Rotate = [0.0, 40.0, 0.0]
    bent.Transform.Scale = [1.3, 1.0, 1.0]  # not rigid: the shell is stretched, so energies are not 0
    morph = simple.PointMorph(Input=plane, Target=bent)
    simple.SetActiveSource(morph)  # the properties panel is built for the active source
    view = simple.GetActiveViewOrCreate("RenderView")
    display = simple.Show(morph, view)
    simple.ColorBy(display, ("POINTS", "BendingEnergy"))
    scene = simple.GetAnimationScene()
    scene.UpdateAnimationUsingDataTimeSteps()
    steps = list(simple.GetTimeKeeper().TimestepValues)
    lines.append("time steps %s" % steps)
    scene.AnimationTime = 0.5
    simple.Render(view)
    n = morph.GetDataInformation().GetNumberOfPoints()
    lines.append("points at t = 0.5: %d" % n)
    arrays = [morph.PointData.GetArray(i).GetName() for i in range(len(morph.PointData))]
    lines.append("arrays %s" % arrays)
    # Scrubbing: the path's range (field data) is known at t = 0, where every energy is 0, and the
    # same at the quarter times; the normals are present at every t.
    ranges, normals = [], []
    for t in (0.0, 0.25, 0.5, 0.75):
        scene.AnimationTime = t
        simple.Render(view)
        r = morph.FieldData["StretchingEnergyRange"]
        ranges.append((r.GetRange(0)[0], r.GetRange(1)[0]) if r is not None else None)
        normals.append(morph.PointData["Normals"] is not None)
    lines.append("StretchingEnergyRange at t = 0, 0.25, 0.5, 0.75: %s; normals %s" % (ranges, normals))
    range_ok = all(r is not None and r == ranges[0] and r[1] > r[0] for r in ranges)
    good = (n == 200 and len(steps) == 101 and "StretchingEnergy" in arrays and all(normals)
            and range_ok)
    lines.append("RESULT " + ("PASS" if good else "FAIL"))
except Exception:  # noqa: BLE001 - report anything
    lines.append(traceback.format_exc())
    lines.append("RESULT FAIL")
with open(out, "w") as f:
    f.write("\n".join(lines) + "\n")
print("\n".join(lines))
if os.environ.get("POINTMORPH_GUI_QUIT"):
    # run with `paraview --script=...`, which has no way to quit: leave the process directly
    os._exit(0)
