// Nodes placed by need (issue 10): the clustering follows the deformation, the plan chooses its nodes at
// setTarget, keeps them when a new target asks for the same, and gives the same frames on any thread count.
#include "MorphPlan.h"
#include "MorphTesting.h"
#include "Geometry/NodeSampling.h"
#include "Numerics/Parallel.h"
#include "Shapes.h"

#include <Eigen/Geometry>
#include <gtest/gtest.h>

#include <cmath>
#include <cstdio>
#include <limits>
#include <string>

using namespace pointmorph;

namespace
{
std::vector<Eigen::Vector3d> toVectors(const shapes::Points& p)
{
  std::vector<Eigen::Vector3d> v(p.size() / 3);
  for (std::size_t i = 0; i < v.size(); ++i)
  {
    v[i] = Eigen::Vector3d(p[3 * i], p[3 * i + 1], p[3 * i + 2]);
  }
  return v;
}

shapes::Points rigidlyMoved(const shapes::Points& p)
{
  const Eigen::Matrix3d R = Eigen::AngleAxisd(0.7, Eigen::Vector3d(1, 2, 3).normalized()).toRotationMatrix();
  shapes::Points out(p.size());
  for (std::size_t i = 0; i < p.size() / 3; ++i)
  {
    const Eigen::Vector3d x =
      R * Eigen::Vector3d(p[3 * i], p[3 * i + 1], p[3 * i + 2]) + Eigen::Vector3d(1, -2, 3);
    for (int c = 0; c < 3; ++c)
    {
      out[3 * i + c] = x[c];
    }
  }
  return out;
}

GeometryOptions byNeed()
{
  GeometryOptions g;
  g.placement = NodePlacement::Need;
  return g;
}
} // namespace

// A rigid motion has no need anywhere: every cluster is split by size until it has fewer than
// stopBelow / floor points, so the count is set by the floor alone, the same as for the identity.
TEST(NodesByNeed, RigidMotionKeepsTheFloorDensity)
{
  const shapes::MorphCase c = shapes::partialBendCase();
  const auto source = toVectors(c.source.points);
  NeedClustering rule;
  rule.floor = 1.0;
  rule.stopBelow = 40.0; // clusters of at most 40 of the 4000 points
  const auto moved = selectNodesByNeed(source, toVectors(rigidlyMoved(c.source.points)), rule);
  const auto still = selectNodesByNeed(source, source, rule);
  std::printf("rigid motion: %zu nodes, identity: %zu\n", moved.size(), still.size());
  // Halving clusters of more than 40 points leaves between 4000 / 40 and 4000 / 20 of them (the planes
  // through the centroids split a grid's clusters near halves).
  EXPECT_GE(moved.size(), 100u);
  EXPECT_LE(moved.size(), 200u);
  EXPECT_EQ(moved.size(), still.size());
  EXPECT_EQ(moved, selectNodesByNeed(source, toVectors(rigidlyMoved(c.source.points)), rule));
}

// The partial bend: the last quarter of the strip bends, the rest stays. The nodes go to the bend.
TEST(NodesByNeed, TheBendGetsTheNodes)
{
  const shapes::MorphCase c = shapes::partialBendCase();
  const auto source = toVectors(c.source.points);
  auto shareInBend = [&](double floor) {
    NeedClustering rule;
    rule.floor = floor;
    rule.minCount = rule.maxCount = 256;
    const auto nodes = selectNodesByNeed(source, toVectors(c.target), rule);
    EXPECT_EQ(nodes.size(), 256u);
    std::size_t inBend = 0;
    for (std::size_t i : nodes)
    {
      inBend += source[i].x() > c.barBendStart ? 1 : 0;
    }
    const double share = double(inBend) / double(nodes.size());
    std::printf(
      "floor %g: share of the nodes in the bending quarter %.3f (of the area: 0.25)\n", floor, share);
    return share;
  };
  // With the default floor 1 the relative rigid-fit residual of a 16-point cluster in the bend (about
  // its radius times the curvature 4 pi over 3, ~0.05) hardly weighs against the floor: the shape's
  // share (measured 0.250). A small floor lets the need decide (measured 0.977); the still part keeps a
  // few nodes.
  const double byDefault = shareInBend(1.0), small = shareInBend(1e-4);
  EXPECT_GE(byDefault, 0.2);
  EXPECT_LT(byDefault, 0.35);
  EXPECT_GT(small, 0.9);
  EXPECT_LT(small, 0.995);
}

TEST(NodesByNeed, PartialBendMorph)
{
  const shapes::MorphCase c = shapes::partialBendCase();
  const double diag = shapes::diagonal(c.source.points);
  Status status;
  auto plan = MorphPlan::build(c.source.points, byNeed(), status);
  ASSERT_TRUE(plan) << status.message;
  EXPECT_TRUE(plan->nodeIndices().empty()); // chosen with the target
  // The flat strip's normals: +z; they must survive the model's rebuild at setTarget.
  std::vector<double> up(c.source.points.size(), 0.0);
  for (std::size_t i = 2; i < up.size(); i += 3)
  {
    up[i] = 1.0;
  }
  ASSERT_TRUE(plan->setReferenceNormals(up));
  ASSERT_TRUE(plan->setTarget(c.target));
  const std::vector<std::size_t> nodes = plan->nodeIndices();
  std::printf("nodes by need: %zu of %zu points\n", nodes.size(), c.source.points.size() / 3);
  EXPECT_GT(nodes.size(), 100u);
  EXPECT_LT(nodes.size(), 600u);
  Frame start, mid, end;
  ASSERT_TRUE(plan->frame(0.0, start));
  ASSERT_TRUE(plan->frame(0.5, mid));
  ASSERT_TRUE(plan->frame(1.0, end));
  double minUp = 1.0;
  for (std::size_t i = 2; i < start.normals.size(); i += 3)
  {
    minUp = std::min(minUp, start.normals[i]);
  }
  EXPECT_GT(minUp, 0.99);
  const double arc = shapes::rmsAfterAlignment(mid.positions,
                       shapes::bendBarEnd(c.source.points, c.barBendStart, 0.5 * c.barCurvature)) /
    diag;
  const double endpoint = shapes::inPlaceRms(end.positions, c.target) / diag;
  std::printf("t = 0.5 arc error %.3g, endpoint %.3g (of the diagonal), min normal z at t = 0 %.4f\n", arc,
    endpoint, minUp);
  EXPECT_LT(arc, 5e-4); // measured 1.1e-4, as the fixed 2048-node model
  EXPECT_LT(endpoint, morphtesting::ConvergedEndpoint);

  // The same target again asks for the same nodes: the model and its frames stay.
  ASSERT_TRUE(plan->setTarget(c.target));
  EXPECT_EQ(plan->nodeIndices(), nodes);
  Frame again;
  ASSERT_TRUE(plan->frame(0.5, again));
  EXPECT_EQ(again.positions, mid.positions);

  // A rigid motion asks for the floor's nodes only, and lands on its target.
  const shapes::Points moved = rigidlyMoved(c.source.points);
  ASSERT_TRUE(plan->setTarget(moved));
  EXPECT_NE(plan->nodeIndices(), nodes);
  ASSERT_TRUE(plan->frame(1.0, end));
  EXPECT_LT(shapes::inPlaceRms(end.positions, moved) / diag, morphtesting::ConvergedEndpoint);
}

// Cancelled while the model is built at setTarget: the next setTarget builds it whole, as a fresh plan.
TEST(NodesByNeed, CancelledModelIsRebuilt)
{
  const shapes::MorphCase c = shapes::partialBendCase(100, 10);
  Status status;
  auto fresh = MorphPlan::build(c.source.points, byNeed(), status);
  ASSERT_TRUE(fresh) << status.message;
  ASSERT_TRUE(fresh->setTarget(c.target));
  Frame want;
  ASSERT_TRUE(fresh->frame(0.37, want));

  auto plan = MorphPlan::build(c.source.points, byNeed(), status);
  ASSERT_TRUE(plan) << status.message;
  const Status cancelled = plan->setTarget(
    c.target, [](double, const char* stage) { return std::string(stage) != "shape functions"; });
  EXPECT_FALSE(cancelled);
  EXPECT_FALSE(plan->hasTarget());
  EXPECT_TRUE(plan->nodeIndices().empty());
  ASSERT_TRUE(plan->setTarget(c.target));
  EXPECT_EQ(plan->nodeIndices(), fresh->nodeIndices());
  Frame f;
  ASSERT_TRUE(plan->frame(0.37, f));
  EXPECT_EQ(f.positions, want.positions);
}

TEST(NodesByNeed, SameFramesOnAnyThreadCount)
{
  const shapes::MorphCase c = shapes::partialBendCase(100, 10);
  std::vector<double> reference;
  for (int threads : { 1, 2, 1 })
  {
    setThreadCount(threads);
    Status status;
    auto plan = MorphPlan::build(c.source.points, byNeed(), status);
    ASSERT_TRUE(plan) << status.message;
    ASSERT_TRUE(plan->setTarget(c.target));
    Frame f;
    ASSERT_TRUE(plan->frame(0.37, f));
    if (reference.empty())
    {
      reference = f.positions;
    }
    EXPECT_EQ(f.positions, reference) << threads << " threads";
  }
  setThreadCount(0);
}

TEST(NodesByNeed, BadOptionsAreClearErrors)
{
  const shapes::MorphCase c = shapes::partialBendCase(40, 8);
  for (double floor : { 0.0, -1.0, std::numeric_limits<double>::quiet_NaN() })
  {
    GeometryOptions g = byNeed();
    g.needFloor = floor;
    Status status;
    EXPECT_FALSE(MorphPlan::build(c.source.points, g, status));
    EXPECT_NE(status.message.find("need floor"), std::string::npos) << status.message;
  }
  for (double stop : { -1e-3, 2.0, std::numeric_limits<double>::quiet_NaN() })
  {
    GeometryOptions g = byNeed();
    g.needStop = stop;
    Status status;
    EXPECT_FALSE(MorphPlan::build(c.source.points, g, status));
    EXPECT_NE(status.message.find("need stop"), std::string::npos) << status.message;
  }
}
