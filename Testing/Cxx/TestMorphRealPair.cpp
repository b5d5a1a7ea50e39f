// A real pair with index correspondence: horse_ref -> horse-01 (../shared/data/horse).
#include "MorphPlan.h"
#include "MorphTesting.h"
#include "Shapes.h"

#include <gtest/gtest.h>

#include <cmath>

using namespace pointmorph;

namespace
{
// The plan of src -> tgt with the given geometry, its frame at t = 0.5 and its statistics.
void midFrame(const shapes::Mesh& src, const shapes::Mesh& tgt, const GeometryOptions& geometry, Frame& mid,
  PlanStatistics& stats)
{
  Status st;
  auto plan = MorphPlan::build(src.points, geometry, st);
  ASSERT_TRUE(st.ok()) << st.message;
  ASSERT_TRUE(plan->setTarget(tgt.points).ok());
  ASSERT_TRUE(plan->frame(0.5, mid).ok());
  stats = plan->statistics();
}
} // namespace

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

// More nodes must not make the in-between worse: with every point a node the supports would shrink to K
// points, and on the cat's uneven sampling the approximant followed the points' own roughness (the mean
// edge-length deviation at t = 0.5 was 1.15x the 2048 nodes', 0.00690 against 0.00601); a support now holds
// at least 40 points (measured 1.02x, 0.00613; 0.995x, 0.00592 against 0.00595, with the fine level's
// corrections 0.1 apart on the fixed model's path).
TEST(MorphRealPair, CatEveryPointANodeNoWorseThan2048Nodes)
{
  shapes::Mesh src, tgt;
  POINTMORPH_REQUIRE_DATA(shapes::readObj(shapes::dataPath("cat/cat-reference.obj"), src) &&
      shapes::readObj(shapes::dataPath("cat/cat-05.obj"), tgt),
    "cat/cat-reference.obj and cat/cat-05.obj");
  ASSERT_EQ(src.points.size(), tgt.points.size());
  double deviation[2] = { 0.0, 0.0 };
  int neighbours[2] = { 0, 0 };
  const std::size_t counts[2] = { 2048, src.points.size() / 3 };
  for (int k = 0; k < 2; ++k)
  {
    GeometryOptions geometry;
    geometry.numberOfNodes = counts[k];
    Frame mid;
    PlanStatistics stats;
    ASSERT_NO_FATAL_FAILURE(midFrame(src, tgt, geometry, mid, stats));
    deviation[k] = shapes::edgeLengthDeviation(mid.positions, src.points, tgt.points, 0.5, src.edges);
    neighbours[k] = stats.neighbors;
    EXPECT_EQ(stats.nodes, counts[k]);
  }
  std::printf("cat-05: mean edge deviation at t=0.5 with 2048 nodes (K %d) %.5f, every point (K %d) %.5f\n",
    neighbours[0], deviation[0], neighbours[1], deviation[1]);
  EXPECT_EQ(neighbours[0], GeometryOptions().neighborhoodSize);
  EXPECT_EQ(neighbours[1], 40); // 40 points a support
  EXPECT_LT(deviation[1], 1.04 * deviation[0]);
}

// The mesh's triangles (GeometryOptions::triangles, what the filter gives Core for polygons) let each
// triangle carry its own turn through the folds (Core/Morph/FineLevel.cpp, "The triangle term"): the
// in-between's dihedral angles come nearer the interpolated ones than the point graph alone brings them.
TEST(MorphRealPair, HorseTrianglesBendAsTheAnglesInterpolate)
{
  shapes::Mesh src, tgt;
  POINTMORPH_REQUIRE_DATA(shapes::readObj(shapes::dataPath("horse/horse_ref.obj"), src) &&
      shapes::readObj(shapes::dataPath("horse/horse-01.obj"), tgt),
    "horse/horse_ref.obj and horse/horse-01.obj");
  double bend[2] = { 0.0, 0.0 }, edge[2] = { 0.0, 0.0 };
  for (int k = 0; k < 2; ++k)
  {
    GeometryOptions geometry;
    if (k == 1)
    {
      geometry.triangles = shapes::triangleIds(src);
    }
    Frame mid;
    PlanStatistics stats;
    ASSERT_NO_FATAL_FAILURE(midFrame(src, tgt, geometry, mid, stats));
    bend[k] = shapes::dihedralDeviation(mid.positions, src.points, tgt.points, 0.5, src);
    edge[k] = shapes::edgeLengthDeviation(mid.positions, src.points, tgt.points, 0.5, src.edges);
  }
  std::printf("horse-01 at t = 0.5: mean dihedral error %.5f rad (points only) -> %.5f (triangles); mean "
              "edge deviation %.5f -> %.5f\n",
    bend[0], bend[1], edge[0], edge[1]);
  // Measured 0.00941 -> 0.00729 rad (0.77x) and 0.00319 -> 0.00395 (1.24x: still below ARAP-c's, as
  // Benchmarks/FIDELITY.md measures).
  EXPECT_LT(bend[1], 0.85 * bend[0]);
  EXPECT_LT(edge[1], 1.5 * edge[0]);
}
