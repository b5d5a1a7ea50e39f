// Geometry from the MLS approximant: sphere curvature and normals, cylinder interior and boundary.
#include "Geometry/Charts.h"
#include "Geometry/Neighborhoods.h"
#include "Geometry/ShapeFunctions.h"
#include "Shapes.h"
#include "Geometry/SurfaceGeometry.h"

#include <Eigen/Dense>
#include <gtest/gtest.h>

#include <cmath>
#include <cstdio>

using namespace pointmorph;

namespace
{
// MLS geometry at every point of a cloud, each point a chart origin with its K nearest neighbours.
std::vector<SurfaceGeometry> measure(const shapes::Points& xyz, int K, Basis basis = Basis::Quadratic)
{
  std::vector<Eigen::Vector3d> p(xyz.size() / 3);
  for (std::size_t i = 0; i < p.size(); ++i)
  {
    p[i] = Eigen::Vector3d(xyz[3 * i], xyz[3 * i + 1], xyz[3 * i + 2]);
  }
  PointIndex index(p);
  std::vector<SurfaceGeometry> out(p.size());
  for (std::size_t q = 0; q < p.size(); ++q)
  {
    std::vector<std::size_t> nb;
    std::vector<double> d2;
    index.nearest(p[q], K, nb, d2);
    const Chart chart = computeChart(p[q], p, nb);
    std::vector<Eigen::Vector2d> local;
    for (std::size_t i : nb)
    {
      local.push_back(chart.local(p[i]));
    }
    ShapeFunctions sf;
    shapeFunctionsWithSupportGuard(
      local, 1.05 * std::sqrt(d2.back()), Eigen::Vector2d::Zero(), basis, 1e6, sf);
    EXPECT_TRUE(evaluateGeometry(sf, nb, p, out[q]));
  }
  return out;
}

double gaussCurvature(const SurfaceGeometry& g)
{
  return (g.g.inverse() * g.b).determinant();
}
} // namespace

TEST(SurfaceGeometry, UnitSphereCurvatureAndNormals)
{
  const auto xyz = shapes::sphere(1.0, 0.1);
  for (int K : { 20, 24, 30 })
  {
    const auto geometry = measure(xyz, K);
    double maxH = 0, maxKg = 0, maxAngle = 0;
    for (std::size_t q = 0; q < geometry.size(); ++q)
    {
      const SurfaceGeometry& g = geometry[q];
      const Eigen::Vector3d radial = Eigen::Vector3d(xyz[3 * q], xyz[3 * q + 1], xyz[3 * q + 2]).normalized();
      const double sign = g.normal.dot(radial) > 0 ? 1.0 : -1.0;
      // Outward normal: b = X_,ij . n with X_,ij pointing inward gives H = -1 for the unit sphere.
      maxH = std::max(maxH, std::abs(-sign * meanCurvature(g) - 1.0));
      maxKg = std::max(maxKg, std::abs(gaussCurvature(g) - 1.0));
      const double c = std::min(1.0, std::abs(g.normal.dot(radial)));
      maxAngle = std::max(maxAngle, std::acos(c) * 180.0 / 3.14159265358979323846);
    }
    std::printf(
      "sphere K=%d: max |H-1| %.3g, max |Kg-1| %.3g, max normal error %.3g deg\n", K, maxH, maxKg, maxAngle);
    EXPECT_LT(maxH, 0.01);
    EXPECT_LT(maxKg, 0.03);
    EXPECT_LT(maxAngle, 0.1);
  }
}

TEST(SurfaceGeometry, CylinderInteriorAndBoundary)
{
  const double R = 0.5, height = 1.0, h = 0.05;
  const auto xyz = shapes::cylinder(R, height, h);
  const auto geometry = measure(xyz, 24);
  double interiorH = 0, interiorK = 0, boundaryH = 0;
  for (std::size_t q = 0; q < geometry.size(); ++q)
  {
    const double z = xyz[3 * q + 2];
    const double eH =
      std::abs(std::abs(meanCurvature(geometry[q])) - 1.0 / (2.0 * R)) * 2.0 * R; // rel. to 1/(2R)
    const double eK = std::abs(gaussCurvature(geometry[q])) * R * R;              // rel. to 1/R^2
    if (std::abs(z) < 0.5 * height - 3 * h)
    {
      interiorH = std::max(interiorH, eH);
      interiorK = std::max(interiorK, eK);
    }
    else
    {
      boundaryH = std::max(boundaryH, eH);
    }
  }
  std::printf("cylinder: interior |H| rel err %.3g, |Kg| R^2 %.3g; boundary |H| rel err %.3g\n", interiorH,
    interiorK, boundaryH);
  EXPECT_LT(interiorH, 0.01);
  EXPECT_LT(interiorK, 0.01);
  // One-sided supports at the rim: measured 0.9%, three times the interior error.
  EXPECT_LT(boundaryH, 0.03);
}
