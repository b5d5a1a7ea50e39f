// PointMorph Core: simulation nodes by hierarchical clustering (Pauly, Gross, Kobbelt 2002).
#pragma once

#include <Eigen/Core>

#include <cstddef>
#include <vector>

namespace pointmorph
{

/**
 * Choose `count` representative points: repeatedly split the largest cluster by the plane through its
 * centroid normal to its largest covariance eigenvector, then keep the point nearest each centroid.
 * Deterministic (ties by index). Returns sorted indices; all points if count >= points.size().
 * Written here because CGAL's implementation is GPL.
 */
std::vector<std::size_t> selectNodesByClustering(
  const std::vector<Eigen::Vector3d>& points, std::size_t count);

} // namespace pointmorph
