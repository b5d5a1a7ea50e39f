// A real pair with index correspondence: horse_ref -> horse-01 (../shared/data/horse).
#include "MorphPlan.h"
#include "MorphTesting.h"
#include "Shapes.h"

#include <gtest/gtest.h>

#include <cmath>

using namespace pointmorph;

TEST(MorphRealPair, HorseReferenceToPose01)
{
  shapes::Mesh src, tgt;
  POINTMORPH_REQUIRE_DATA(shapes::readObj(shapes::dataPath("horse/horse_ref.obj"), src) &&
      shapes::readObj(shapes::dataPath("horse/horse-01.obj"), tgt),
    "horse/horse_ref.obj and horse/horse-01.obj");
  ASSERT_EQ(src.points.size(), tgt.points.size());
  Status st;
  auto plan = MorphPlan::build(src.points, GeometryOptions(), st);
  ASSERT_TRUE(st.ok()) << st.message;
  ASSERT_TRUE(plan->setTarget(tgt.points).ok());
  Frame end, mid;
  ASSERT_TRUE(plan->frame(1.0, end).ok());
  ASSERT_TRUE(plan->frame(0.5, mid).ok());
  for (double v : end.positions)
  {
    ASSERT_TRUE(std::isfinite(v));
  }
  for (double v : mid.bendingEnergy)
  {
    ASSERT_TRUE(std::isfinite(v) && v >= 0.0);
  }
  const double diag = shapes::diagonal(src.points);
  double worst = 0, sum = 0;
  for (std::size_t i = 0; i < end.positions.size(); ++i)
  {
    worst = std::max(worst, std::abs(end.positions[i] - tgt.points[i]));
    sum += std::pow(end.positions[i] - tgt.points[i], 2);
  }
  const double rms = std::sqrt(sum / double(end.positions.size() / 3)) / diag;
  const double ours = shapes::edgeLengthDeviation(mid.positions, src.points, tgt.points, 0.5, src.edges);
  const auto blend = linearBlend(src.points, tgt.points, 0.5);
  const double theirs = shapes::edgeLengthDeviation(blend, src.points, tgt.points, 0.5, src.edges);
  std::printf("horse: nodes %zu, endpoint RMS %.3g (max %.3g) of diag; mean edge deviation at t=0.5: "
              "ours %.4f, blend %.4f\n",
    plan->statistics().nodes, rms, worst / diag, ours, theirs);
  // Measured: 2048 nodes; endpoint RMS 1.1e-15 of the diagonal (max 1.5e-15), at the round-off floor;
  // mean edge deviation at t = 0.5 0.0065 against 0.080 for the blend.
  EXPECT_LT(rms, morphtesting::ConvergedEndpoint);
  EXPECT_LT(worst / diag, morphtesting::ConvergedEndpoint);
  EXPECT_LT(ours, 0.02);
  EXPECT_GT(theirs, 5 * ours);
}
