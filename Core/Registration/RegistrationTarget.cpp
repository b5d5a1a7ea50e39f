// PointMorph Core, registration: the target as a point-sampled surface (kd-tree, normals, spacing,
// distance to the surface).
#include "Registration/RegistrationImpl.h"

#include "Geometry/Charts.h"
#include "Numerics/Parallel.h"

#include <algorithm>
#include <cmath>
#include <limits>
#include <string>

namespace pointmorph
{

double boundingDiagonal(const Points& points)
{
  if (points.empty())
  {
    return 0.0;
  }
  Eigen::Vector3d lo = points[0], hi = points[0];
  for (const auto& p : points)
  {
    lo = lo.cwiseMin(p);
    hi = hi.cwiseMax(p);
  }
  return (hi - lo).norm();
}

Points estimateNormals(const Points& points, const PointIndex& index, int k)
{
  Points normals(points.size(), Eigen::Vector3d::UnitZ());
  parallelFor(points.size(), 256, [&](std::size_t begin, std::size_t end) {
    std::vector<std::size_t> idx;
    std::vector<double> d2;
    for (std::size_t i = begin; i < end; ++i)
    {
      index.nearest(points[i], k, idx, d2);
      normals[i] = computeChart(points[i], points, idx).normal; // the morph's own PCA chart
    }
  });
  return normals;
}

Status makeTargetSurface(const Points& points, const std::vector<double>& normals, TargetSurface& out)
{
  out.points = points;
  out.diagonal = boundingDiagonal(points);
  out.index = std::make_unique<PointIndex>(out.points);
  if (!normals.empty())
  {
    out.normals.resize(points.size());
    out.oriented = true;
    for (std::size_t i = 0; i < points.size(); ++i)
    {
      const Eigen::Vector3d n(normals[3 * i], normals[3 * i + 1], normals[3 * i + 2]);
      const double len = n.norm();
      if (!(len > 0.0) || !std::isfinite(len))
      {
        return Status::invalid("target normal " + std::to_string(i) +
          " is zero or not finite: give finite non-zero normals, or none (they are then estimated)");
      }
      out.normals[i] = n / len;
    }
  }
  else
  {
    out.normals = estimateNormals(out.points, *out.index, 10);
    out.oriented = false;
  }
  out.spacing.assign(points.size(), 0.0);
  parallelFor(points.size(), 256, [&](std::size_t begin, std::size_t end) {
    std::vector<std::size_t> idx;
    std::vector<double> d2;
    for (std::size_t i = begin; i < end; ++i)
    {
      out.index->nearest(out.points[i], 7, idx, d2);
      out.spacing[i] = 0.5 * std::sqrt(d2.back());
    }
  });
  return Status::success();
}

std::size_t TargetSurface::nearest(const Eigen::Vector3d& p, double& squaredDistance) const
{
  std::vector<std::size_t> idx;
  std::vector<double> d2;
  index->nearest(p, 1, idx, d2);
  if (idx.empty())
  {
    // A query that is not finite (a degenerate rigid candidate's placement) has no nearest point: an
    // infinite distance, so that the candidate loses (read d2[0] of nothing before).
    squaredDistance = std::numeric_limits<double>::infinity();
    return 0;
  }
  squaredDistance = d2[0];
  return idx[0];
}

double TargetSurface::distance(const Eigen::Vector3d& p, std::size_t j) const
{
  const Eigen::Vector3d r = p - points[j];
  const double normal = r.dot(normals[j]);
  const double tangential = std::sqrt(std::max(0.0, r.squaredNorm() - normal * normal));
  const double beyond = std::max(0.0, tangential - spacing[j]);
  return std::sqrt(normal * normal + beyond * beyond);
}

} // namespace pointmorph
