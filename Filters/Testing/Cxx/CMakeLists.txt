# vtkPointMorphFilter through its VTK interface: real numbers on the bar, errors, caching.
add_executable(TestPointMorphFilter TestPointMorphFilter.cxx)
target_link_libraries(TestPointMorphFilter PRIVATE
  PointMorph::Filters VTK::CommonCore VTK::CommonDataModel VTK::CommonExecutionModel)
# vtk_module_build points the output directories into the plugin folder; the test stays here.
set_target_properties(TestPointMorphFilter PROPERTIES RUNTIME_OUTPUT_DIRECTORY "${CMAKE_CURRENT_BINARY_DIR}")
add_test(NAME PointMorph.Filters.PointMorphFilter COMMAND TestPointMorphFilter)
set_tests_properties(PointMorph.Filters.PointMorphFilter PROPERTIES
  TIMEOUT 120 ENVIRONMENT "OMP_NUM_THREADS=2" LABELS "PointMorph;Cxx")

# vtkPointMorphSelfIntersections and CountSelfIntersections: constructed meshes with known pairs, brute force.
add_executable(TestPointMorphSelfIntersections TestPointMorphSelfIntersections.cxx)
target_link_libraries(TestPointMorphSelfIntersections PRIVATE
  PointMorph::Filters VTK::CommonCore VTK::CommonDataModel VTK::CommonExecutionModel)
set_target_properties(TestPointMorphSelfIntersections PROPERTIES
  RUNTIME_OUTPUT_DIRECTORY "${CMAKE_CURRENT_BINARY_DIR}")
add_test(NAME PointMorph.Filters.SelfIntersections COMMAND TestPointMorphSelfIntersections)
set_tests_properties(PointMorph.Filters.SelfIntersections PROPERTIES
  TIMEOUT 120 ENVIRONMENT "OMP_NUM_THREADS=2" LABELS "PointMorph;Cxx")
