# Tests of the PointMorph::Filters module; vtk_module_build adds this directory for every module it
# builds (as VTK does for its own modules' Testing/ directories).
if (BUILD_TESTING)
  add_subdirectory(Cxx)
endif ()
