# VTK-free morph library. Never include a VTK header here.
add_library(PointMorphCore STATIC
  Validation.cpp
  Correspondence.cpp
  NodeSampling.cpp
  Neighborhoods.cpp
  Charts.cpp
  ShapeFunctions.cpp
  SurfaceGeometry.cpp
  SparseSystem.cpp
  RigidPlacement.cpp
  Parallel.cpp
  ShellEnergy.cpp
  PlanSetup.cpp
  Surfels.cpp
  TargetForms.cpp
  Assembly.cpp
  Continuation.cpp
  StepControl.cpp
  ModelControl.cpp
  DeformationMeasure.cpp
  PathCaches.cpp
  FrameEvaluation.cpp
  MorphPlan.cpp
  Registration.cpp
  RegistrationTarget.cpp
  RegistrationRigid.cpp
  RegistrationNonrigid.cpp
  RegistrationFolds.cpp
  RegistrationSpectral.cpp
  Spectral.cpp)
target_include_directories(PointMorphCore
  PUBLIC ${CMAKE_CURRENT_SOURCE_DIR}
  PRIVATE ${CHOLMOD_INCLUDE_DIR} ${NANOFLANN_INCLUDE_DIR} ${SPECTRA_INCLUDE_DIR})
target_link_libraries(PointMorphCore
  PUBLIC Eigen3::Eigen Threads::Threads
  PRIVATE ${CHOLMOD_LIBRARY} ${SUITESPARSECONFIG_LIBRARY} ${CMAKE_DL_LIBS})
target_compile_options(PointMorphCore PRIVATE -Wall -Wextra)
