# vtkPointMorphFilter: converts vtkPointSet to plain arrays, calls PointMorph Core, converts back.
# Static (folded into the plugin .so). Core, Eigen and CHOLMOD are private: the wrapped header only
# forward-declares the Core state.
vtk_module_add_module(PointMorph::Filters
  FORCE_STATIC
  CLASSES vtkPointMorphFilter vtkPointCorrespondenceFilter)
vtk_module_link(PointMorph::Filters PRIVATE PointMorphCore)
