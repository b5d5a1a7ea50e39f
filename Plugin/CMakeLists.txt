# The ParaView plugin: the vtkPointMorphFilter module (Filters/) folded into PointMorph.so, plus the
# server-manager XML that gives the GUI panel and the pvpython name PointMorph().
paraview_add_plugin(PointMorph
  VERSION "${PROJECT_VERSION}"
  MODULES PointMorph::Filters
  MODULE_FILES "${CMAKE_CURRENT_SOURCE_DIR}/../Filters/vtk.module"
  SERVER_MANAGER_XML PointMorph.xml PointCorrespondence.xml
  XML_DOCUMENTATION ON) # unless the top-level CMakeLists.txt found no Qt help tools
