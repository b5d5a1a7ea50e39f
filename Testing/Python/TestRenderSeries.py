"""The main job's keyframe series render (Plugin/Scripts/render_series.py) runs as the main job runs it,
into a fresh folder: 13 frames, the contact sheet and the arm table, whose numbers say what the render
shows (the Physical Temporal Interpolator keeps the arm's length: at least 0.99 of the source's; the
Temporal Interpolator shortens it below 0.95; measured 0.996 and 0.907)."""
import os
import tempfile

import pointmorph_testing as pmt
import render_series

pmt.require_data(os.path.join(pmt.DATA_DIR, "human_man.obj"))
ok = pmt.Checker()
out = tempfile.mkdtemp(prefix="pointmorph-render-series-")
render_series.main([out, "--plugin", pmt.plugin_path()])
frames = sorted(f for f in os.listdir(out) if f.startswith("series_") and f[7:10].isdigit())
ok.check(len(frames) == 13, "13 frames written (%d)" % len(frames))
ok.check(os.path.getsize(os.path.join(out, "series_contact_sheet.png")) > 10000, "the contact sheet")
rows = [[float(v) for v in line.split()] for line in open(os.path.join(out, "series_arm.txt")) if not line.startswith("#")]
linear, physical = min(r[1] for r in rows), min(r[3] for r in rows)
ok.check(len(rows) == 13 and physical >= 0.99 and linear < 0.95,
         "the arm table: shortest arm %.3f (physical), %.3f (Temporal Interpolator)" % (physical, linear))
ok.exit()
