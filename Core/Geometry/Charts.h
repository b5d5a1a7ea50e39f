// PointMorph Core: local tangent charts from PCA of a neighbourhood.
#pragma once

#include <Eigen/Core>

#include <cstddef>
#include <vector>

namespace pointmorph
{

/// Orthonormal frame at a chart origin; local coordinates theta = ((x - origin) . e1, (x - origin) . e2).
struct Chart
{
  Eigen::Vector3d origin = Eigen::Vector3d::Zero();
  Eigen::Vector3d e1 = Eigen::Vector3d::UnitX();
  Eigen::Vector3d e2 = Eigen::Vector3d::UnitY();
  Eigen::Vector3d normal = Eigen::Vector3d::UnitZ();

  Eigen::Vector2d local(const Eigen::Vector3d& x) const
  {
    const Eigen::Vector3d d = x - origin;
    return { d.dot(e1), d.dot(e2) };
  }
};

/// PCA chart at `origin` of the points[neighbors]: normal = smallest eigenvector, e1 = largest,
/// e2 = normal x e1 (right-handed). The normal's sign is arbitrary; the energy does not depend on it.
Chart computeChart(const Eigen::Vector3d& origin, const std::vector<Eigen::Vector3d>& points,
  const std::vector<std::size_t>& neighbors);

} // namespace pointmorph
