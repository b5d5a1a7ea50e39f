add_library(PointMorphTestShapes STATIC Shapes.cpp)
target_include_directories(PointMorphTestShapes PUBLIC ${CMAKE_CURRENT_SOURCE_DIR})
target_link_libraries(PointMorphTestShapes PUBLIC Eigen3::Eigen)
target_compile_definitions(PointMorphTestShapes PUBLIC
  POINTMORPH_DATA_DIR="${POINTMORPH_DATA_DIR}")

set(core_tests
  TestShapeFunctions
  TestSurfaceGeometry
  TestShellStrain
  TestNodeSampling
  TestRigidModes
  TestMorphBar
  TestMorphStretch
  TestMorphRealPair
  TestValidation
  TestHardCases)
foreach (t IN LISTS core_tests)
  add_executable(${t} ${t}.cpp)
  target_link_libraries(${t} PRIVATE PointMorphCore PointMorphTestShapes GTest::gtest_main)
  add_test(NAME Core.${t} COMMAND ${t})
  set_tests_properties(Core.${t} PROPERTIES TIMEOUT 600 ENVIRONMENT "OMP_NUM_THREADS=2")
endforeach ()
