#include "Geometry/SurfaceGeometry.h"

#include <Eigen/Dense>

#include <cmath>

namespace pointmorph
{

bool geometryFromJet(const ApproximantJet& jet, SurfaceGeometry& out, bool withChristoffel)
{
  out.position = jet.columns.col(0);
  out.a1 = jet.columns.col(1);
  out.a2 = jet.columns.col(2);
  out.x11 = jet.columns.col(3);
  out.x12 = jet.columns.col(4);
  out.x22 = jet.columns.col(5);
  const double g11 = out.a1.dot(out.a1), g12 = out.a1.dot(out.a2), g22 = out.a2.dot(out.a2);
  const Eigen::Vector3d c = out.a1.cross(out.a2);
  out.jacobian = c.norm();
  const double scale = std::sqrt(g11 * g22); // |a1| |a2|
  if (!(out.jacobian > 1e-12 * scale) || !(scale > 0.0))
  {
    out.normal = Eigen::Vector3d::UnitZ();
    return false;
  }
  out.normal = c / out.jacobian;
  out.g << g11, g12, g12, g22;
  const double b12 = out.x12.dot(out.normal);
  out.b << out.x11.dot(out.normal), b12, b12, out.x22.dot(out.normal);
  if (!withChristoffel)
  {
    return true;
  }
  const double det = g11 * g22 - g12 * g12;
  const double i11 = g22 / det, i12 = -g12 / det, i22 = g11 / det;
  const Eigen::Vector3d dual1 = i11 * out.a1 + i12 * out.a2;
  const Eigen::Vector3d dual2 = i12 * out.a1 + i22 * out.a2;
  const Eigen::Vector3d* dual[2] = { &dual1, &dual2 };
  for (int k = 0; k < 2; ++k)
  {
    const double c11 = dual[k]->dot(out.x11), c12 = dual[k]->dot(out.x12), c22 = dual[k]->dot(out.x22);
    out.gamma[k] << c11, c12, c12, c22;
  }
  return true;
}

namespace
{
template <class Scalar>
void jetOf(const Scalar* packed, const std::uint32_t* nodes, std::size_t K,
  const std::vector<Eigen::Vector3d>& x, ApproximantJet& out)
{
  // Sum relative to the first neighbour: the derivative weights sum to zero and the values to one, so this
  // is the same approximant, without the cancellation in sum_I phi_I,kl x_I when the surface lies far
  // from the origin (a unit bar moved by 1e10 ended 3.3 diagonals off its target; now 2.8e-6).
  const Eigen::Vector3d reference = K > 0 ? x[nodes[0]] : Eigen::Vector3d::Zero();
  Eigen::Vector3d p = Eigen::Vector3d::Zero(), a1 = p, a2 = p, x11 = p, x12 = p, x22 = p;
  for (std::size_t a = 0; a < K; ++a, packed += 6)
  {
    const Eigen::Vector3d xi = x[nodes[a]] - reference;
    p += double(packed[0]) * xi;
    a1 += double(packed[1]) * xi;
    a2 += double(packed[2]) * xi;
    x11 += double(packed[3]) * xi;
    x12 += double(packed[4]) * xi;
    x22 += double(packed[5]) * xi;
  }
  out.columns << p + reference, a1, a2, x11, x12, x22;
}
} // namespace

void evaluateJet(const double* packed, const std::uint32_t* nodes, std::size_t K,
  const std::vector<Eigen::Vector3d>& x, ApproximantJet& out)
{
  jetOf(packed, nodes, K, x, out);
}

void evaluateJet(const float* packed, const std::uint32_t* nodes, std::size_t K,
  const std::vector<Eigen::Vector3d>& x, ApproximantJet& out)
{
  jetOf(packed, nodes, K, x, out);
}

bool evaluateGeometry(const double* packed, const std::uint32_t* nodes, std::size_t K,
  const std::vector<Eigen::Vector3d>& x, SurfaceGeometry& out)
{
  ApproximantJet jet;
  evaluateJet(packed, nodes, K, x, jet);
  return geometryFromJet(jet, out);
}

void packShapeFunctions(const ShapeFunctions& sf, double* packed)
{
  for (std::size_t a = 0; a < sf.size(); ++a, packed += 6)
  {
    packed[0] = sf.phi[a];
    packed[1] = sf.d1[a];
    packed[2] = sf.d2[a];
    packed[3] = sf.d11[a];
    packed[4] = sf.d12[a];
    packed[5] = sf.d22[a];
  }
}

bool evaluateGeometry(const ShapeFunctions& sf, const std::vector<std::size_t>& neighbors,
  const std::vector<Eigen::Vector3d>& x, SurfaceGeometry& out)
{
  std::vector<double> packed(6 * sf.size());
  packShapeFunctions(sf, packed.data());
  std::vector<std::uint32_t> nodes(neighbors.begin(), neighbors.end());
  return evaluateGeometry(packed.data(), nodes.data(), nodes.size(), x, out);
}

double meanCurvature(const SurfaceGeometry& geometry)
{
  const Eigen::Matrix2d gi = geometry.g.inverse();
  return 0.5 * (gi.cwiseProduct(geometry.b)).sum();
}

} // namespace pointmorph
