"""Render a PointMorph morph beside the linear blend: frames, an animation, a contact sheet and a
plot of the energy totals against t (pvbatch).

    pvbatch render_morph.py [output-folder] [--model arm|bar|human] [--frames N]
                            [--energy Stretching|Bending] [--linear-colours] [--movie] [--no-extras]
                            [--plugin PointMorph.so]

Writes into the output folder (default ./morph-frames):
  frame_0000.png ... frame_<N-1>.png  the linear blend (left, grey) and the physical morph (right,
                                      coloured by the log10 energy density on the path's range from
                                      field data: the same colours mean the same in every frame),
                                      t = i / (N - 1), fixed camera;
  morph.gif                           the frames as an animation (forward, then back);
  morph.ogv                           with --movie: the same as a Theora movie (ParaView's
                                      SaveAnimation; Debian's ParaView has the Ogg Theora and FFMPEG
                                      writers);
  contact_sheet.png                   a 3 x 3 grid of the frames at t = 0, 0.125, ..., 1;
  energy_totals.png                   TotalStretchingEnergy and TotalBendingEnergy against t (Plot
                                      Global Variables Over Time, log axis);
  compare_t0.5.png                    the frame at t = 0.5.

Models: "arm" (default) is the SMPL man (Data/human_man.obj, CC BY 4.0, see Data/ATTRIBUTION.md)
raising his left arm by 90 degrees, the target posed by code (pointmorph_poses.py next to this
script; written to the output folder as human_man_arm_raised.vtp): the blend shortens the arm to
0.71 of its length at t = 0.5, the shell keeps it. "bar" is a flat bar 40 x 8 bent into a half
cylinder; "human" the SMPL man into the SMPL woman. --source/--target morph any two files with
corresponding points instead.

Only paraview.simple is used for the rendering (no window-system calls), so the script runs
unchanged on GLX (under xvfb-run ... pvbatch --force-offscreen-rendering), OSMesa and EGL builds of
ParaView. The plugin is taken from --plugin, else $POINTMORPH_PLUGIN, else a build next to the
sources (the path CMake wrote into build*/PointMorphPlugin.path), else it must already be loaded
(PV_PLUGIN_PATH).
"""
import argparse
import builtins
import glob
import math
import os
import shutil
import sys
import time

from paraview import servermanager, simple

# builtins.min/max/sum: ParaView's Programmable Source runs its script in __main__ (this
# script under pvbatch) after importing numpy_interface's min/max/sum there.
SCRIPT_DIR = os.path.dirname(os.path.abspath(__file__))
SOURCE_DIR = os.path.abspath(os.path.join(SCRIPT_DIR, "..", ".."))
if SCRIPT_DIR not in sys.path:
    sys.path.insert(0, SCRIPT_DIR)
import pointmorph_poses  # noqa: E402  (next to this script)

BAR_SCRIPT = """
import math
from vtkmodules.vtkCommonCore import vtkPoints
from vtkmodules.vtkCommonDataModel import vtkCellArray
nu, nv, length, width, bent = {nu}, {nv}, 1.0, 0.2, {bent}
radius = length / math.pi
points = vtkPoints()
points.SetDataTypeToDouble()
for j in range(nv):
    for i in range(nu):
        u = length * i / (nu - 1)
        v = width * j / (nv - 1)
        if bent:
            points.InsertNextPoint(length / 2 - radius * math.cos(u / radius), v,
                                   radius * math.sin(u / radius))
        else:
            points.InsertNextPoint(u, v, 0.0)
cells = vtkCellArray()
for j in range(nv - 1):
    for i in range(nu - 1):
        a = j * nu + i
        cells.InsertNextCell(3, (a, a + 1, a + nu + 1))
        cells.InsertNextCell(3, (a, a + nu + 1, a + nu))
output = self.GetPolyDataOutput()
output.SetPoints(points)
output.SetPolys(cells)
"""

GREY = [0.72, 0.72, 0.76]
INK = [0.1, 0.1, 0.1]
SHEET_TIMES = [k / 8.0 for k in range(9)]  # the contact sheet's frames


def parse_arguments(argv):
    parser = argparse.ArgumentParser(description=__doc__.splitlines()[0])
    parser.add_argument("output", nargs="?", default="morph-frames",
                        help="output folder (default ./morph-frames)")
    parser.add_argument("--model", choices=("arm", "bar", "human"), default="arm")
    parser.add_argument("--source", help="source file (any reader ParaView has)")
    parser.add_argument("--target", help="target file with corresponding points")
    parser.add_argument("--frames", type=int, default=25,
                        help="number of frames (default 25: t = 0, 1/24, ..., 1; with 8 | N - 1 the "
                             "contact sheet's times are frames)")
    parser.add_argument("--energy", choices=("Stretching", "Bending"), default="Stretching",
                        help="the energy density to colour by (default Stretching)")
    parser.add_argument("--linear-colours", action="store_true",
                        help="colour by the energy on the path's range [min, 99th percentile] instead "
                             "of log10 of it on the path's log range (six decades)")
    parser.add_argument("--size", type=int, nargs=2, default=(560, 600), metavar=("W", "H"),
                        help="size of one of the two panels (default 560 600)")
    parser.add_argument("--method", default="Physical", choices=("Physical", "Linear"),
                        help="method of the right-hand panel (default Physical; Linear only to show "
                             "that the image test can fail)")
    parser.add_argument("--no-captions", action="store_true",
                        help="no titles, times, arm lengths or colour legend (the image test: fonts differ between "
                             "machines, and a caption alone would tell two times apart)")
    parser.add_argument("--movie", action="store_true",
                        help="also write morph.ogv with SaveAnimation (renders every frame again)")
    parser.add_argument("--no-extras", action="store_true",
                        help="frames and compare_t0.5.png only: no GIF, movie, contact sheet or plot")
    parser.add_argument("--plugin", help="path of PointMorph.so")
    return parser.parse_args(argv)


def load_plugin(path):
    if hasattr(simple, "PointMorph"):  # loaded already (a second main() in one process)
        return
    candidates = [path, os.environ.get("POINTMORPH_PLUGIN")]
    # A build next to the sources: CMake writes the plugin's path into PointMorphPlugin.path there.
    for found in sorted(glob.glob(os.path.join(SOURCE_DIR, "build*", "PointMorphPlugin.path"))):
        with open(found) as f:
            candidates.append(f.read().strip())
    for candidate in candidates:
        if candidate and os.path.exists(candidate):
            simple.LoadPlugin(candidate, ns=vars(simple))
            break
    if not hasattr(simple, "PointMorph"):
        sys.exit("render_morph.py: the PointMorph plugin is not loaded; pass --plugin "
                 "/path/PointMorph.so or set PV_PLUGIN_PATH")


def arm_pair(output):
    """The SMPL man and the same man with his left arm raised by code; the posed copy is written to
    the output folder (a file, so that the pair also works in a client-server session)."""
    from vtkmodules.vtkIOXML import vtkXMLPolyDataWriter

    source = simple.OpenDataFile(os.path.join(SOURCE_DIR, "Data", "human_man.obj"))
    posed = pointmorph_poses.posed_polydata(servermanager.Fetch(source))
    path = os.path.join(os.path.abspath(output), "human_man_arm_raised.vtp")
    writer = vtkXMLPolyDataWriter()
    writer.SetFileName(path)
    writer.SetInputData(posed)
    writer.SetDataModeToBinary()
    if not writer.Write():
        sys.exit("render_morph.py: could not write " + path)
    return source, simple.XMLPolyDataReader(FileName=[path])


def make_inputs(args):
    """Source and target proxies, and the camera direction and view-up that suit the model."""
    if args.source or args.target:
        if not (args.source and args.target):
            sys.exit("render_morph.py: give both --source and --target")
        return (simple.OpenDataFile(args.source), simple.OpenDataFile(args.target),
                (0.0, 0.0, 1.0), (0.0, 1.0, 0.0))
    if args.model == "arm":
        source, target = arm_pair(args.output)
        return source, target, (0.0, 0.0, 1.0), (0.0, 1.0, 0.0)
    if args.model == "human":
        data = os.path.join(SOURCE_DIR, "Data")
        source = simple.OpenDataFile(os.path.join(data, "human_man.obj"))
        target = simple.OpenDataFile(os.path.join(data, "human_woman.obj"))
        return source, target, (0.0, 0.0, 1.0), (0.0, 1.0, 0.0)
    source = simple.ProgrammableSource(OutputDataSetType="vtkPolyData",
                                       Script=BAR_SCRIPT.format(nu=40, nv=8, bent=False))
    target = simple.ProgrammableSource(OutputDataSetType="vtkPolyData",
                                       Script=BAR_SCRIPT.format(nu=40, nv=8, bent=True))
    return source, target, (0.35, -1.0, 0.45), (0.0, 0.0, 1.0)


def union_bounds(proxies, times):
    lo, hi = [math.inf] * 3, [-math.inf] * 3
    for proxy in proxies:
        for t in times:
            proxy.UpdatePipeline(t)
            b = proxy.GetDataInformation().GetBounds()
            for k in range(3):
                lo[k], hi[k] = builtins.min(lo[k], b[2 * k]), builtins.max(hi[k], b[2 * k + 1])
    return lo, hi


def new_view(size):
    view = simple.CreateView("RenderView")
    view.ViewSize = list(size)
    view.OrientationAxesVisibility = 0
    if hasattr(view, "UseColorPaletteForBackground"):
        view.UseColorPaletteForBackground = 0
    view.Background = [1.0, 1.0, 1.0]
    return view


def place_camera(view, bounds, direction, up, aspect):
    """A fixed camera that sees the whole bounding box from the given direction: the box's corners
    projected on the screen's axes fit the view angle, with a small margin."""
    lo, hi = bounds
    centre = [(a + b) / 2 for a, b in zip(lo, hi)]

    def unit(v):
        n = math.sqrt(builtins.sum(c * c for c in v))
        return [c / n for c in v]

    def cross(a, b):
        return [a[1] * b[2] - a[2] * b[1], a[2] * b[0] - a[0] * b[2], a[0] * b[1] - a[1] * b[0]]

    def dot(a, b):
        return builtins.sum(x * y for x, y in zip(a, b))

    back = unit(direction)
    right = unit(cross(up, back))
    screen_up = cross(back, right)
    corners = [[(lo, hi)[(i >> k) & 1][k] - centre[k] for k in range(3)] for i in range(8)]
    half_w = builtins.max(abs(dot(c, right)) for c in corners)
    half_h = builtins.max(abs(dot(c, screen_up)) for c in corners)
    half_d = builtins.max(abs(dot(c, back)) for c in corners)
    angle = 30.0
    tan = math.tan(math.radians(angle / 2))
    distance = half_d + 1.08 * builtins.max(half_h, half_w / aspect) / tan
    view.CameraFocalPoint = centre
    view.CameraPosition = [c + distance * d for c, d in zip(centre, back)]
    view.CameraViewUp = list(screen_up)
    view.CameraViewAngle = angle
    view.CameraParallelProjection = 0


def caption(view, text, location="Upper Center", size=18):
    source = simple.Text(Text=text)
    display = simple.Show(source, view)
    display.Color = INK
    display.FontSize = size
    display.WindowLocation = location
    return source


class Scene:
    """The two panels (linear blend, physical morph) in one layout, with a fixed camera and colour
    map, and the captions that say t and, for the arm, how long the arm is."""

    def __init__(self, args):
        self.args = args
        source, target, direction, up = make_inputs(args)
        self.source, self.target = source, target
        steps = builtins.max(args.frames, 101)  # quarter times on the toolbar (the filter's default)
        self.morph = simple.PointMorph(Input=source, Target=target, Method=args.method,
                                       NumberOfFrames=steps)
        self.linear = simple.PointMorph(Input=source, Target=target, Method="Linear",
                                        NumberOfFrames=steps)
        # Both panels are lit by the mesh's own smooth normals (no splitting: the points stay the
        # source's), so they are lit alike: the blend has no normals, and the filter's Normals (the
        # shell's MLS normals) are off by more than 60 degrees at 9% of the SMPL man's points, on
        # the fingers, toes and between the legs, where a node neighbourhood spans both sides of a
        # thin part (dark blotches in the render).
        self.linear_shaded = simple.GenerateSurfaceNormals(Input=self.linear, Splitting=0)
        self.morph_shaded = simple.GenerateSurfaceNormals(Input=self.morph, Splitting=0)
        self.times = [i / (args.frames - 1) for i in range(args.frames)]
        start = time.time()
        self.morph.UpdatePipeline(0.5)  # the continuation runs here, once
        print("render_morph.py: the morph's path took %.1f s" % (time.time() - start))
        self.bounds = union_bounds([self.morph, self.linear],
                                   sorted(set([0.0, 0.25, 0.5, 0.75, 1.0] + self.times[::4])))
        self.colour = ("" if args.linear_colours else "Log") + args.energy + "Energy"
        self.colour_range = self.path_range()
        self.arm_points = None
        if args.model == "arm" and not args.source and not args.no_captions:
            self.arm_points = self.arm_probe()

        panel = list(args.size)
        aspect = panel[0] / float(panel[1])
        self.views = [new_view(panel), new_view(panel)]
        left = simple.Show(self.linear_shaded, self.views[0])
        left.ColorArrayName = ["POINTS", ""]
        left.AmbientColor = left.DiffuseColor = GREY
        right = simple.Show(self.morph_shaded, self.views[1])
        if self.morph.PointData.GetArray(self.colour) is not None:
            simple.ColorBy(right, ("POINTS", self.colour))
            self.lut = simple.GetColorTransferFunction(self.colour)
            # ParaView's default map: its low end is a mid blue, so the shading of the body, where
            # the energy is at the floor, still shows (Inferno's black hid it)
            self.lut.ApplyPreset("Cool to Warm", True)
            right.SetScalarBarVisibility(self.views[1], not args.no_captions)
            bar = simple.GetScalarBar(self.lut, self.views[1])
            bar.Title = ("" if args.linear_colours else "log10 ") + args.energy.lower() + " energy"
            bar.ComponentTitle = ""
            bar.TitleColor = bar.LabelColor = INK
            bar.TitleFontSize = bar.LabelFontSize = 14
            bar.WindowLocation = "Any Location"
            bar.Orientation = "Vertical"
            bar.Position = [0.84, 0.1]
            bar.ScalarBarLength = 0.4
            bar.RangeLabelFormat = "%-#.1f"
            bar.LabelFormat = "%-#.0f"
            bar.Visibility = 0 if args.no_captions else 1
            self.pin_colours()
        else:  # Linear on the right (the image test's wrong image)
            self.lut = None
            right.ColorArrayName = ["POINTS", ""]
            right.AmbientColor = right.DiffuseColor = GREY
        titles = ("Linear blend", "PointMorph (thin shell)" if args.method == "Physical"
                  else "Linear blend")
        self.captions = []
        for view, title in zip(self.views, titles):
            place_camera(view, self.bounds, direction, up, aspect)
            if not args.no_captions:
                caption(view, title, "Upper Center", 20)
                self.captions.append(caption(view, "", "Lower Center", 16))
        self.layout = simple.CreateLayout("morph")
        self.layout.SplitHorizontal(0, 0.5)
        simple.AssignViewToLayout(view=self.views[0], layout=self.layout, hint=1)
        simple.AssignViewToLayout(view=self.views[1], layout=self.layout, hint=2)
        self.size = [2 * panel[0], panel[1]]
        self.layout.SetSize(*self.size)

    def path_range(self):
        """The colour range of the whole path from field data (the same at every t, known at t = 0
        where every energy is 0), or [0, 1] if there is none (Method Linear)."""
        self.morph.UpdatePipeline(0.0)
        found = self.morph.FieldData[self.colour + "Range"]
        if found is None:
            return 0.0, 1.0
        bottom, top = found.GetRange(0)[0], found.GetRange(1)[0]
        return (bottom, top) if top > bottom else (0.0, 1.0)

    def pin_colours(self):
        # showing the morph in a new view may rescale the colour map: hold the path's range
        self.lut.AutomaticRescaleRangeMode = "Never"
        self.lut.RescaleTransferFunction(*self.colour_range)
        simple.GetOpacityTransferFunction(self.colour).RescaleTransferFunction(*self.colour_range)

    def arm_probe(self):
        """The shoulder pivot and the hand's point (the source's farthest point along +x)."""
        from vtkmodules.util import numpy_support

        xyz = numpy_support.vtk_to_numpy(servermanager.Fetch(self.source).GetPoints().GetData())
        return int(xyz[:, 0].argmax()), xyz

    def arm_length(self, proxy, t):
        """Distance of the hand from the shoulder pivot relative to the source's (1 = kept)."""
        from vtkmodules.util import numpy_support

        hand, xyz = self.arm_points
        proxy.UpdatePipeline(t)
        moved = numpy_support.vtk_to_numpy(servermanager.Fetch(proxy).GetPoints().GetData())
        pivot = pointmorph_poses.SHOULDER

        def length(p):
            return math.sqrt(builtins.sum((p[k] - pivot[k]) ** 2 for k in range(3)))

        return length(moved[hand]) / length(xyz[hand])

    def show(self, t):
        """Set every view to time t and write the captions."""
        simple.GetAnimationScene().AnimationTime = t
        for view in self.views:
            view.ViewTime = t
        for proxy, text in zip((self.linear, self.morph), self.captions):
            words = "t = %.3f" % t
            if self.arm_points is not None:
                words += ", arm length %.2f of the source's" % self.arm_length(proxy, t)
            text.Text = words
        if self.lut is not None:
            self.pin_colours()

    def save(self, t, path, size=None):
        self.show(t)
        size = size or self.size
        simple.SaveScreenshot(path, self.layout, SaveAllViews=1, ImageResolution=list(size))
        return path

    def close(self):
        for view in self.views:
            simple.Delete(view)  # pvbatch crashes at exit with live views


def write_gif(frames, path, width):
    """An animated GIF of the frames, forward then back (Pillow; python3-pil comes with
    python3-matplotlib). Returns False if Pillow is missing."""
    try:
        from PIL import Image
    except ImportError:
        print("render_morph.py: no Pillow (python3-pil), no GIF")
        return False
    images = []
    for name in frames:
        image = Image.open(name).convert("RGB")
        height = int(round(image.height * width / float(image.width)))
        # fast octree palettes: a median cut per frame took most of the GIF's time
        images.append(image.resize((width, height), Image.BILINEAR)
                      .quantize(colors=255, method=Image.FASTOCTREE))
    sequence = images + images[-2:0:-1]
    durations = [600 if i in (0, len(images) - 1) else 80 for i in range(len(images))]
    durations += durations[-2:0:-1]
    sequence[0].save(path, save_all=True, append_images=sequence[1:], duration=durations, loop=0,
                     optimize=False)
    return True


def write_contact_sheet(frames, path, columns=3, scale=0.5):
    """The frames in a grid, left to right and top to bottom, each scaled by `scale` (Pillow)."""
    from PIL import Image

    images = [Image.open(name).convert("RGB") for name in frames]
    w, h = (int(round(scale * d)) for d in images[0].size)
    rows = (len(images) + columns - 1) // columns
    sheet = Image.new("RGB", (columns * w, rows * h), "white")
    for i, image in enumerate(images):
        sheet.paste(image.resize((w, h), Image.LANCZOS), ((i % columns) * w, (i // columns) * h))
    sheet.save(path)


def plot_totals(morph, path, size):
    """TotalStretchingEnergy (left axis) and TotalBendingEnergy (right axis: it is some 60 times
    smaller on a body) against t: ParaView's Plot Global Variables Over Time, which reads the field
    data of every time step, in a line chart. Linear axes: both totals are 0 at t = 0, which a log
    axis cannot show."""
    plot = simple.PlotGlobalVariablesOverTime(Input=morph)
    chart = simple.CreateView("XYChartView")
    chart.ViewSize = list(size)
    chart.ChartTitle = "Energy totals along the morph (Plot Global Variables Over Time)"
    chart.ChartTitleFontSize = 16
    chart.BottomAxisTitle = "t"
    chart.LeftAxisTitle = "TotalStretchingEnergy"
    chart.RightAxisTitle = "TotalBendingEnergy"
    chart.LegendLocation = "TopLeft"
    for axis in ("Left", "Right", "Bottom"):  # the default 18-point bold titles crowd an 800 x 500 chart
        setattr(chart, axis + "AxisTitleFontSize", 13)
        setattr(chart, axis + "AxisLabelFontSize", 12)
    if hasattr(chart, "ShowTimeMarker"):  # the current-time line is of no use in a still
        chart.ShowTimeMarker = 0
    display = simple.Show(plot, chart)
    display.SeriesVisibility = ["TotalStretchingEnergy", "TotalBendingEnergy"]
    display.SeriesColor = ["TotalStretchingEnergy", "0.8", "0.2", "0.1",
                           "TotalBendingEnergy", "0.1", "0.3", "0.8"]
    display.SeriesLineThickness = ["TotalStretchingEnergy", "3", "TotalBendingEnergy", "3"]
    display.SeriesLabel = ["TotalStretchingEnergy", "stretching (left axis)",
                           "TotalBendingEnergy", "bending (right axis)"]
    display.SeriesPlotCorner = ["TotalStretchingEnergy", "0", "TotalBendingEnergy", "1"]
    simple.Render(chart)
    simple.SaveScreenshot(path, chart, ImageResolution=list(size))
    simple.Delete(chart)
    simple.Delete(plot)


def write_movie(scene, path):
    """A Theora movie through SaveAnimation, if this ParaView has the writer (the Debian build has
    vtkIOOggTheora); returns False if it did not write one."""
    scene_proxy = simple.GetAnimationScene()
    scene_proxy.PlayMode = "Sequence"
    scene_proxy.StartTime, scene_proxy.EndTime = 0.0, 1.0
    scene_proxy.NumberOfFrames = len(scene.times)
    try:
        simple.SaveAnimation(path, scene.layout, SaveAllViews=1, ImageResolution=scene.size,
                             FrameRate=12)
    except Exception as error:  # noqa: BLE001 - the writers depend on the build
        print("render_morph.py: no movie (%s)" % error)
        return False
    return os.path.exists(path) and os.path.getsize(path) > 0


def main(argv):
    args = parse_arguments(argv)
    if args.frames < 2:
        sys.exit("render_morph.py: --frames must be at least 2")
    start = time.time()
    load_plugin(args.plugin)
    os.makedirs(args.output, exist_ok=True)
    scene = Scene(args)
    print("render_morph.py: colour %s on the path's range [%.3g, %.3g]"
          % (scene.colour, scene.colour_range[0], scene.colour_range[1]))

    stage = time.time()
    print("render_morph.py: scene ready after %.1f s" % (stage - start))
    frames = []
    for i, t in enumerate(scene.times):
        frames.append(scene.save(t, os.path.join(args.output, "frame_%04d.png" % i)))
        if scene.arm_points is not None and t in (0.25, 0.5, 0.75):
            print("render_morph.py: t = %.2f: arm length %.3f (linear blend), %.3f (physical)"
                  % (t, scene.arm_length(scene.linear, t), scene.arm_length(scene.morph, t)))
    print("render_morph.py: wrote %d frames to %s in %.1f s"
          % (len(frames), os.path.abspath(args.output), time.time() - stage))
    compare = os.path.join(args.output, "compare_t0.5.png")
    if 0.5 in scene.times:
        shutil.copyfile(frames[scene.times.index(0.5)], compare)
    else:
        scene.save(0.5, compare)

    if not args.no_extras:
        stage = time.time()
        sheet = []
        for k, t in enumerate(SHEET_TIMES):
            if t in scene.times:
                sheet.append(frames[scene.times.index(t)])
            else:
                sheet.append(scene.save(t, os.path.join(args.output, "sheet_%d.png" % k)))
        if write_gif(frames, os.path.join(args.output, "morph.gif"), 720):
            write_contact_sheet(sheet, os.path.join(args.output, "contact_sheet.png"))
        for name in glob.glob(os.path.join(args.output, "sheet_*.png")):
            os.remove(name)
        print("render_morph.py: GIF and contact sheet in %.1f s" % (time.time() - stage))
        stage = time.time()
        if args.movie and write_movie(scene, os.path.join(args.output, "morph.ogv")):
            print("render_morph.py: wrote morph.ogv in %.1f s" % (time.time() - stage))
        stage = time.time()
        plot_totals(scene.morph, os.path.join(args.output, "energy_totals.png"), (800, 500))
        print("render_morph.py: plot in %.1f s" % (time.time() - stage))
    scene.close()
    print("render_morph.py: done in %.1f s: %s" % (time.time() - start,
                                                    " ".join(sorted(os.listdir(args.output)))))
    return 0


if __name__ == "__main__":
    sys.exit(main(sys.argv[1:]))
