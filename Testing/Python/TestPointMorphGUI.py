"""GUI test: the paraview client, started under xvfb with PV_PLUGIN_PATH pointing at the plugin, has
the Point Morph filter. On a horse pose pair of ../shared/data (horse_ref -> horse-01) it creates the
filter as the active source (which builds its properties panel), shows it at t = 0 as Apply does, and
colours it by each energy array with nothing but ColorBy, as a user picks the array in the toolbar.
Checked, for StretchingEnergy, BendingEnergy, LogStretchingEnergy and LogBendingEnergy:
- the colour range set at t = 0 (where every energy is 0) is the path's range (the field data's
  <name>Range), not degenerate;
- scrubbing to t = 0.25, 0.5, 0.75 keeps that range (ParaView's default "grow and update on Apply"
  mode does not rescale on a new time), and the data reach into its upper half there;
- pressing "Rescale to Data Range" at those t gives a range that contains the path's range.
Screenshots coloured by LogBendingEnergy at t = 0.25, 0.5, 0.75 are compared: the horse is not one
solid colour (as it was when t = 0's degenerate range was used), and the three frames differ (the
colours move over the path under one map). The default line chart of Plot Global Variables Over Time
shows the energy totals and nothing else. The Physical Temporal Interpolator, applied to a strip series,
plays in the animation scene and shows the keyframe at its time. The point normals are unit vectors at
every t.

Run with `POINTMORPH_GUI_QUIT=1 paraview --dr --script=<this>` (--test-script does not run Python
here). The verdict is written to $POINTMORPH_TEST_OUTPUT/gui-smoke.txt (the client's exit code does
not carry a Python failure) and checked by the ctest command; the screenshots are written beside it."""
import os
import traceback

out_dir = os.environ.get("POINTMORPH_TEST_OUTPUT", ".")
out = os.path.join(out_dir, "gui-smoke.txt")
lines = []


def horse_pixels(png):
    """The screenshot's pixels that are not the background, as an (m, 3) uint8 array."""
    import numpy as np
    from vtkmodules.util import numpy_support
    from vtkmodules.vtkIOImage import vtkPNGReader

    reader = vtkPNGReader()
    reader.SetFileName(png)
    reader.Update()
    image = reader.GetOutput()
    rgb = numpy_support.vtk_to_numpy(image.GetPointData().GetScalars())[:, :3].astype(np.int32)
    background = rgb[0]  # a corner: the view's background
    keep = np.abs(rgb - background).sum(axis=1) > 30
    return rgb[keep].astype(np.uint8)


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

    data = os.path.join(pmt.SOURCE_DIR, "..", "shared", "data", "horse")
    pmt.require_data(os.path.join(data, "horse_ref.obj"), os.path.join(data, "horse-01.obj"))
    pair_dir = os.path.join(out_dir, "gui-pair")
    os.makedirs(pair_dir, exist_ok=True)
    files = [pmt.write_vtp(pmt.read_obj(os.path.join(data, name + ".obj")),
                           os.path.join(pair_dir, name + ".vtp")) for name in ("horse_ref", "horse-01")]
    source = simple.XMLPolyDataReader(FileName=[files[0]])
    target = simple.XMLPolyDataReader(FileName=[files[1]])
    morph = simple.PointMorph(Input=source, Target=target)
    simple.SetActiveSource(morph)  # the properties panel is built for the active source
    view = simple.GetActiveViewOrCreate("RenderView")
    view.ViewSize = [800, 600]
    scene = simple.GetAnimationScene()
    scene.UpdateAnimationUsingDataTimeSteps()
    scene.AnimationTime = 0.0  # where Apply leaves a user
    display = simple.Show(morph, view)
    view.ResetCamera()
    steps = list(simple.GetTimeKeeper().TimestepValues)
    lines.append("time steps: %d, from %s to %s" % (len(steps), steps[0], steps[-1]))
    good = len(steps) == 101
    quarter = (0.25, 0.5, 0.75)
    for name in ("StretchingEnergy", "BendingEnergy", "LogStretchingEnergy", "LogBendingEnergy"):
        scene.AnimationTime = 0.0
        simple.ColorBy(display, ("POINTS", name))
        simple.Render(view)
        lut = simple.GetColorTransferFunction(name)
        path = morph.FieldData[name + "Range"]
        path = (path.GetRange(0)[0], path.GetRange(1)[0])
        held, rescaled, tops = [], [], []
        for t in (0.0,) + quarter:
            scene.AnimationTime = t
            simple.Render(view)
            held.append((lut.RGBPoints[0], lut.RGBPoints[-4]))
            tops.append(morph.PointData[name].GetRange()[1])
        for t in quarter:  # "Rescale to Data Range" at t
            scene.AnimationTime = t
            display.RescaleTransferFunctionToDataRange(False, True)
            rescaled.append((lut.RGBPoints[0], lut.RGBPoints[-4]))
        lut.RescaleTransferFunction(held[0][0], held[0][1])  # as it was for the screenshots
        span = path[1] - path[0]
        same = all(abs(h[0] - path[0]) <= 1e-12 * abs(span) + 1e-300 and
                   abs(h[1] - path[1]) <= 1e-12 * abs(span) + 1e-300 for h in held)
        fills = all(top > path[0] + 0.5 * span for top in tops[1:])
        contains = all(r[0] <= path[0] + 1e-12 * span and r[1] >= path[1] - 1e-12 * span
                       for r in rescaled)
        ok = span > 0 and same and fills and contains
        good = good and ok
        lines.append("%s: path range %s; held at t = 0, 0.25, 0.5, 0.75: %s; largest value at the "
                     "quarter times %s; rescaled to the data there %s: %s"
                     % (name, path, held, tops[1:], rescaled, "ok" if ok else "WRONG"))

    # Screenshots under the map set at t = 0, from the horse's side.
    scene.AnimationTime = 0.0
    simple.ColorBy(display, ("POINTS", "LogBendingEnergy"))
    lut = simple.GetColorTransferFunction("LogBendingEnergy")
    lut.RescaleTransferFunction(*path)  # ColorBy at another t grew the map above; as a fresh one
    display.SetScalarBarVisibility(view, True)
    view.CameraPosition, view.CameraFocalPoint, view.CameraViewUp = [1, 0, 0], [0, 0, 0], [0, 1, 0]
    view.ResetCamera()  # the horses stand along +y and face +z
    shots = []
    for t in quarter:
        scene.AnimationTime = t
        simple.Render(view)
        shot = os.path.join(out_dir, "gui-horse-LogBendingEnergy-t%.2f.png" % t)
        simple.SaveScreenshot(shot, view, ImageResolution=[800, 600])
        shots.append(horse_pixels(shot))
    for t, px in zip(quarter, shots):
        # Distinct colours (quantised to 16 levels a channel) and the share of the most common one.
        q = (px // 16).astype(np.int32)
        codes = q[:, 0] * 256 + q[:, 1] * 16 + q[:, 2]
        counts = np.bincount(codes)
        top_share = counts.max() / len(codes)
        distinct = int((counts > 0.001 * len(codes)).sum())
        ok = len(codes) > 5000 and distinct >= 20 and top_share < 0.5
        good = good and ok
        lines.append("screenshot at t = %.2f: %d horse pixels, %d colours, the commonest %.1f%%: %s"
                     % (t, len(codes), distinct, 100 * top_share, "ok" if ok else "WRONG"))
    # The frames differ under one map: the mean colour moves by more than 2 levels of 255 between
    # t = 0.25 and 0.75 (the silhouette moves too).
    moved = float(np.abs(shots[0].mean(axis=0) - shots[2].mean(axis=0)).max())
    good = good and moved > 2.0
    lines.append("mean colour change from t = 0.25 to 0.75: %.1f levels" % moved)

    # The default plot of the field data over time: the totals.
    plot = simple.PlotGlobalVariablesOverTime(Input=morph)
    chart = simple.CreateView("XYChartView")
    series = list(simple.Show(plot, chart).SeriesVisibility)
    expected = ["TotalBendingEnergy", "TotalResidualEnergy", "TotalStretchingEnergy"]
    good = good and sorted(series) == expected
    lines.append("Plot Global Variables Over Time draws: %s" % series)
    simple.Delete(plot)
    simple.SetActiveView(view)

    # The Physical Temporal Interpolator in the client: a strip series (0, 100, 120 degrees at
    # t = 0, 1, 2) from the Temporal menu's filter, played by the animation scene.
    series_pvd = pmt.write_series(os.path.join(out_dir, "gui-series"), [
        (0.0, pmt.bent_strip(0.0)), (1.0, pmt.bent_strip(100.0)), (2.0, pmt.bent_strip(120.0))])
    keys = simple.PVDReader(FileName=series_pvd)
    series = simple.PhysicalTemporalInterpolator(Input=keys, ResampleFactor=4)
    series_view = simple.CreateView("RenderView")
    simple.Show(series, series_view)
    simple.SetActiveView(series_view)
    scene.UpdateAnimationUsingDataTimeSteps()
    scene.PlayMode = "Snap To TimeSteps"
    scene.Play()
    played = list(simple.GetTimeKeeper().TimestepValues)
    series.UpdatePipeline(1.0)
    at_key = numpy_support.vtk_to_numpy(servermanager.Fetch(series).GetPoints().GetData())
    key_error = float(np.abs(at_key - pmt.bent_strip(100.0)).max())
    series_ok = 9 <= len(played) and scene.AnimationTime == played[-1] and key_error < 1e-12
    good = good and series_ok
    lines.append("Physical Temporal Interpolator played %d time steps to t = %s; at t = 1 it is the keyframe "
                 "to %.1e: %s" % (len(played), scene.AnimationTime, key_error, "ok" if series_ok else "WRONG"))
    simple.Delete(series_view)
    simple.SetActiveView(view)
    scene.UpdateAnimationUsingDataTimeSteps()

    normals = []
    for t in (0.0, 0.5, 1.0):
        scene.AnimationTime = t
        frame = servermanager.Fetch(morph)
        n = frame.GetPointData().GetNormals()
        if n is not None and n.GetNumberOfTuples() == 8431 and n.GetNumberOfComponents() == 3:
            normals.append(float(np.abs(np.linalg.norm(numpy_support.vtk_to_numpy(n), axis=1) - 1).max()))
        else:
            normals.append(None)
    # Unit vectors in double precision: | |n| - 1 | is round-off (bound 1e-12).
    good = good and all(v is not None and v < 1e-12 for v in normals)
    lines.append("normals: largest | |n| - 1 | at t = 0, 0.5, 1: %s" % normals)
    lines.append("RESULT " + ("PASS" if good else "FAIL"))
except SystemExit as stop:  # require_data's skip or CI failure
    lines.append("data missing (exit %s)" % stop.code)
    lines.append("RESULT FAIL")
except Exception:  # noqa: BLE001 - report anything
    lines.append(traceback.format_exc())
    lines.append("RESULT FAIL")
with open(out, "w") as f:
    f.write("\n".join(lines) + "\n")
print("\n".join(lines))
if os.environ.get("POINTMORPH_GUI_QUIT"):
    # run with `paraview --dr --script=...`, which has no way to quit: leave the process directly
    os._exit(0)
