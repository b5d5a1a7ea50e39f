"""Client-server: pvpython connects to a pvserver it starts, loads the plugin on the server, and the
morph of the bar (read on the server) comes back with the serial frames: t = 0 and t = 1 on the
source and the target to round-off, and t = 0.37 equal to the same morph run in a builtin session.

With --server-ranks 2 the pvserver runs under mpiexec on two processes and the source is spread over
them (Generate Global Ids, then Redistribute DataSet; the target gets the same global ids, so the
points pair by them): both processes must output a non-empty piece, and the frames, matched by global
id, must equal the builtin session's (issue 12)."""
import argparse
import os
import socket
import subprocess
import sys
import tempfile
import time

import numpy as np
from paraview import simple, servermanager
from vtkmodules.util import numpy_support

import pointmorph_testing as pmt

parser = argparse.ArgumentParser()
parser.add_argument("--server-ranks", type=int, default=1)
args = parser.parse_args([a for a in sys.argv[1:] if not a.endswith(".so")])
ranks = args.server_ranks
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
# pvpython is itself an MPI process (a singleton): an mpiexec started with its OMPI_ / PMIX_ variables
# takes them for its own job and starts nothing.
for name in [k for k in server_env if k.startswith(("OMPI_", "PMIX_", "OPAL_"))]:
    if name != "OMPI_MCA_rmaps_base_oversubscribe":
        server_env.pop(name)
command = [pvserver, "--server-port=%d" % port, "--force-offscreen-rendering"]
if ranks > 1:
    command = ["mpiexec", "--allow-run-as-root", "--oversubscribe", "-n", str(ranks)] + command
server = subprocess.Popen(command, stdout=log, stderr=subprocess.STDOUT, env=server_env)
try:
    for _ in range(900):  # wait (up to 90 s: mpiexec on a loaded machine is slow) until it listens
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
    if ranks > 1:
        # Spread over processes the whole comes in another point order: jittered, so that this is the
        # same problem (the grid's equally far neighbours would break their ties otherwise).
        bar, cylinder = pmt.jittered_bar_pair()
        pmt.write_vtp(pmt.grid_polydata(bar, 40, 8), src_file)
        pmt.write_vtp(pmt.grid_polydata(cylinder, 40, 8), tgt_file)
    src = simple.XMLPolyDataReader(FileName=[src_file])
    tgt = simple.XMLPolyDataReader(FileName=[tgt_file])
    if ranks > 1:
        src = simple.RedistributeDataSet(Input=simple.GenerateGlobalIds(Input=src))
        tgt = simple.GenerateGlobalIds(Input=tgt)
    morph = simple.PointMorph(Input=src, Target=tgt)
    ok.check(len(morph.TimestepValues) == 101, "101 time steps reach the client")

    def in_file_order(data, values):
        """values in the order of the files' points: by the global ids where the source was spread."""
        if ranks == 1:
            return values
        gids = numpy_support.vtk_to_numpy(data.GetPointData().GetGlobalIds()).astype(int)
        ordered = np.full((320,) + values.shape[1:], np.nan)
        ordered[gids] = values  # a point that two pieces share comes twice with the same values
        return ordered

    if ranks > 1:
        ids = simple.ProcessIdScalars(Input=morph)
        ids.UpdatePipeline(0.37)
        per = np.bincount(pmt.point_array(servermanager.Fetch(ids), "ProcessId").astype(int), minlength=ranks)
        ok.check(len(per) == ranks and per.min() > 0, "every server process outputs a non-empty piece %s"
                 % per.tolist())
        simple.Delete(ids)
    source = pmt.points_of(servermanager.Fetch(simple.XMLPolyDataReader(FileName=[src_file])))
    target = pmt.points_of(servermanager.Fetch(simple.XMLPolyDataReader(FileName=[tgt_file])))
    diag = pmt.diagonal(source)
    for t, reference in ((0.0, source), (1.0, target)):
        d = pmt.fetch(morph, t)
        p = in_file_order(d, pmt.points_of(d))
        err = np.linalg.norm(p - reference, axis=1).max() / diag
        # Measured 2.8e-17 (t = 0) and 5.8e-15 (t = 1, converged): 1e-12 is the round-off floor.
        ok.check(err < 1e-12, "t = %.0f reaches the %s (max %.1e of the diagonal)"
                 % (t, "source" if t == 0 else "target", err))
    d = pmt.fetch(morph, 0.37)
    ok.check(d.GetNumberOfPoints() >= 320 and d.GetPointData().GetArray("BendingEnergy"),
             "t = 0.37: %d points (320, and those two pieces share) with BendingEnergy" % d.GetNumberOfPoints())
    remote = in_file_order(d, pmt.points_of(d))
    remote_bending = in_file_order(d, pmt.point_array(d, "BendingEnergy"))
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
    # Spread over processes the whole comes in another point order, so the sums run in another order:
    # measured 3.6e-14 (positions) and 1.2e-12 (BendingEnergy, which squares curvature differences);
    # bounds at about 10x that, well inside the 1e-10.
    TOL = 1e-12
    TOL_BENDING = 1e-12 if ranks == 1 else 1e-11
    ok.check(err <= TOL, "t = 0.37 on the server equals the builtin run (max %.1e of the diagonal)" % err)
    ok.check(err_bending <= TOL_BENDING, "t = 0.37 BendingEnergy equals the builtin run (%.1e relative)"
             % err_bending)
finally:
    server.terminate()
    try:
        server.wait(timeout=20)
    except subprocess.TimeoutExpired:
        server.kill()
ok.exit()
