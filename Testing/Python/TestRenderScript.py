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
    code = render_morph.main([out, "--model", model, "--frames", "4", "--size", "320", "240",
                              "--plugin", pmt.plugin_path()])
    ok.check(code == 0, "%s: render_morph.py returns 0" % model)
    for name in ["morph_%04d.png" % i for i in range(4)] + ["compare_t0.5.png"]:
        path = os.path.join(out, name)
        ok.check(os.path.exists(path) and os.path.getsize(path) > 1000, "%s: wrote %s" % (model, name))
ok.exit()
