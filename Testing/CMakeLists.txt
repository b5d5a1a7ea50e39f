find_package(GTest REQUIRED)
set(POINTMORPH_DATA_DIR "${CMAKE_SOURCE_DIR}/../shared/data" CACHE PATH
  "Third-party test meshes (../shared/data); tests that need them skip when absent")
add_subdirectory(Cxx)
if (POINTMORPH_BUILD_PLUGIN AND EXISTS "${CMAKE_CURRENT_SOURCE_DIR}/Python/CMakeLists.txt")
  add_subdirectory(Python)
endif ()
