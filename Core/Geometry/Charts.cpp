#include "Geometry/Charts.h"

#include <Eigen/Eigenvalues>

namespace pointmorph
{

Chart computeChart(const Eigen::Vector3d& origin, const std::vector<Eigen::Vector3d>& points,
  const std::vector<std::size_t>& neighbors)
{
  Chart chart;
  chart.origin = origin;
  Eigen::Vector3d mean = Eigen::Vector3d::Zero();
  for (std::size_t i : neighbors)
  {
    mean += points[i];
  }
  mean /= double(neighbors.size());
  Eigen::Matrix3d cov = Eigen::Matrix3d::Zero();
  for (std::size_t i : neighbors)
  {
    const Eigen::Vector3d d = points[i] - mean;
    cov += d * d.transpose();
  }
  Eigen::SelfAdjointEigenSolver<Eigen::Matrix3d> eig(cov);
  chart.normal = eig.eigenvectors().col(0).normalized();
  chart.e1 = eig.eigenvectors().col(2).normalized();
  chart.e2 = chart.normal.cross(chart.e1).normalized();
  return chart;
}

} // namespace pointmorph
