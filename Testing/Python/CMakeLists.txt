# pvpython / pvbatch tests of the PointMorph plugin. Each test finds the plugin through the
# POINTMORPH_PLUGIN environment variable (LoadPlugin; --plugins does nothing in pvpython).
find_program(POINTMORPH_PVPYTHON pvpython HINTS "${ParaView_PREFIX_PATH}/bin" REQUIRED)
find_program(POINTMORPH_PVBATCH pvbatch HINTS "${ParaView_PREFIX_PATH}/bin" REQUIRED)
find_program(POINTMORPH_XVFB_RUN xvfb-run)
find_program(POINTMORPH_MPIEXEC NAMES mpiexec mpirun)
find_program(POINTMORPH_PARAVIEW paraview HINTS "${ParaView_PREFIX_PATH}/bin")

set(_pm_env
  "POINTMORPH_PLUGIN=$<TARGET_FILE:PointMorph>"
  "PYTHONPATH=${CMAKE_CURRENT_SOURCE_DIR}"
  "POINTMORPH_SOURCE_DIR=${PROJECT_SOURCE_DIR}"
  "POINTMORPH_TEST_OUTPUT=${CMAKE_CURRENT_BINARY_DIR}/output"
  "POINTMORPH_BUILD_DIR=${PROJECT_BINARY_DIR}"
  "POINTMORPH_HELP_BUILT=$<IF:$<BOOL:${_pm_no_help}>,OFF,ON>")
file(MAKE_DIRECTORY "${CMAKE_CURRENT_BINARY_DIR}/output")

# pointmorph_python_test(<name> <script> [TIMEOUT s] [RENDER] [WILL_FAIL] [COMMAND ...] [ARGS ...])
# RENDER runs under xvfb-run with offscreen rendering (this ParaView is GLX only).
# --dr (no user settings): a test sees ParaView's defaults whoever runs it, and tests run at once do not
# share the settings file (one unexplained failure of PointMorph.Python.Correspondence among many passes
# while another suite ran pvpython on this machine).
function (pointmorph_python_test name script)
  cmake_parse_arguments(arg "RENDER;WILL_FAIL;BATCH" "TIMEOUT" "ARGS;LABELS" ${ARGN})
  if (NOT arg_TIMEOUT)
    set(arg_TIMEOUT 300)
  endif ()
  set(_exe "${POINTMORPH_PVPYTHON}")
  if (arg_BATCH OR arg_RENDER)
    set(_exe "${POINTMORPH_PVBATCH}")
  endif ()
  if (arg_RENDER)
    if (NOT POINTMORPH_XVFB_RUN)
      message(STATUS "PointMorph: xvfb-run not found, skipping ${name}")
      return ()
    endif ()
    # xvfb-run -a races for the first free display when several start at once (other build trees
    # running these tests, other xvfb-run users: "bad X server connection"). Start the search at a
    # number of this test's own, offset by the shell's process id. -noreset: by default Xvfb resets
    # when its last client leaves, and a window opened during the reset fails with "bad X server
    # connection" (pvbatch opens and closes a probe window for every new view).
    get_property(_display GLOBAL PROPERTY POINTMORPH_NEXT_DISPLAY)
    if (NOT _display)
      set(_display 4200)
    endif ()
    math(EXPR _next "${_display} + 1000")
    set_property(GLOBAL PROPERTY POINTMORPH_NEXT_DISPLAY "${_next}")
    set(_cmd /bin/sh -c
      "exec '${POINTMORPH_XVFB_RUN}' -a -n $((${_display} + $$ % 997)) -s '-screen 0 1280x1024x24 -noreset' '${_exe}' --force-offscreen-rendering --dr \"$@\""
      xvfb-pvbatch)
  else ()
    set(_cmd "${_exe}" --dr)
  endif ()
  add_test(NAME "${name}"
    COMMAND ${_cmd} "${script}" ${arg_ARGS}
    WORKING_DIRECTORY "${CMAKE_CURRENT_BINARY_DIR}")
  set_tests_properties("${name}" PROPERTIES
    ENVIRONMENT "${_pm_env}"
    TIMEOUT "${arg_TIMEOUT}"
    SKIP_RETURN_CODE 77
    LABELS "PointMorph;Python;${arg_LABELS}")
  if (arg_WILL_FAIL)
    set_tests_properties("${name}" PROPERTIES WILL_FAIL ON)
  endif ()
  if (arg_RENDER)
    # xvfb-run -a races when two start at once (seen with ctest -j2: "problem while cleaning up
    # temporary directory"): one X server at a time, and xvfb-run's temporary files in our tree.
    set(_tmp "${CMAKE_CURRENT_BINARY_DIR}/output/tmp-${name}")
    file(MAKE_DIRECTORY "${_tmp}")
    set_tests_properties("${name}" PROPERTIES
      RESOURCE_LOCK PointMorphXvfb
      ENVIRONMENT "${_pm_env};TMPDIR=${_tmp}")
  endif ()
endfunction ()

set(_dir "${CMAKE_CURRENT_SOURCE_DIR}")
pointmorph_python_test(PointMorph.Python.Plugin "${_dir}/TestPointMorphPlugin.py")
pointmorph_python_test(PointMorph.Python.Bar "${_dir}/TestPointMorphBar.py")
pointmorph_python_test(PointMorph.Python.Normals "${_dir}/TestPointMorphNormals.py")
pointmorph_python_test(PointMorph.Python.Materials "${_dir}/TestPointMorphMaterials.py")
# The Physical Temporal Interpolator on strip series with exact in-betweens; its bad inputs (issue 26).
pointmorph_python_test(PointMorph.Python.TemporalInterpolator "${_dir}/TestPhysicalTemporalInterpolator.py")
pointmorph_python_test(PointMorph.Python.TemporalPoses "${_dir}/TestPhysicalTemporalPoses.py" RENDER)
pointmorph_python_test(PointMorph.Render.Series "${_dir}/TestRenderSeries.py" RENDER)
pointmorph_python_test(PointMorph.Python.Linear "${_dir}/TestPointMorphLinear.py")
pointmorph_python_test(PointMorph.Python.BadInput "${_dir}/TestPointMorphBadInput.py")
pointmorph_python_test(PointMorph.Python.Caching "${_dir}/TestPointMorphCaching.py")
pointmorph_python_test(PointMorph.Python.GlobalIds "${_dir}/TestPointMorphGlobalIds.py")
pointmorph_python_test(PointMorph.Python.Human "${_dir}/TestPointMorphHuman.py" TIMEOUT 600)
pointmorph_python_test(PointMorph.Python.Pose "${_dir}/TestPointMorphPose.py" TIMEOUT 600
  ARGS "${POINTMORPH_DATA_DIR}")
pointmorph_python_test(PointMorph.Python.SelfIntersections "${_dir}/TestPointMorphSelfIntersections.py")
pointmorph_python_test(PointMorph.Python.Correspondence "${_dir}/TestPointCorrespondence.py" TIMEOUT 600)
pointmorph_python_test(PointMorph.Python.CorrespondenceWarnings "${_dir}/TestCorrespondenceWarnings.py" TIMEOUT 900
  ARGS "${POINTMORPH_DATA_DIR}")
pointmorph_python_test(PointMorph.Render.CorrespondenceFigure11 "${_dir}/TestCorrespondenceFigure11.py" RENDER
  TIMEOUT 600 ARGS "${POINTMORPH_DATA_DIR}/single/spot.obj")

# Image regression (pvbatch under xvfb-run) and proof that a wrong image fails the comparison.
# The main job's scene (the SMPL man raising his arm, Plugin/Scripts/render_morph.py's Scene).
pointmorph_python_test(PointMorph.Render.Image "${_dir}/TestPointMorphImage.py" RENDER)
pointmorph_python_test(PointMorph.Render.WrongImageFails.Linear "${_dir}/TestPointMorphImage.py"
  RENDER ARGS --method Linear --expect-mismatch --name PointMorphArmLinear)
pointmorph_python_test(PointMorph.Render.WrongImageFails.Time "${_dir}/TestPointMorphImage.py"
  RENDER ARGS --time 0.45 --expect-mismatch --name PointMorphArmT045)
pointmorph_python_test(PointMorph.Render.Script "${_dir}/TestRenderScript.py" RENDER
  TIMEOUT 600 ARGS arm bar)
# README.md's pvpython block, run as written.
pointmorph_python_test(PointMorph.Render.Readme "${_dir}/TestReadme.py" RENDER)

# Parallel: mpiexec -n 2 pvbatch must give the serial frames. pointmorph_mpi_test(<name> <script>):
# <name>SerialReference runs <script> --write in one process (the fixture), <name>EqualSerial runs
# <script> --compare under mpiexec on two.
function (pointmorph_mpi_test name script)
  set(_reference "${CMAKE_CURRENT_BINARY_DIR}/output/${name}-serial.npz")
  pointmorph_python_test(PointMorph.Parallel.${name}SerialReference "${script}" BATCH ARGS --write "${_reference}")
  add_test(NAME PointMorph.Parallel.${name}EqualSerial
    COMMAND "${POINTMORPH_MPIEXEC}" --allow-run-as-root --oversubscribe -n 2
      "${POINTMORPH_PVBATCH}" --dr "${script}" --compare "${_reference}"
    WORKING_DIRECTORY "${CMAKE_CURRENT_BINARY_DIR}")
  set_tests_properties(PointMorph.Parallel.${name}EqualSerial PROPERTIES
    ENVIRONMENT "${_pm_env};OMPI_MCA_rmaps_base_oversubscribe=1"
    TIMEOUT 300 LABELS "PointMorph;Python;MPI"
    FIXTURES_REQUIRED PointMorph${name}Reference)
  set_tests_properties(PointMorph.Parallel.${name}SerialReference PROPERTIES
    FIXTURES_SETUP PointMorph${name}Reference)
endfunction ()
if (POINTMORPH_MPIEXEC)
  # One-piece inputs: process 0 carries the whole frame.
  pointmorph_mpi_test(Whole "${_dir}/TestPointMorphParallel.py")
  # Each process outputs its own piece of a two-piece .pvtp and of Redistribute DataSet's pieces; the
  # union equals the serial frame (issue 12).
  pointmorph_mpi_test(Pieces "${_dir}/TestPointMorphPieces.py")
  # The Physical Temporal Interpolator spread over two processes: the serial frames, no hang.
  pointmorph_mpi_test(Series "${_dir}/TestPhysicalTemporalParallel.py")
endif ()

# GUI smoke test: the paraview client under xvfb auto-loads the plugin from PV_PLUGIN_PATH and runs
# a morph; the script writes its verdict to a file, which the command checks.
if (POINTMORPH_PARAVIEW AND POINTMORPH_XVFB_RUN)
  set(_verdict "${CMAKE_CURRENT_BINARY_DIR}/output/gui-smoke.txt")
  add_test(NAME PointMorph.GUI.Smoke
    COMMAND /bin/sh -c "rm -f '${_verdict}'; '${POINTMORPH_XVFB_RUN}' -a -n $((4100 + $$ % 97)) -s '-screen 0 1280x1024x24 -noreset' '${POINTMORPH_PARAVIEW}' --dr '--script=${_dir}/TestPointMorphGUI.py'; cat '${_verdict}' && grep -q 'RESULT PASS' '${_verdict}'"
    WORKING_DIRECTORY "${CMAKE_CURRENT_BINARY_DIR}")
  set_tests_properties(PointMorph.GUI.Smoke PROPERTIES
    ENVIRONMENT "${_pm_env};POINTMORPH_GUI_QUIT=1;PV_PLUGIN_PATH=$<TARGET_FILE_DIR:PointMorph>"
    RESOURCE_LOCK PointMorphXvfb
    TIMEOUT 180 LABELS "PointMorph;Python;GUI")
endif ()

# Client-server: pvpython starts a pvserver, loads the plugin there and morphs remotely.
pointmorph_python_test(PointMorph.ClientServer.Morph "${_dir}/TestPointMorphClientServer.py"
  TIMEOUT 180 LABELS ClientServer)
if (POINTMORPH_MPIEXEC)
  # The same with the pvserver on two MPI processes and the source spread over them (issue 12).
  pointmorph_python_test(PointMorph.ClientServer.TwoRanks "${_dir}/TestPointMorphClientServer.py"
    TIMEOUT 300 LABELS "ClientServer;MPI" ARGS --server-ranks 2)
endif ()

# The help behind the GUI's "?" button: one page a filter in the plugin's Qt help. ParaView 5.11 splits
# the generated page list as a CMake list, and an unmatched square bracket in an XML's help text stops
# the split, so that one filter's "?" shows another's page (Plugin/PointMorph.xml says where).
if (NOT _pm_no_help)
  add_test(NAME PointMorph.Help.OnePageAFilter
    COMMAND /usr/bin/python3 "${_dir}/TestHelpPages.py"
      "${CMAKE_BINARY_DIR}/Plugin/paraview_help/PointMorph.qhp" "Point Morph" "Point Correspondence"
      "Physical Temporal Interpolator")
  set_tests_properties(PointMorph.Help.OnePageAFilter PROPERTIES TIMEOUT 60 LABELS "PointMorph;Python")
endif ()
