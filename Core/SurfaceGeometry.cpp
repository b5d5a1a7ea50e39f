#include "SurfaceGeometry.h"

#include <Eigen/Dense>

namespace pointmorph
{

bool evaluateGeometry(const ShapeFunctions& sf, const std::vector<std::size_t>& neighbors,
  const std::vector<Eigen::Vector3d>& x, SurfaceGeometry& out)
{
  out.position.setZero();
  out.a1.setZero();
  out.a2.setZero();
  out.x11.setZero();
  out.x12.setZero();
  out.x22.setZero();
  for (std::size_t a = 0; a < neighbors.size(); ++a)
  {
    const Eigen::Vector3d& xi = x[neighbors[a]];
    out.position += sf.phi[a] * xi;
    out.a1 += sf.d1[a] * xi;
    out.a2 += sf.d2[a] * xi;
    out.x11 += sf.d11[a] * xi;
    out.x12 += sf.d12[a] * xi;
    out.x22 += sf.d22[a] * xi;
  }
  const Eigen::Vector3d c = out.a1.cross(out.a2);
  out.jacobian = c.norm();
  const double scale = out.a1.norm() * out.a2.norm();
  if (!(out.jacobian > 1e-12 * scale) || !(scale > 0.0))
  {
    out.normal = Eigen::Vector3d::UnitZ();
    return false;
  }
  out.normal = c / out.jacobian;
  out.g << out.a1.dot(out.a1), out.a1.dot(out.a2), out.a1.dot(out.a2), out.a2.dot(out.a2);
  out.b << out.x11.dot(out.normal), out.x12.dot(out.normal), out.x12.dot(out.normal),
    out.x22.dot(out.normal);
  const Eigen::Matrix2d gi = out.g.inverse();
  const Eigen::Vector3d dual1 = gi(0, 0) * out.a1 + gi(0, 1) * out.a2;
  const Eigen::Vector3d dual2 = gi(1, 0) * out.a1 + gi(1, 1) * out.a2;
  const Eigen::Vector3d* dual[2] = { &dual1, &dual2 };
  for (int k = 0; k < 2; ++k)
  {
    const double g11 = dual[k]->dot(out.x11), g12 = dual[k]->dot(out.x12), g22 = dual[k]->dot(out.x22);
    out.gamma[k] << g11, g12, g12, g22;
  }
  return true;
}

double meanCurvature(const SurfaceGeometry& geometry)
{
  const Eigen::Matrix2d gi = geometry.g.inverse();
  return 0.5 * (gi.cwiseProduct(geometry.b)).sum();
}

} // namespace pointmorph
