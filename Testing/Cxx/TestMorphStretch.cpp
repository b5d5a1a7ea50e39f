// A strip stretched by 1.2: 1.2 at t = 1, and at t = 0.5 sqrt(1.22) for the shell alone (metric
// interpolated linearly), between that and the fine level's linear 1.1 with it (Morph/FineLevel.h).
#include "MorphPlan.h"
#include "Shapes.h"

#include <gtest/gtest.h>

#include <cmath>
#include <cstdio>

using namespace pointmorph;

namespace
{
// Stretch of the centre region: distance between two interior points of the middle row over its rest length.
double stretch(const std::vector<double>& p, const shapes::Points& rest, int nx, int row)
{
  const int a = row * nx + nx / 4, b = row * nx + 3 * nx / 4;
  auto d = [&](const std::vector<double>& x) {
    return std::sqrt(std::pow(x[3 * a] - x[3 * b], 2) + std::pow(x[3 * a + 1] - x[3 * b + 1], 2) +
      std::pow(x[3 * a + 2] - x[3 * b + 2], 2));
  };
  return d(p) / d(rest);
}
} // namespace

TEST(MorphStretch, StripStretchedByOnePointTwo)
{
  const int nx = 40, ny = 8;
  const auto strip = shapes::barGrid(nx, ny, 1.0, 0.2);
  const auto target = shapes::stretchX(strip.points, 1.2);
  for (UpdateRule rule : { UpdateRule::Residual, UpdateRule::NaiveIncrement })
  {
    Status st;
    auto plan = MorphPlan::build(strip.points, GeometryOptions(), st);
    SolverOptions s;
    s.update = rule;
    s.fineLevel = false;
    ASSERT_TRUE(plan->setSolverOptions(s).ok());
    ASSERT_TRUE(plan->setTarget(target).ok());
    Frame end, mid;
    ASSERT_TRUE(plan->frame(1.0, end).ok());
    ASSERT_TRUE(plan->frame(0.5, mid).ok());
    const double s1 = stretch(end.positions, strip.points, nx, ny / 2);
    const double sm = stretch(mid.positions, strip.points, nx, ny / 2);
    std::printf("%s: stretch at t=1 %.7f (off by %.2g), at t=0.5 %.7f (sqrt(1.22) = %.7f, off by %.2g)\n",
      rule == UpdateRule::Residual ? "residual" : "naive increments", s1, s1 - 1.2, sm, std::sqrt(1.22),
      sm - std::sqrt(1.22));
    if (rule == UpdateRule::Residual)
    {
      // Measured: off by 9.1e-15 at t = 1 (the converged endpoint: round-off) and by 3.5e-7 at t = 0.5
      // (the mid-frame's discretisation and its two iterations per step).
      EXPECT_NEAR(s1, 1.2, 1e-12);
      EXPECT_NEAR(sm, std::sqrt(1.22), 4e-6);
    }
    else
    {
      // The paper's increments overshoot: the strain increments are applied to a stretched shape
      // (measured 3.5e-3 too long).
      EXPECT_GT(std::abs(s1 - 1.2), 1e-3);
    }
  }
  // With the fine level (the default): its edges take lengths linear in t (1.1 at t = 0.5) and its weak
  // pull to the shell's frame (sqrt(1.22)) keeps a little of the metric's. Measured 1.1011566 (1.1018296
  // with the pull 1e-2 of the median edge weight, FineAnchorWeight now 1e-4); the end stays exact.
  Status st;
  auto plan = MorphPlan::build(strip.points, GeometryOptions(), st);
  ASSERT_TRUE(plan->setTarget(target).ok());
  Frame end, mid;
  ASSERT_TRUE(plan->frame(1.0, end).ok());
  ASSERT_TRUE(plan->frame(0.5, mid).ok());
  const double sm = stretch(mid.positions, strip.points, nx, ny / 2);
  std::printf(
    "fine level: stretch at t=1 %.7f, at t=0.5 %.7f\n", stretch(end.positions, strip.points, nx, ny / 2), sm);
  EXPECT_NEAR(stretch(end.positions, strip.points, nx, ny / 2), 1.2, 1e-12);
  EXPECT_GT(sm, 1.1);
  EXPECT_LT(sm, std::sqrt(1.22));
  EXPECT_NEAR(sm, 1.1011566, 2e-4);
}
