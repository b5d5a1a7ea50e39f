add_library(PointMorphTestShapes STATIC Shapes.cpp)
target_include_directories(PointMorphTestShapes PUBLIC ${CMAKE_CURRENT_SOURCE_DIR})
target_link_libraries(PointMorphTestShapes PUBLIC Eigen3::Eigen)
target_compile_definitions(PointMorphTestShapes PUBLIC
  POINTMORPH_DATA_DIR="${POINTMORPH_DATA_DIR}")

set(core_tests
  TestShapeFunctions
  TestSurfaceGeometry
  TestShellEnergy
  TestExceptions
  TestInvalidation
  TestAdaptiveContinuation
  TestNodeSampling
  TestNodesByNeed
  TestDeformationMeasure
  TestRigidModes
  TestMorphBar
  TestMorphStretch
  TestMorphRealPair
  TestMorphOptions
  TestValidation
  TestHardCases
  TestHardSampling
  TestHardRealMeshes
  TestCorrespondence
  TestSpectral
  TestParameterDomains
  TestRegistration
  TestDistribution)
foreach (t IN LISTS core_tests)
  add_executable(${t} ${t}.cpp)
  target_link_libraries(${t} PRIVATE PointMorphCore PointMorphTestShapes GTest::gtest_main)
  add_test(NAME Core.${t} COMMAND ${t})
  set_tests_properties(Core.${t} PROPERTIES TIMEOUT 600 ENVIRONMENT "OMP_NUM_THREADS=2")
endforeach ()
# The parameter rules of Core against the domains of the server-manager XML.
target_compile_definitions(TestParameterDomains PRIVATE
  POINTMORPH_XML="${PROJECT_SOURCE_DIR}/Plugin/PointMorph.xml")

# Seeded random fuzz driver (a plain executable): a short run in every build; the long run under
# -DPOINTMORPH_SANITIZE=ON is described at the top of FuzzCore.cpp.
add_executable(FuzzCore FuzzCore.cpp)
target_link_libraries(FuzzCore PRIVATE PointMorphCore PointMorphTestShapes)
add_test(NAME Core.FuzzCore COMMAND FuzzCore 300 1)
set_tests_properties(Core.FuzzCore PROPERTIES TIMEOUT 600 ENVIRONMENT "OMP_NUM_THREADS=2")
