// PointMorph Core: simulation nodes by hierarchical clustering (Pauly, Gross, Kobbelt 2002), placed by
// the source's shape alone or by the deformation's need.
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

/// How selectNodesByNeed() decides which cluster to split and when to stop.
struct NeedClustering
{
  /// A cluster's need is its point count m times (floor + its relative rigid-fit residual): with
  /// residual 0 (a part moving rigidly) the need is floor x m, so such parts are split by size, as the
  /// source's shape alone would split them, down to the density the floor buys.
  double floor = 1.0;
  /// Stop once every cluster's need is below this (points); 0 or less: stop at maxCount only.
  double stopBelow = 0.0;
  std::size_t minCount = 0; ///< split at least this many clusters whatever their need
  std::size_t maxCount = 0; ///< the budget: never more clusters than this (0: the point count)
};

/**
 * Nodes placed by need: the same splitting plane and representatives as selectNodesByClustering(), but
 * the cluster split next is the one with the largest need, m (floor + r / R): m its points, r the RMS
 * residual of the best rigid fit (Kabsch) of its points from source to target, R their RMS distance
 * from their centroid. r / R is 0 where a part moves rigidly, about the change of curvature times R
 * at a bend, the strain where it stretches. Deterministic (ties by cluster creation order). Returns
 * sorted indices.
 */
std::vector<std::size_t> selectNodesByNeed(const std::vector<Eigen::Vector3d>& source,
  const std::vector<Eigen::Vector3d>& target, const NeedClustering& rule);

} // namespace pointmorph
