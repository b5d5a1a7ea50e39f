# The ParaView plugin: the vtkPointMorphFilter module (Filters/) folded into PointMorph.so, plus the
# server-manager XML that gives the GUI panel and the pvpython name PointMorph().
# The line charts' default series (PointMorphChartDefaults.cxx) need vtkSMChartSeriesSelectionDomain
# from ParaView's RemotingViews. Its CMake target drags in GLEW, MPI, TIFF and LZ4 targets that Debian's
# ParaView package does not provide, so the library (loaded in every ParaView process anyway) is linked
# by its file; without it the plugin builds, and the charts show every field array.
find_library(POINTMORPH_REMOTING_VIEWS
  NAMES "vtkRemotingViews-pv${ParaView_VERSION_MAJOR}.${ParaView_VERSION_MINOR}"
  HINTS "${ParaView_PREFIX_PATH}/${CMAKE_INSTALL_LIBDIR}")
if (POINTMORPH_REMOTING_VIEWS AND EXISTS "${ParaView_PREFIX_PATH}/include/paraview-${ParaView_VERSION_MAJOR}.${ParaView_VERSION_MINOR}/vtkSMChartSeriesSelectionDomain.h")
  set(_pm_chart_defaults PointMorphChartDefaults.cxx)
else ()
  set(_pm_chart_defaults)
  message(STATUS "PointMorph: ParaView's RemotingViews library not found; the charts keep their default series")
endif ()
paraview_add_plugin(PointMorph
  VERSION "${PROJECT_VERSION}"
  MODULES PointMorph::Filters
  MODULE_FILES "${CMAKE_CURRENT_SOURCE_DIR}/../Filters/vtk.module"
  SERVER_MANAGER_XML PointMorph.xml PointCorrespondence.xml PhysicalTemporalInterpolator.xml
  SOURCES ${_pm_chart_defaults}
  XML_DOCUMENTATION ON) # unless the top-level CMakeLists.txt found no Qt help tools
if (_pm_chart_defaults)
  target_link_libraries(PointMorph PRIVATE "${POINTMORPH_REMOTING_VIEWS}")
endif ()
