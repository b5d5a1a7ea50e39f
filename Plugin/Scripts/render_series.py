"""Render a keyframe series: the SMPL man (Data/human_man.obj) raising his left arm through key poses
made by code (pointmorph_poses.raise_left_arm: 0, 50, 100 and 150 degrees at t = 0, 1, 2, 3), played by
ParaView's Temporal Interpolator (left: straight lines between keyframes) and by Point Morph's Physical
Temporal Interpolator (right: the thin-shell path, velocity continuous at the keyframes).

    pvbatch --force-offscreen-rendering Plugin/Scripts/render_series.py OUT [--plugin PointMorph.so]
            [--keys 0,50,100,150] [--resample 4]

Writes into OUT:
  keys/                      the keyframes (.vtp) and their series (series.pvd), as a user's file series
  series_NNN.png             one frame per output time step (the two panels side by side)
  series_contact_sheet.png   the frames at the keyframes and half way between them
  series_arm.txt             per time step: the hand's distance from the shoulder over the source's
                             (1 = the arm's length kept) and its angle, for both interpolators
and prints the time of set-up plus all frames.
"""
import argparse
import math
import os
import sys
import time

HERE = os.path.dirname(os.path.abspath(__file__))
SOURCE_DIR = os.path.dirname(os.path.dirname(HERE))
sys.path.insert(0, HERE)

import numpy as np  # noqa: E402
from paraview import servermanager, simple  # noqa: E402
from vtkmodules.util import numpy_support  # noqa: E402
from vtkmodules.vtkIOGeometry import vtkOBJReader  # noqa: E402
from vtkmodules.vtkIOXML import vtkXMLPolyDataWriter  # noqa: E402

import pointmorph_poses  # noqa: E402
import render_morph  # noqa: E402  (its plugin loader and contact sheet)


def parse(argv):
    p = argparse.ArgumentParser(description=__doc__, formatter_class=argparse.RawDescriptionHelpFormatter)
    p.add_argument("output")
    p.add_argument("--plugin")
    p.add_argument("--keys", default="0,50,100,150", help="arm angles (degrees) of the keyframes")
    p.add_argument("--resample", type=int, default=4, help="output steps per keyframe interval")
    p.add_argument("--size", type=int, nargs=2, default=(480, 560))
    return p.parse_args(argv)


def write_series(directory, degrees):
    """The man posed at each angle, one .vtp a keyframe at t = 0, 1, 2, ..., and series.pvd."""
    os.makedirs(directory, exist_ok=True)
    reader = vtkOBJReader()
    reader.SetFileName(os.path.join(SOURCE_DIR, "Data", "human_man.obj"))
    reader.Update()
    man = reader.GetOutput()
    entries = []
    for k, d in enumerate(degrees):
        posed = pointmorph_poses.posed_polydata(man, d)
        path = os.path.join(directory, "key%02d.vtp" % k)
        writer = vtkXMLPolyDataWriter()
        writer.SetFileName(path)
        writer.SetInputData(posed)
        writer.Write()
        entries.append('<DataSet timestep="%d" file="%s"/>' % (k, os.path.basename(path)))
    pvd = os.path.join(directory, "series.pvd")
    with open(pvd, "w") as f:
        f.write('<VTKFile type="Collection" version="0.1"><Collection>%s</Collection></VTKFile>\n'
                % "".join(entries))
    return pvd


def points(proxy, t):
    proxy.UpdatePipeline(t)
    return numpy_support.vtk_to_numpy(servermanager.Fetch(proxy).GetPoints().GetData()).astype(float)


def arm(xyz, hand, reference):
    """The hand's distance from the shoulder pivot over the source's, and its angle (degrees, 0 along
    +x, up positive) about the pivot in the x-y plane."""
    d = xyz[hand] - np.asarray(pointmorph_poses.SHOULDER)
    d0 = reference[hand] - np.asarray(pointmorph_poses.SHOULDER)
    return float(np.linalg.norm(d) / np.linalg.norm(d0)), math.degrees(math.atan2(d[1], d[0]))


def main(argv):
    args = parse(argv)
    render_morph.load_plugin(args.plugin)
    os.makedirs(args.output, exist_ok=True)
    degrees = [float(v) for v in args.keys.split(",")]
    series = simple.PVDReader(FileName=write_series(os.path.join(args.output, "keys"), degrees))
    linear = simple.TemporalInterpolator(Input=series, ResampleFactor=args.resample)
    physical = simple.PhysicalTemporalInterpolator(Input=series, ResampleFactor=args.resample)
    start = time.time()
    physical.UpdatePipelineInformation()
    steps = list(physical.TimestepValues)
    source = points(series, 0.0)
    hand = int(source[:, 0].argmax())
    rows, frames = [], []
    views = []
    for proxy, title in ((linear, "Temporal Interpolator"), (physical, "Physical Temporal Interpolator")):
        view = simple.CreateRenderView()
        view.ViewSize = list(args.size)
        view.OrientationAxesVisibility = 0
        try:
            view.UseColorPaletteForBackground = 0
        except AttributeError:
            pass
        view.Background = [1, 1, 1]
        # Both lit by the frame mesh's own smooth normals, as the main job's panels are.
        display = simple.Show(simple.GenerateSurfaceNormals(Input=proxy, Splitting=0), view)
        display.AmbientColor = display.DiffuseColor = [0.55, 0.65, 0.8] if proxy is linear else [0.85, 0.6, 0.45]
        render_morph.caption(view, title, "Upper Center", 16)
        simple.Render(view)  # the first render resets the camera: set it after
        view.CameraPosition, view.CameraFocalPoint, view.CameraViewUp = [0, 1.05, 5.0], [0, 1.05, 0], [0, 1, 0]
        view.CameraParallelProjection = 1
        view.CameraParallelScale = 1.2
        views.append(view)
    for i, t in enumerate(steps):
        lengths = []
        for proxy in (linear, physical):
            lengths.append(arm(points(proxy, t), hand, source))
        rows.append((t,) + lengths[0] + lengths[1])
        for view in views:
            view.ViewTime = t
        path = os.path.join(args.output, "series_%03d.png" % i)
        images = []
        for k, view in enumerate(views):
            images.append(path + ".%d.png" % k)
            simple.SaveScreenshot(images[-1], view, ImageResolution=list(args.size))
        from PIL import Image

        panels = [Image.open(p) for p in images]
        both = Image.new("RGB", (sum(p.width for p in panels), max(p.height for p in panels)), "white")
        x = 0
        for p in panels:
            both.paste(p, (x, 0))
            x += p.width
        both.save(path)
        for p in images:
            os.remove(p)
        if abs(t * 2 - round(t * 2)) < 1e-9:  # keyframes and half way between them
            frames.append(path)
    elapsed = time.time() - start
    render_morph.write_contact_sheet(frames, os.path.join(args.output, "series_contact_sheet.png"),
                                     columns=min(4, len(frames)))
    with open(os.path.join(args.output, "series_arm.txt"), "w") as f:
        f.write("# t  linear: length angle  physical: length angle (length over the source's, degrees)\n")
        for r in rows:
            f.write("%.3f  %.4f %7.2f  %.4f %7.2f\n" % r)
    shortest = (min(r[1] for r in rows), min(r[3] for r in rows))
    print("render_series.py: %d keyframes (%s degrees), %d frames; shortest arm %.3f (linear), %.3f (physical); "
          "%.1f s with rendering" % (len(degrees), args.keys, len(steps), shortest[0], shortest[1], elapsed))
    for view in views:
        simple.Delete(view)


if __name__ == "__main__":
    main([a for a in sys.argv[1:]])
