# VTK-free morph library. Never include a VTK header here. One static library per subsystem folder, each
# linking only the folders below it (a folder's README says what it may use):
#   Numerics <- Geometry <- Shell <- Morph, Registration
# The public headers (MorphPlan.h, MorphOptions.h, Registration.h, Status.h) stay at the root, where the
# filters include them; the folders include each other by path from here ("Geometry/Charts.h").
set(_pm_private_includes ${CHOLMOD_INCLUDE_DIR} ${NANOFLANN_INCLUDE_DIR} ${SPECTRA_INCLUDE_DIR})

function(pointmorph_core_library name)
  cmake_parse_arguments(PARSE_ARGV 1 arg "" "" "SOURCES;USES")
  add_library(${name} STATIC ${arg_SOURCES})
  target_include_directories(${name} PUBLIC ${CMAKE_CURRENT_SOURCE_DIR} PRIVATE ${_pm_private_includes})
  target_link_libraries(${name} PUBLIC Eigen3::Eigen Threads::Threads ${arg_USES})
  target_compile_options(${name} PRIVATE -Wall -Wextra)
endfunction()

pointmorph_core_library(PointMorphNumerics
  SOURCES Numerics/Parallel.cpp Numerics/SparseSystem.cpp Numerics/SparseCholesky.cpp)
target_link_libraries(PointMorphNumerics PRIVATE ${CHOLMOD_LIBRARY} ${SUITESPARSECONFIG_LIBRARY} ${CMAKE_DL_LIBS})

pointmorph_core_library(PointMorphGeometry
  SOURCES Geometry/Validation.cpp Geometry/Correspondence.cpp Geometry/NodeSampling.cpp
    Geometry/Neighborhoods.cpp Geometry/Charts.cpp Geometry/ShapeFunctions.cpp Geometry/SurfaceGeometry.cpp
    Geometry/RigidPlacement.cpp Geometry/DeformationMeasure.cpp Geometry/Spectral.cpp
  USES PointMorphNumerics)

pointmorph_core_library(PointMorphShell
  SOURCES Shell/ShellEnergy.cpp Shell/ShellSetup.cpp Shell/Surfels.cpp Shell/TargetForms.cpp Shell/Assembly.cpp
  USES PointMorphGeometry)

pointmorph_core_library(PointMorphMorph
  SOURCES Morph/PlanSetup.cpp Morph/Continuation.cpp Morph/StepControl.cpp Morph/ModelControl.cpp
    Morph/PathCaches.cpp Morph/FrameEvaluation.cpp Morph/FineLevel.cpp Morph/MorphPlan.cpp Morph/KeyframeTiming.cpp
  USES PointMorphShell)

pointmorph_core_library(PointMorphRegistration
  SOURCES Registration/Registration.cpp Registration/RegistrationTarget.cpp Registration/RegistrationRigid.cpp
    Registration/RegistrationNonrigid.cpp Registration/RegistrationFolds.cpp Registration/RegistrationSpectral.cpp Registration/RegistrationIntrinsic.cpp
  USES PointMorphShell)

# The whole of Core, as the filters, tests and benchmarks link it.
add_library(PointMorphCore INTERFACE)
target_link_libraries(PointMorphCore INTERFACE PointMorphMorph PointMorphRegistration)
