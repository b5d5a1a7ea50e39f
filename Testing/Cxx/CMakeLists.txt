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
  TestDistribution
  TestFineLevel
  TestKeyframeTiming)
foreach (t IN LISTS core_tests)
  add_executable(${t} ${t}.cpp)
  target_link_libraries(${t} PRIVATE PointMorphCore PointMorphTestShapes GTest::gtest_main)
  add_test(NAME Core.${t} COMMAND ${t})
  set_tests_properties(Core.${t} PROPERTIES TIMEOUT 600 ENVIRONMENT "OMP_NUM_THREADS=2")
endforeach ()
# The parameter rules of Core against the domains of the server-manager XML.
target_compile_definitions(TestParameterDomains PRIVATE
  POINTMORPH_XML="${PROJECT_SOURCE_DIR}/Plugin/PointMorph.xml"
  POINTMORPH_TEMPORAL_XML="${PROJECT_SOURCE_DIR}/Plugin/PhysicalTemporalInterpolator.xml")

# Seeded random fuzz drivers (plain executables): the morph (FuzzCore) and the correspondence
# (FuzzRegistration), on the random inputs of FuzzInputs. A short run of each in every build; .ci/run
# runs them again under -DPOINTMORPH_SANITIZE=ON (.ci/sanitized-fuzz), and the long runs are described at
# the top of FuzzCore.cpp.
add_library(PointMorphFuzzInputs STATIC FuzzInputs.cpp)
target_link_libraries(PointMorphFuzzInputs PUBLIC PointMorphTestShapes)
foreach (f IN ITEMS FuzzCore FuzzRegistration)
  add_executable(${f} ${f}.cpp)
  target_link_libraries(${f} PRIVATE PointMorphCore PointMorphFuzzInputs)
  add_test(NAME Core.${f} COMMAND ${f} 300 1)
  set_tests_properties(Core.${f} PROPERTIES TIMEOUT 600 ENVIRONMENT "OMP_NUM_THREADS=2")
endforeach ()
