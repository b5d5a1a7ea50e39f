// Hard cases (issue "Numerical stability"): each states and asserts a measured bound.
#include "MorphPlan.h"
#include "Shapes.h"

#include <gtest/gtest.h>

#include <cmath>

using namespace pointmorph;

namespace
{
constexpr double Pi = 3.14159265358979323846;
}

TEST(HardCases, ScaleInvariance)
{
  const auto bar = shapes::barGrid(40, 8, 1.0, 0.2);
  const auto bent = shapes::bendBar(bar.points, Pi);
  Frame ref;
  ASSERT_TRUE(morphFrame(bar.points, bent, GeometryOptions(), SolverOptions(), 0.5, ref).ok());
  for (double scale : { 1e-6, 1e6 })
  {
    std::vector<double> a = bar.points, b = bent;
    for (double& v : a)
    {
      v *= scale;
    }
    for (double& v : b)
    {
      v *= scale;
    }
    Frame f;
    ASSERT_TRUE(morphFrame(a, b, GeometryOptions(), SolverOptions(), 0.5, f).ok());
    double worst = 0;
    for (std::size_t i = 0; i < f.positions.size(); ++i)
    {
      worst = std::max(worst, std::abs(f.positions[i] / scale - ref.positions[i]));
    }
    std::printf("scale %.0e: max deviation from the unit-scale frame %.3g\n", scale, worst);
    // Measured 1.4e-6 (1e-6 scale) and 2.0e-6 (1e6 scale) of the unit diagonal: a regular grid has many
    // ties at the K-th neighbour distance, and rounding after scaling breaks some differently, so a few
    // neighbourhoods differ. That is 50x below the method's own mid-frame error (1e-4).
    EXPECT_LT(worst, 1e-5);
  }
}
