# vtkPointMorphFilter: converts vtkPointSet to plain arrays, calls PointMorph Core, converts back.
# Static (folded into the plugin .so). Core, Eigen and CHOLMOD are private: the wrapped header only
# forward-declares the Core state.
vtk_module_add_module(PointMorph::Filters
  FORCE_STATIC
  CLASSES vtkPointMorphFilter
  SOURCES PointMorphPieces.cxx
  PRIVATE_HEADERS PointMorphPieces.h)
vtk_module_link(PointMorph::Filters PRIVATE PointMorphCore)
