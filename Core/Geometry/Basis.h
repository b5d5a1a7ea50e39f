// PointMorph Core, Geometry: the polynomial bases of the moving least squares shape functions. Its own
// header so that the shape functions need none of the morph's options (MorphOptions.h includes it).
#pragma once

namespace pointmorph
{

/// Polynomial basis of the moving least squares approximant.
enum class Basis
{
  Linear,   ///< the paper's (1, x, y): cannot carry bending; kept to show it is worse
  Quadratic ///< (1, x, y, x^2, xy, y^2) in scaled coordinates: the default
};

} // namespace pointmorph
