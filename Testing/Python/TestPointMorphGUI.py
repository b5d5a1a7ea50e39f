"""GUI test: the paraview client, started under xvfb with PV_PLUGIN_PATH pointing at the plugin,
has the Point Morph filter; on the main job's pose pair (the SMPL man and the same man with his
left arm raised by code, Plugin/Scripts/pointmorph_poses.py) creating it as the active source (which
builds its properties panel), showing it coloured by LogStretchingEnergy with the README's recipe
(the path's LogStretchingEnergyRange from field data, automatic rescale off), and scrubbing the
animation to t = 0, 0.25, 0.5, 0.75, 1 keeps a colour range that is not degenerate (six decades,
the same at every t, also at t = 0 where every energy is 0), the data at the quarter times reach
into its upper half, and the point normals are present (6890 unit vectors) at every t. Run with
`POINTMORPH_GUI_QUIT=1 paraview --dr --script=<this>` (--test-script does not run Python here).
The verdict is written to $POINTMORPH_TEST_OUTPUT/gui-smoke.txt (the client's exit code does not
carry a Python failure) and checked by the ctest command. With POINTMORPH_GUI_SCREENSHOT=file the
view is also saved at t = 0.5."""
import os
import traceback

out = os.path.join(os.environ.get("POINTMORPH_TEST_OUTPUT", "."), "gui-smoke.txt")
lines = []
try:
    from paraview import servermanager, simple

    if not hasattr(simple, "PointMorph"):  # PV_PLUGIN_PATH should have loaded it at start-up
        lines.append("plugin not auto-loaded from PV_PLUGIN_PATH; loading it explicitly")
        simple.LoadPlugin(os.environ["POINTMORPH_PLUGIN"], ns=vars(simple))
    else:
        lines.append("plugin auto-loaded from PV_PLUGIN_PATH")
    import numpy as np
    from vtkmodules.util import numpy_support
    import pointmorph_testing as pmt

    pair_dir = os.path.join(os.path.dirname(out), "gui-pair")
    src_file, tgt_file = pmt.arm_pair_files(pair_dir)
    man = simple.XMLPolyDataReader(FileName=[src_file])
    raised = simple.XMLPolyDataReader(FileName=[tgt_file])
    morph = simple.PointMorph(Input=man, Target=raised)
    simple.SetActiveSource(morph)  # the properties panel is built for the active source
    view = simple.GetActiveViewOrCreate("RenderView")
    display = simple.Show(morph, view)
    scene = simple.GetAnimationScene()
    scene.UpdateAnimationUsingDataTimeSteps()
    steps = list(simple.GetTimeKeeper().TimestepValues)
    lines.append("time steps: %d, from %s to %s" % (len(steps), steps[0], steps[-1]))
    # The README's recipe, as a user does it at t = 0 right after Apply.
    simple.ColorBy(display, ("POINTS", "LogStretchingEnergy"))
    lut = simple.GetColorTransferFunction("LogStretchingEnergy")
    r = morph.FieldData["LogStretchingEnergyRange"]
    lut.RescaleTransferFunction(r.GetRange(0)[0], r.GetRange(1)[0])
    lut.AutomaticRescaleRangeMode = "Never"
    display.SetScalarBarVisibility(view, True)
    view.ResetCamera()
    # Scrubbing: the colour map's range holds, the data fill it, the normals are there.
    ranges, tops, normals = [], [], []
    for t in (0.0, 0.25, 0.5, 0.75, 1.0):
        scene.AnimationTime = t
        simple.Render(view)
        if t == 0.5 and os.environ.get("POINTMORPH_GUI_SCREENSHOT"):
            shot = os.environ["POINTMORPH_GUI_SCREENSHOT"]
            simple.SaveScreenshot(shot, view)
            try:  # the whole client window as Xvfb shows it (Pillow's X grab; no xwd here)
                from PIL import ImageGrab

                ImageGrab.grab(xdisplay=os.environ.get("DISPLAY")).save(
                    os.path.splitext(shot)[0] + "-screen.png")
            except Exception as error:  # noqa: BLE001 - a missing grab is no test failure
                lines.append("no screen grab: %s" % error)
        ranges.append((lut.RGBPoints[0], lut.RGBPoints[-4]))
        info = morph.PointData["LogStretchingEnergy"]
        tops.append(info.GetRange()[1] if info is not None else None)
        data = servermanager.Fetch(morph)
        n = data.GetPointData().GetNormals()
        if n is not None and n.GetNumberOfTuples() == 6890 and n.GetNumberOfComponents() == 3:
            lengths = np.linalg.norm(numpy_support.vtk_to_numpy(n), axis=1)
            normals.append(float(np.abs(lengths - 1.0).max()))
        else:
            normals.append(None)
    lines.append("colour range at t = 0, 0.25, 0.5, 0.75, 1: %s" % ranges)
    lines.append("largest LogStretchingEnergy at those t: %s" % tops)
    lines.append("normals: largest | |n| - 1 | at those t: %s" % normals)
    lo, hi = ranges[0]
    # The log range is six decades below the path's 99th percentile (the filter's floor): measured
    # [-8.41, -2.41]. At the quarter times the largest value is in the range's upper half (measured
    # -2.78, -2.16, -1.80); at t = 0 every energy is 0 (the floor, -8.41). The normals are unit
    # vectors in double precision: measured | |n| - 1 | <= 3.3e-16, bound 1e-12 (round-off).
    range_ok = all(r == ranges[0] for r in ranges) and abs(hi - lo - 6.0) < 1e-9
    fills = all(top is not None and top > lo + 3.0 for top in tops[1:4])
    good = (len(steps) == 101 and range_ok and fills
            and all(v is not None and v < 1e-12 for v in normals))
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
