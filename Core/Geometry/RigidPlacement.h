// PointMorph Core: rigid alignment (Kabsch) and interpolation of rigid motions (slerp).
#pragma once

#include "Numerics/Reduction.h"

#include <Eigen/Core>
#include <Eigen/Geometry>

#include <vector>

namespace pointmorph
{

/// x -> R (x - from) + to: rotation about a centre `from`, then the centre moved to `to`.
struct RigidMotion
{
  Eigen::Matrix3d rotation = Eigen::Matrix3d::Identity();
  Eigen::Vector3d from = Eigen::Vector3d::Zero();
  Eigen::Vector3d to = Eigen::Vector3d::Zero();
  Eigen::Vector3d apply(const Eigen::Vector3d& x) const { return rotation * (x - from) + to; }
};

/// Weighted centroid (empty weights = uniform). With reduce, of the points of all processes (each
/// process passes its own; the sums are reduced).
Eigen::Vector3d weightedCentroid(const std::vector<Eigen::Vector3d>& points,
  const std::vector<double>& weights = {}, const ReduceCallback* reduce = nullptr);

/// Weighted Kabsch: the proper rotation and translation that best map a onto b (points with zero
/// weight ignored; empty weights = uniform). Reflections are excluded. With reduce, of the points of all
/// processes: two reductions (the centroids, then the covariance about them), so that the result is
/// the one-process result up to the order of the sums.
RigidMotion kabsch(const std::vector<Eigen::Vector3d>& a, const std::vector<Eigen::Vector3d>& b,
  const std::vector<double>& weights = {}, const ReduceCallback* reduce = nullptr);

/// Interpolate the identity (t = 0) and `m` (t = 1): rotation by quaternion slerp, centre linearly.
RigidMotion interpolate(const RigidMotion& m, double t);

/// Weighted RMS of |R a + c - b| after the motion.
double rmsAfter(const RigidMotion& m, const std::vector<Eigen::Vector3d>& a,
  const std::vector<Eigen::Vector3d>& b, const std::vector<double>& weights = {},
  const ReduceCallback* reduce = nullptr);

} // namespace pointmorph
