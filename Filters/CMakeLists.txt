# vtkPointMorphFilter: converts vtkPointSet to plain arrays, calls PointMorph Core, converts back.
# Static (folded into the plugin .so). Core, Eigen and CHOLMOD are private: the wrapped header only
# forward-declares the Core state. vtkPointCorrespondenceFilter wraps Core's registerSurfaces the same
# way. vtkPointMorphSelfIntersections (the self-intersection count), PointMorphMesh (points, cells, triangles,
# normals of an input) and PointMorphPieces (the whole of an input distributed over MPI processes) are
# plain C++ helpers, not vtkObjects: private, not wrapped; so are the filter's own helpers, each in a file
# named for what it does (PointMorphArrays: Core arrays as VTK arrays and field data; PointMorphInputStamp:
# what identifies an input's state; PointMorphProgress: Core's progress as the algorithm's), its private
# state (vtkPointMorphFilterInternals.h) and its input and output stages (vtkPointMorphFilterInputs.cxx,
# vtkPointMorphFilterOutput.cxx).
vtk_module_add_module(PointMorph::Filters
  FORCE_STATIC
  CLASSES vtkPointMorphFilter vtkPointCorrespondenceFilter vtkPhysicalTemporalInterpolator
  SOURCES vtkPointMorphFilterInputs.cxx vtkPointMorphFilterOutput.cxx PointMorphArrays.cxx PointMorphMesh.cxx
    PointMorphPieces.cxx vtkPointMorphSelfIntersections.cxx
  PRIVATE_HEADERS vtkPointMorphFilterInternals.h PointMorphArrays.h PointMorphInputStamp.h PointMorphProgress.h
    PointMorphMesh.h PointMorphPieces.h vtkPointMorphSelfIntersections.h)
vtk_module_link(PointMorph::Filters PRIVATE PointMorphCore)
