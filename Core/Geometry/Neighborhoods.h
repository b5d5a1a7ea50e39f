// PointMorph Core: k-nearest-neighbour queries on a static point set (nanoflann kd-tree).
#pragma once

#include <Eigen/Core>

#include <cstddef>
#include <memory>
#include <vector>

namespace pointmorph
{

/**
 * @class PointIndex
 * @brief kd-tree over a fixed set of 3D points; thread-safe queries after construction.
 *
 * Ties are broken by index so results never depend on thread count or query order.
 */
class PointIndex
{
public:
  explicit PointIndex(const std::vector<Eigen::Vector3d>& points);
  ~PointIndex();
  PointIndex(const PointIndex&) = delete;
  PointIndex& operator=(const PointIndex&) = delete;

  /// The k nearest points to q (k clamped to the point count), nearest first, and their squared distances.
  void nearest(const Eigen::Vector3d& q, int k, std::vector<std::size_t>& indices,
    std::vector<double>& squaredDistances) const;

  /// The distance to the k-th nearest point (k clamped to the point count; 0 for an empty set): no tie
  /// to break, so no more than k are asked and nothing is sorted.
  double kthDistance(const Eigen::Vector3d& q, int k) const;

private:
  struct Tree;
  std::unique_ptr<Tree> Impl;
};

/**
 * Every point's k nearest other points (itself left out), nearest first (ties by index), in a flat
 * n x k array, with their squared distances; where there are fewer than k others the rest is the point
 * itself at distance 0. In parallel; the result does not depend on the thread count.
 */
void nearestOthers(const std::vector<Eigen::Vector3d>& points, int k, std::vector<std::size_t>& indices,
  std::vector<double>& squaredDistances);

} // namespace pointmorph
