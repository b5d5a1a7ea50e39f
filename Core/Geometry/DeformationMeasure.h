// PointMorph Core: how a source -> target deformation strains the surface, measured on the points alone
// (no model): the automatic model's first decision (ModelControl.cpp).
#pragma once

#include <Eigen/Core>

#include <vector>

namespace pointmorph
{

/// What measureDeformation() finds: the change of metric and how far parts turn against each other.
struct DeformationMeasure
{
  /// Mean over the points of the mean |ln(l_T / l_S)| over the edges to their nearest neighbours in the
  /// source (l_S, l_T: the edge's length in source and target): 0 for an isometric deformation (rigid
  /// motion, pure bending), about the mean strain where the surface stretches or shrinks.
  double metricChange = 0.0;
  /// The median over the points of the same per-point mean: near metricChange where the surface
  /// stretches everywhere alike, far below it where the change is concentrated (joints).
  double metricMedian = 0.0;
  /// The 95th percentile over the points of the angle (radians) between the rotation that best fits each
  /// point's neighbourhood (Kabsch) and the rotation that best fits the whole: how far the path turns.
  double turn = 0.0;
};

/**
 * The deformation's metric change and turn (DeformationMeasure) over the `neighbours` nearest source
 * points of every point. Deterministic; independent of the thread count (each point's terms are its own,
 * summed in point order). Taken at up to 2048 points spread evenly over the point order, with
 * their neighbours among all points: O(n log n) for the kd-tree. Source and target have the same size,
 * corresponding by index.
 */
DeformationMeasure measureDeformation(
  const std::vector<Eigen::Vector3d>& source, const std::vector<Eigen::Vector3d>& target, int neighbours = 8);

} // namespace pointmorph
