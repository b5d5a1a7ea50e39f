"""Plugin/Scripts/render_morph.py, the main job's script, under pvbatch: for the SMPL man raising
his arm (the main job's model) it writes the frames, the GIF, the contact sheet and the plot of the
totals; the linear blend shortens the arm to cos(45 deg) of its length at t = 0.5 while the physical
morph keeps it; the physical panel's colours show structure (the low end and colours far from
it, and at least 4 of the range's 6 decades each hold 1% of the points) at t = 0.25, 0.5 and 0.75,
and one colour at t = 0. For the generated bar (linear colours) the colour range is the path's
[0, 99th percentile]; the pose itself folds no triangle.

    pvbatch TestRenderScript.py [arm] [bar]
"""
import importlib.util
import math
import os
import sys
import tempfile

import numpy as np
from vtkmodules.util import numpy_support
from vtkmodules.vtkIOImage import vtkPNGReader

import pointmorph_testing as pmt

spec = importlib.util.spec_from_file_location(
    "render_morph", os.path.join(pmt.SCRIPTS_DIR, "render_morph.py"))
render_morph = importlib.util.module_from_spec(spec)
spec.loader.exec_module(render_morph)
from paraview import simple  # noqa: E402

ok = pmt.Checker()
base = os.environ.get("POINTMORPH_TEST_OUTPUT", tempfile.gettempdir())
models = [m for m in sys.argv[1:] if not m.endswith(".so")] or ["arm", "bar"]


def read_png(path):
    reader = vtkPNGReader()
    reader.SetFileName(path)
    reader.Update()
    image = reader.GetOutput()
    w, h, _ = image.GetDimensions()
    pixels = numpy_support.vtk_to_numpy(image.GetPointData().GetScalars())
    return pixels.reshape(h, w, -1)[:, :, :3].astype(np.float64) / 255.0


def colour_spread(path, lut):
    """For the right-hand panel without its colour legend (the right 20%): the fractions of its
    pixels whose colour is the colour map's low end, and of those far from it. Compared by
    chromaticity (the colour's direction in RGB), so that the shading of one colour counts as one
    colour; saturated pixels only (not the white background)."""
    pixels = read_png(path)
    w = pixels.shape[1] // 2
    right = pixels[:, w:w + int(0.8 * w), :].reshape(-1, 3)
    saturated = right.max(axis=1) - right.min(axis=1) > 0.15
    low = np.array(lut.RGBPoints).reshape(-1, 4)[0, 1:]
    direction = right / np.maximum(np.linalg.norm(right, axis=1, keepdims=True), 1e-9)
    cosine = direction @ (low / np.linalg.norm(low))
    return float(np.mean(saturated & (cosine > 0.995))), float(np.mean(saturated & (cosine < 0.9)))


for model in models:
    out = os.path.join(base, "render-morph-" + model)
    if model == "arm":
        pmt.require_data(os.path.join(pmt.DATA_DIR, "human_man.obj"))
        argv = [out, "--model", "arm", "--frames", "9", "--size", "280", "300"]
    else:
        argv = [out, "--model", "bar", "--frames", "5", "--size", "280", "240", "--linear-colours",
                "--energy", "Bending", "--no-extras"]
    code = render_morph.main(argv + ["--plugin", pmt.plugin_path()])
    ok.check(code == 0, "%s: render_morph.py returns 0" % model)
    colour = ("LogStretchingEnergy" if model == "arm" else "BendingEnergy")
    lut = simple.GetColorTransferFunction(colour)
    lo, hi = lut.RGBPoints[0], lut.RGBPoints[-4]
    print("%s: colour range [%.3g, %.3g]" % (model, lo, hi))
    frames = 9 if model == "arm" else 5
    names = ["frame_%04d.png" % i for i in range(frames)] + ["compare_t0.5.png"]
    if model == "arm":
        names += ["morph.gif", "contact_sheet.png", "energy_totals.png", "human_man_arm_raised.vtp"]
    for name in names:
        path = os.path.join(out, name)
        ok.check(os.path.exists(path) and os.path.getsize(path) > 1000, "%s: wrote %s" % (model, name))
    if model == "bar":
        # the bar's interior bending density at t = 1 is 4.79e-7; the 99th percentile is 4.80e-7
        ok.check(lo == 0.0 and 4.5e-7 < hi < 5.5e-7, "bar: colour range [0, 4.8e-7] from the path")
        continue

    # Six decades: the log floor is 1e-6 of the path's top.
    ok.check(abs(hi - lo - 6.0) < 1e-9, "arm: log colour range spans six decades")
    # The contact sheet is a 3 x 3 grid of the frames at half size.
    sheet = read_png(os.path.join(out, "contact_sheet.png"))
    frame = read_png(os.path.join(out, "frame_0000.png"))
    ok.check(sheet.shape[:2] == (3 * frame.shape[0] // 2, 3 * frame.shape[1] // 2),
             "arm: contact sheet %s is 3 x 3 frames %s at half size" % (sheet.shape[:2], frame.shape[:2]))
    # Structure, not one colour: at the quarter times (frames 2, 4, 6 of 9) the physical panel shows
    # the map's low end (the still body) and colours far from it (the shoulder and the arm); at
    # t = 0, where every energy is 0, only the low end. Measured at 280 x 300 a panel: low end
    # 0.075 - 0.083 of the pixels at every t; far from it 0.0000 at t = 0, 0.009 / 0.011 / 0.013 at
    # t = 0.25 / 0.5 / 0.75 (the body covers about 0.125).
    for i, t in ((0, 0.0), (2, 0.25), (4, 0.5), (6, 0.75)):
        low, far = colour_spread(os.path.join(out, "frame_%04d.png" % i), lut)
        print("arm: t = %.2f: %.4f of the panel at the low colour, %.4f far from it" % (t, low, far))
        if t == 0.0:
            ok.check(low > 0.02 and far < 0.001, "arm: t = 0: one colour (every energy is 0)")
        else:
            ok.check(low > 0.02 and far > 0.003, "arm: t = %.2f: the colours show structure" % t)

    # Arm length: the hand's distance from the shoulder pivot, relative to the source's. The blend
    # of a rigid rotation by 90 degrees shortens it to cos(45 deg) in the plane of the rotation; the
    # hand's offset along z (0.037, kept by the rotation) lifts that to 0.7083.
    src_file, tgt_file = pmt.arm_pair_files(os.path.join(out, "pair"))
    src = simple.XMLPolyDataReader(FileName=[src_file])
    tgt = simple.XMLPolyDataReader(FileName=[tgt_file])
    source = pmt.points_of(pmt.fetch(src, 0.0))
    hand = int(source[:, 0].argmax())
    pivot = np.array(render_morph.pointmorph_poses.SHOULDER)
    rest = source[hand] - pivot
    in_plane = math.hypot(rest[0], rest[1])
    expected = math.sqrt((in_plane * math.cos(math.radians(45))) ** 2 + rest[2] ** 2) / np.linalg.norm(rest)
    # The same on the data: the log energy of the physical morph spreads over the path's six
    # decades. Measured fractions of the points per decade, low to high (the lowest holds the still
    # body, at the floor): t = 0.25: 0.74 0.18 0.013 0.019 0.028 0.020; t = 0.5: 0.88 0.037 0.012
    # 0.011 0.025 0.037; t = 0.75: 0.90 0.015 0.012 0.010 0.020 0.046.
    physical = simple.PointMorph(Input=src, Target=tgt)
    for t in (0.25, 0.5, 0.75):
        values = pmt.point_array(pmt.fetch(physical, t), "LogStretchingEnergy")
        counts, _ = np.histogram(np.clip(values, lo, hi), bins=6, range=(lo, hi))
        share = counts / float(len(values))
        print("arm: t = %.2f: LogStretchingEnergy per decade of the path's range: %s"
              % (t, " ".join("%.3f" % f for f in share)))
        ok.check((share > 0.01).sum() >= 4,
                 "arm: t = %.2f: at least 4 of the 6 decades hold 1%% of the points" % t)
    simple.Delete(physical)

    # The pose is plausible: no triangle folds or shrinks much (measured area ratios 0.71 .. 2.06,
    # edge ratios 0.71 .. 1.94), the hand turns by the full angle, the feet stay.
    posed = pmt.points_of(pmt.fetch(tgt, 0.0))
    cells = numpy_support.vtk_to_numpy(pmt.fetch(src, 0.0).GetPolys().GetConnectivityArray()).reshape(-1, 3)

    def areas(xyz):
        return np.linalg.norm(np.cross(xyz[cells[:, 1]] - xyz[cells[:, 0]],
                                       xyz[cells[:, 2]] - xyz[cells[:, 0]]), axis=1)

    ratio = areas(posed) / areas(source)
    print("arm: pose: triangle area ratios %.3f .. %.3f" % (ratio.min(), ratio.max()))
    ok.check(0.5 < ratio.min() and ratio.max() < 3.0, "arm: pose: no triangle folds (area ratio > 0.5)")
    turned = math.degrees(math.atan2(posed[hand, 1] - pivot[1], posed[hand, 0] - pivot[0])
                          - math.atan2(rest[1], rest[0]))
    foot = int(source[:, 1].argmin())
    print("arm: pose: hand turned by %.6f degrees, foot moved %.2e" % (turned, np.linalg.norm(posed[foot] - source[foot])))
    # (the foot's weight is 0: it is rotated by 0 about the pivot, which moves it by round-off)
    ok.check(abs(turned - 90.0) < 1e-9 and np.linalg.norm(posed[foot] - source[foot]) < 1e-12,
             "arm: pose: the hand turns by 90 degrees, the foot stays")

    for method in ("Linear", "Physical"):
        morph = simple.PointMorph(Input=src, Target=tgt, Method=method)
        lengths = [np.linalg.norm(pmt.points_of(pmt.fetch(morph, t))[hand] - pivot) / np.linalg.norm(rest)
                   for t in (0.25, 0.5, 0.75)]
        print("arm: %s: arm length at t = 0.25, 0.5, 0.75: %s" % (method, ["%.4f" % v for v in lengths]))
        if method == "Linear":
            # exact: the blend is arithmetic on the two poses (round-off floor)
            ok.check(abs(lengths[1] - expected) < 1e-9,
                     "arm: the blend shortens the arm to %.4f at t = 0.5 (%.4f)" % (expected, lengths[1]))
        else:
            # measured 0.993 / 0.991 / 0.993: within 1.5% of the length at every quarter time
            ok.check(min(lengths) > 0.985 and max(lengths) < 1.015,
                     "arm: the physical morph keeps the arm's length within 1.5%")
        simple.Delete(morph)
ok.exit()
