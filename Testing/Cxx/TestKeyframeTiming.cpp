// The time warps of a keyframe series (Core/Morph/KeyframeTiming.h) on motions whose velocities are
// known: the warp's ends and its rate against centred differences, a velocity continuous through an
// interior keyframe where the motions before and after it are parallel (uniform and non-uniform
// times), rest at a keyframe where the motion reverses, monotone warps.
#include "Morph/KeyframeTiming.h"

#include <gtest/gtest.h>

#include <cmath>
#include <vector>

using namespace pointmorph;

TEST(KeyframeTiming, WarpEndsAndRate)
{
  const SegmentWarp w{ 1.7, 0.4 };
  EXPECT_EQ(w.at(0.0), 0.0);
  EXPECT_NEAR(w.at(1.0), 1.0, 1e-15);
  EXPECT_NEAR(w.rate(0.0), 1.7, 1e-15);
  EXPECT_NEAR(w.rate(1.0), 0.4, 1e-15);
  for (double u : { 0.1, 0.35, 0.5, 0.8 })
  {
    const double h = 1e-5;
    // A cubic: the centred difference is exact up to h^2 |w'''| / 6 and round-off (about 1e-11).
    EXPECT_NEAR(w.rate(u), (w.at(u + h) - w.at(u - h)) / (2 * h), 1e-9) << u;
  }
  const SegmentWarp uniform;
  for (double u : { 0.0, 0.25, 0.5, 1.0 })
  {
    EXPECT_NEAR(uniform.at(u), u, 1e-15);
  }
}

namespace
{
/// A scalar motion through keyframes theta_k at times tau_k, linear in each segment's own parameter
/// (as a strip's bend angle along its two-shape morph): its velocity per unit of s is the segment's
/// change. Returns the rate d theta / d tau on either side of interior keyframe j.
void rates(const std::vector<double>& tau, const std::vector<double>& theta, std::size_t j, double& left,
  double& right, std::vector<SegmentWarp>& warps)
{
  std::vector<double> durations;
  std::vector<std::vector<double>> a, b;
  for (std::size_t k = 0; k + 1 < tau.size(); ++k)
  {
    durations.push_back(tau[k + 1] - tau[k]);
    a.push_back({ theta[k + 1] - theta[k], 0.5 * (theta[k + 1] - theta[k]) }); // two "points"
    b.push_back(a.back());
  }
  warps = keyframeWarps(durations, a, b);
  left = (theta[j] - theta[j - 1]) * warps[j - 1].rate(1.0) / durations[j - 1];
  right = (theta[j + 1] - theta[j]) * warps[j].rate(0.0) / durations[j];
}
} // namespace

TEST(KeyframeTiming, ContinuousThroughAParallelKeyframe)
{
  // The strip of the issue: 0, 100, 120 degrees at 0, 1, 2. Uniform time turns at 100 then 20 degrees
  // per unit time; warped, both sides turn at the parabola's 60.
  std::vector<SegmentWarp> w;
  double left, right;
  rates({ 0.0, 1.0, 2.0 }, { 0.0, 100.0, 120.0 }, 1, left, right, w);
  EXPECT_NEAR(left, 60.0, 1e-12);
  EXPECT_NEAR(right, 60.0, 1e-12);
  // Non-uniform times (the parabola through (0, 0), (1.5, 100), (2, 120) has slope 46.7 at 1.5).
  rates({ 0.0, 1.5, 2.0 }, { 0.0, 100.0, 120.0 }, 1, left, right, w);
  EXPECT_NEAR(left, right, 1e-12);
  EXPECT_NEAR(left, (0.5 * 100.0 / 1.5 + 1.5 * 20.0 / 0.5) / 2.0, 1e-12);
  // Five keyframes, every interior one continuous.
  const std::vector<double> tau = { 0.0, 0.7, 1.5, 2.0, 3.2 }, theta = { 0.0, 40.0, 100.0, 130.0, 150.0 };
  for (std::size_t j = 1; j + 1 < tau.size(); ++j)
  {
    rates(tau, theta, j, left, right, w);
    EXPECT_NEAR(left, right, 1e-12 * std::abs(left)) << j;
  }
  for (const SegmentWarp& s : w)
  {
    EXPECT_LE(std::hypot(s.start, s.end), MaxWarpSlope + 1e-12);
    for (int i = 0; i < 100; ++i)
    {
      EXPECT_GE(s.rate(i / 99.0), -1e-12) << "the warp turns back";
    }
  }
}

TEST(KeyframeTiming, RestWhereTheMotionReverses)
{
  std::vector<SegmentWarp> w;
  double left, right;
  rates({ 0.0, 1.0, 2.0 }, { 0.0, 100.0, 30.0 }, 1, left, right, w);
  EXPECT_EQ(left, 0.0);
  EXPECT_EQ(right, 0.0);
}

TEST(KeyframeTiming, OneSegmentKeepsUniformTime)
{
  const auto w = keyframeWarps({ 2.0 }, { { 1.0, 2.0 } }, { { 1.0, 2.0 } });
  ASSERT_EQ(w.size(), 1u);
  EXPECT_EQ(w[0].start, 1.0);
  EXPECT_EQ(w[0].end, 1.0);
}
