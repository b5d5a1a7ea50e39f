# Speed-against-error benchmark (issue 4). Run everything with `bash Benchmarks/run.sh [--quick]`.
# The shapes and error measures live in Testing/Cxx (PointMorphTestShapes), which exists only with
# BUILD_TESTING=ON (the CTest default); without it the benchmark is skipped.
if (TARGET PointMorphTestShapes)
  add_executable(PointMorphBench PointMorphBench.cpp)
  target_link_libraries(PointMorphBench PRIVATE PointMorphCore PointMorphTestShapes)
  target_compile_options(PointMorphBench PRIVATE -Wall -Wextra)
else ()
  message(STATUS "PointMorph: Benchmarks need BUILD_TESTING=ON (PointMorphTestShapes); skipped")
endif ()
# Point correspondence (issue 11): Benchmarks/correspondence.sh runs its cases.
if (TARGET PointMorphTestShapes)
  add_executable(CorrespondenceBench CorrespondenceBench.cpp)
  target_link_libraries(CorrespondenceBench PRIVATE PointMorphCore PointMorphTestShapes)
  target_compile_options(CorrespondenceBench PRIVATE -Wall -Wextra)
endif ()
# The fine level alone on given frames: Benchmarks/fine_level_floor.py.
add_executable(FineLevelBench FineLevelBench.cpp)
target_link_libraries(FineLevelBench PRIVATE PointMorphCore)
target_compile_options(FineLevelBench PRIVATE -Wall -Wextra)
