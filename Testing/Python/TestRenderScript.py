"""Plugin/Scripts/render_morph.py runs under pvbatch and writes the PNG sequence and the
Linear-versus-Physical still, for the generated bar and for the SMPL pair."""
import importlib.util
import os
import sys
import tempfile

import pointmorph_testing as pmt

spec = importlib.util.spec_from_file_location(
    "render_morph", os.path.join(pmt.SOURCE_DIR, "Plugin", "Scripts", "render_morph.py"))
render_morph = importlib.util.module_from_spec(spec)
spec.loader.exec_module(render_morph)

ok = pmt.Checker()
base = os.environ.get("POINTMORPH_TEST_OUTPUT", tempfile.gettempdir())
models = sys.argv[1:] or ["bar"]
for model in [m for m in models if not m.endswith(".so")]:
    out = os.path.join(base, "render-morph-" + model)
    use_log = model != "bar"  # the SMPL pair with log colours: its hot spots would swamp a linear map
    code = render_morph.main([out, "--model", model, "--frames", "4", "--size", "320", "240",
                              "--plugin", pmt.plugin_path()] + (["--log-colours"] if use_log else []))
    ok.check(code == 0, "%s: render_morph.py returns 0" % model)
    # The colour map holds the path's range from field data, not the t = 0 frame's [0, 0].
    from paraview import simple
    points = simple.GetColorTransferFunction("LogBendingEnergy" if use_log else "BendingEnergy").RGBPoints
    lo, hi = points[0], points[-4]
    print("%s: colour range [%.3g, %.3g]" % (model, lo, hi))
    if use_log:
        # six decades: the log floor is 1e-6 of the top
        ok.check(abs(hi - lo - 6.0) < 1e-9, "%s: log colour range spans six decades" % model)
    else:
        # the bar's interior bending density at t = 1 is 4.79e-7; the 99th percentile is 4.80e-7
        ok.check(lo == 0.0 and 4.5e-7 < hi < 5.5e-7, "%s: colour range [0, 4.8e-7] from the path" % model)
    for name in ["morph_%04d.png" % i for i in range(4)] + ["compare_t0.5.png"]:
        path = os.path.join(out, name)
        ok.check(os.path.exists(path) and os.path.getsize(path) > 1000, "%s: wrote %s" % (model, name))
ok.exit()
