cmake_minimum_required(VERSION 3.16)
project(PointMorph VERSION 0.1.0 LANGUAGES C CXX)

# PointMorph: physically based morphing of point-sampled surfaces as a ParaView plugin.
# Core/ is VTK-free (Eigen, CHOLMOD, nanoflann); Filters/ wraps it as vtkPointMorphFilter; Plugin/ holds the
# ParaView plugin and its server-manager XML.

set(CMAKE_CXX_STANDARD 17)
set(CMAKE_CXX_STANDARD_REQUIRED ON)
set(CMAKE_POSITION_INDEPENDENT_CODE ON)
if (NOT CMAKE_BUILD_TYPE AND NOT CMAKE_CONFIGURATION_TYPES)
  set(CMAKE_BUILD_TYPE Release CACHE STRING "Build type" FORCE)
endif ()

option(POINTMORPH_BUILD_PLUGIN "Build the ParaView plugin (needs paraview-dev)" ON)
option(POINTMORPH_SANITIZE "Build Core and its tests with AddressSanitizer and UBSan" OFF)
include(CTest)

find_package(Eigen3 3.3 REQUIRED NO_MODULE)
find_package(Threads REQUIRED)
# CHOLMOD ships no CMake config on Debian 12.
find_path(CHOLMOD_INCLUDE_DIR cholmod.h PATH_SUFFIXES suitesparse REQUIRED)
find_library(CHOLMOD_LIBRARY cholmod REQUIRED)
find_library(SUITESPARSECONFIG_LIBRARY suitesparseconfig REQUIRED)
find_path(NANOFLANN_INCLUDE_DIR nanoflann.hpp REQUIRED)
# Spectra (libspectra-dev, header-only): the Laplace-Beltrami eigenfunctions of the spectral start.
find_path(SPECTRA_INCLUDE_DIR Spectra/SymEigsShiftSolver.h REQUIRED)

if (POINTMORPH_SANITIZE)
  add_compile_options(-fsanitize=address,undefined -fno-omit-frame-pointer -fno-sanitize-recover=all)
  add_link_options(-fsanitize=address,undefined)
endif ()

add_subdirectory(Core)

if (POINTMORPH_BUILD_PLUGIN)
  find_package(ParaView REQUIRED COMPONENTS RemotingCore RemotingServerManager)
  include(GNUInstallDirs)
  set(BUILD_SHARED_LIBS ON)
  # As ParaView's Examples/Plugins/ElevationFilter: the descriptor lives in Plugin/, where the build reads
  # it (ParaView builds a plugin from the folder holding its paraview.plugin, which cannot be the top-level
  # folder itself); the top-level paraview.plugin is a link to it.
  paraview_plugin_scan(
    PLUGIN_FILES "${CMAKE_CURRENT_SOURCE_DIR}/Plugin/paraview.plugin"
    PROVIDES_PLUGINS plugins
    REQUIRES_MODULES required_modules
    ENABLE_BY_DEFAULT ON)
  # The scan only lists the descriptor's REQUIRES_MODULES: check them here so that a ParaView built
  # without one fails at configure time with its name, not at link time.
  foreach (module IN LISTS required_modules)
    if (NOT TARGET "${module}")
      message(FATAL_ERROR "PointMorph: this ParaView lacks the module ${module} that Plugin/paraview.plugin "
        "requires; use a ParaView built with it, or configure with -DPOINTMORPH_BUILD_PLUGIN=OFF for Core only")
    endif ()
  endforeach ()
  # PARAVIEW_PLUGIN_SUBDIR (paraview-config.cmake) is the folder this ParaView looks for plugins in under
  # its library folder: paraview-<major>.<minor>/plugins.
  # The filter's help behind the GUI's "?" button: paraview_add_plugin turns the server-manager XML into
  # a Qt help file (xmlpatterns, then qhelpgenerator) and compiles it into the plugin. That needs Qt5
  # Help's CMake package (Debian: qttools5-dev) and a real xmlpatterns (qtxmlpatterns5-dev-tools; the
  # /usr/bin/xmlpatterns wrapper alone fails with "could not exec"). Without them, no help is built.
  find_package(Qt5 QUIET COMPONENTS Help)
  find_program(POINTMORPH_XMLPATTERNS NAMES xmlpatterns-qt5 xmlpatterns
    HINTS "${Qt5_DIR}/../../../bin" "${Qt5_DIR}/../../../libexec/qt5/bin" /usr/lib/qt5/bin NO_DEFAULT_PATH)
  if (Qt5Help_FOUND AND POINTMORPH_XMLPATTERNS)
    set(_pm_no_help OFF)
  else ()
    set(_pm_no_help ON)
    message(STATUS "PointMorph: no help for the \"?\" button (needs qttools5-dev and qtxmlpatterns5-dev-tools)")
  endif ()
  paraview_plugin_build(
    RUNTIME_DESTINATION "${CMAKE_INSTALL_BINDIR}"
    LIBRARY_DESTINATION "${CMAKE_INSTALL_LIBDIR}"
    LIBRARY_SUBDIRECTORY "${PARAVIEW_PLUGIN_SUBDIR}"
    PLUGINS ${plugins}
    DISABLE_XML_DOCUMENTATION ${_pm_no_help})
  # Where the plugin lands, for the scripts (.ci/setup.sh, Benchmarks/run.sh, render_morph.py): they read
  # this file instead of spelling the ParaView version in a path.
  file(GENERATE OUTPUT "${CMAKE_BINARY_DIR}/PointMorphPlugin.path" CONTENT "$<TARGET_FILE:PointMorph>\n")
endif ()

if (BUILD_TESTING)
  add_subdirectory(Testing)
endif ()
add_subdirectory(Benchmarks)
