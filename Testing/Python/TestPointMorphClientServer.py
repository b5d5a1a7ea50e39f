"""Client-server: pvpython connects to a pvserver it starts, loads the plugin on the server, and the
morph of the bar (read on the server) comes back with the serial frames: t = 0 and t = 1 on the
source and the target to round-off, and t = 0.37 equal to the same morph run in a builtin session."""
import os
import socket
import subprocess
import sys
import tempfile
import time

import numpy as np
from paraview import simple, servermanager

import pointmorph_testing as pmt

ok = pmt.Checker()
with socket.socket() as s:
    s.bind(("localhost", 0))
    port = s.getsockname()[1]
pvserver = os.path.join(os.path.dirname(os.path.realpath(sys.executable)), "pvserver")
if not os.path.exists(pvserver):
    pvserver = "pvserver"
log = tempfile.NamedTemporaryFile("w+", prefix="pvserver-", suffix=".log", delete=False,
                                  dir=os.environ.get("POINTMORPH_TEST_OUTPUT"))
# A pvserver with PV_PLUGIN_PATH loads the plugin at start-up and then refuses the explicit remote
# load below ("No plugin loaded yet"): start it without, so the test loads it the way a user would.
server_env = dict(os.environ)
server_env.pop("PV_PLUGIN_PATH", None)
server = subprocess.Popen([pvserver, "--server-port=%d" % port, "--force-offscreen-rendering"],
                          stdout=log, stderr=subprocess.STDOUT, env=server_env)
try:
    for _ in range(300):  # wait (up to 30 s) until it listens
        with open(log.name) as f:
            if "Accepting connection" in f.read():
                break
        time.sleep(0.1)
    connection = simple.Connect("localhost", port)
    ok.check(connection is not None, "connected to pvserver on port %d" % port)
    simple.LoadPlugin(pmt.plugin_path(), remote=True, ns=vars(simple))
    ok.check(hasattr(simple, "PointMorph"), "PointMorph is available after loading on the server")

    workdir = tempfile.mkdtemp(prefix="pointmorph-cs-")
    src_file, tgt_file = pmt.bar_pair_files(workdir)
    src = simple.XMLPolyDataReader(FileName=[src_file])
    tgt = simple.XMLPolyDataReader(FileName=[tgt_file])
    morph = simple.PointMorph(Input=src, Target=tgt)
    ok.check(len(morph.TimestepValues) == 101, "101 time steps reach the client")
    source = pmt.points_of(servermanager.Fetch(src))
    target = pmt.points_of(servermanager.Fetch(tgt))
    diag = pmt.diagonal(source)
    for t, reference in ((0.0, source), (1.0, target)):
        p = pmt.points_of(pmt.fetch(morph, t))
        err = np.linalg.norm(p - reference, axis=1).max() / diag
        # Measured 2.8e-17 (t = 0) and 5.8e-15 (t = 1, converged): 1e-12 is the round-off floor.
        ok.check(err < 1e-12, "t = %.0f reaches the %s (max %.1e of the diagonal)"
                 % (t, "source" if t == 0 else "target", err))
    d = pmt.fetch(morph, 0.37)
    ok.check(d.GetNumberOfPoints() == 320 and d.GetPointData().GetArray("BendingEnergy"),
             "t = 0.37: 320 points with BendingEnergy")
    remote = pmt.points_of(d).copy()
    remote_bending = pmt.point_array(d, "BendingEnergy").copy()
    simple.Disconnect()

    # The same morph in a builtin session of this process: the server's frame must be the same.
    simple.Connect()
    simple.LoadPlugin(pmt.plugin_path(), ns=vars(simple))
    src = simple.XMLPolyDataReader(FileName=[src_file])
    tgt = simple.XMLPolyDataReader(FileName=[tgt_file])
    d = pmt.fetch(simple.PointMorph(Input=src, Target=tgt), 0.37)
    local = pmt.points_of(d)
    local_bending = pmt.point_array(d, "BendingEnergy")
    err = np.abs(remote - local).max() / diag
    err_bending = np.abs(remote_bending - local_bending).max() / np.abs(local_bending).max()
    print("t = 0.37: server against builtin: positions %.1e of the diagonal, BendingEnergy %.1e relative"
          % (err, err_bending))
    # Measured 0 (the Core is deterministic, whatever the thread count); 1e-12 is the round-off floor.
    ok.check(err <= 1e-12, "t = 0.37 on the server equals the builtin run (max %.1e of the diagonal)" % err)
    ok.check(err_bending <= 1e-12, "t = 0.37 BendingEnergy equals the builtin run (%.1e relative)"
             % err_bending)
finally:
    server.terminate()
    try:
        server.wait(timeout=20)
    except subprocess.TimeoutExpired:
        server.kill()
ok.exit()
