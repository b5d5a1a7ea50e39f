# vtkPointMorphFilter: converts vtkPointSet to plain arrays, calls PointMorph Core, converts back.
# Static (folded into the plugin .so). Core, Eigen and CHOLMOD are private: the wrapped header only
# forward-declares the Core state. vtkPointMorphSelfIntersections (the self-intersection count) is a
# plain C++ helper, not a vtkObject: a private header, not wrapped.
vtk_module_add_module(PointMorph::Filters
  FORCE_STATIC
  CLASSES vtkPointMorphFilter
  SOURCES PointMorphPieces.cxx vtkPointMorphSelfIntersections.cxx
  PRIVATE_HEADERS PointMorphPieces.h vtkPointMorphSelfIntersections.h)
vtk_module_link(PointMorph::Filters PRIVATE PointMorphCore)
