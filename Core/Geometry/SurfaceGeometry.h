// PointMorph Core: differential geometry of the MLS approximant x(theta) = sum_I phi_I(theta) x_I.
#pragma once

#include "Geometry/ShapeFunctions.h"

#include <Eigen/Core>

#include <cstddef>
#include <cstdint>
#include <vector>

namespace pointmorph
{

/// First and second fundamental forms and Christoffel symbols at a chart origin.
struct SurfaceGeometry
{
  Eigen::Vector3d position = Eigen::Vector3d::Zero(); ///< sum_I phi_I x_I
  Eigen::Vector3d a1, a2;                             ///< tangents X_,1 and X_,2
  Eigen::Vector3d x11, x12, x22;                      ///< second derivatives X_,ij
  Eigen::Vector3d normal;                             ///< (a1 x a2) / J
  double jacobian = 0.0;                              ///< J = |a1 x a2|
  Eigen::Matrix2d g;                                  ///< metric g_ij = a_i . a_j
  Eigen::Matrix2d b;                                  ///< curvature b_ij = X_,ij . n
  /// Christoffel symbols of the second kind, gamma[k](i, j) = a^k . X_,ij (a^k = g^kl a_l)
  Eigen::Matrix2d gamma[2];
};

/// The approximant and its first and second derivatives at a chart origin: sum_I phi_I x_I,
/// sum_I phi_I,k x_I and sum_I phi_I,kl x_I. Linear in the node values x, so the jet of a linear
/// combination of configurations is the same combination of their jets (the frame cache uses this).
/// Columns: value, d1, d2, d11, d12, d22.
struct ApproximantJet
{
  Eigen::Matrix<double, 3, 6> columns;
};

/// The jet of node values x at one chart from packed coefficients (layout below), in double or (for the
/// surfels only frames read, GeometryOptions::singlePrecisionSurfels) single precision; summed in double.
void evaluateJet(const double* packed, const std::uint32_t* nodes, std::size_t K,
  const std::vector<Eigen::Vector3d>& x, ApproximantJet& out);
void evaluateJet(const float* packed, const std::uint32_t* nodes, std::size_t K,
  const std::vector<Eigen::Vector3d>& x, ApproximantJet& out);

/// Forms, normal and (unless withChristoffel is false: frames do not need them) Christoffel symbols from
/// a jet of node positions. Returns false if the tangents are degenerate (J ~ 0); the position is set
/// either way.
bool geometryFromJet(const ApproximantJet& jet, SurfaceGeometry& out, bool withChristoffel = true);

/// Geometry of the configuration x (node positions) at the origin of a chart whose shape functions
/// are `sf` over the nodes `neighbors`. Returns false if the tangents are degenerate (J ~ 0).
bool evaluateGeometry(const ShapeFunctions& sf, const std::vector<std::size_t>& neighbors,
  const std::vector<Eigen::Vector3d>& x, SurfaceGeometry& out);

/// The same from packed coefficients: for each of the K neighbours, six values
/// (phi, phi_,1, phi_,2, phi_,11, phi_,12, phi_,22) contiguous, and the neighbours' node indices.
/// The hot per-surfel loops use this layout (one contiguous stream instead of six vectors).
bool evaluateGeometry(const double* packed, const std::uint32_t* nodes, std::size_t K,
  const std::vector<Eigen::Vector3d>& x, SurfaceGeometry& out);

/// Pack shape functions in the layout above (writes 6 K values from `packed` on).
void packShapeFunctions(const ShapeFunctions& sf, double* packed);

/// Mean curvature H = (1/2) g^ij b_ij (sign follows the chart normal).
double meanCurvature(const SurfaceGeometry& geometry);

} // namespace pointmorph
