// Bad input: a clear error naming the problem and the fix, no crash, inputs untouched.
#include "MorphPlan.h"
#include "Shapes.h"

#include <gtest/gtest.h>

#include <cmath>
#include <limits>

using namespace pointmorph;

namespace
{
void expectBuildError(const std::vector<double>& src, const GeometryOptions& g, const char* words)
{
  const std::vector<double> copy = src;
  Status st;
  auto plan = MorphPlan::build(src, g, st);
  EXPECT_EQ(plan, nullptr);
  EXPECT_FALSE(st.ok());
  EXPECT_EQ(st.code, Status::Code::InvalidInput);
  EXPECT_NE(st.message.find(words), std::string::npos) << st.message;
  EXPECT_EQ(src.size(), copy.size());
  for (std::size_t i = 0; i < src.size(); ++i)
  {
    if (std::isfinite(copy[i]))
    {
      EXPECT_EQ(src[i], copy[i]);
    }
  }
}
} // namespace

TEST(Validation, SourceErrors)
{
  const auto bar = shapes::barGrid(20, 6, 1.0, 0.2);
  GeometryOptions g;
  expectBuildError({}, g, "no points");
  expectBuildError({ 1.0, 2.0 }, g, "multiple of 3");
  auto nan = bar.points;
  nan[7] = std::numeric_limits<double>::quiet_NaN();
  expectBuildError(nan, g, "non-finite");
  auto inf = bar.points;
  inf[0] = std::numeric_limits<double>::infinity();
  expectBuildError(inf, g, "non-finite");
  // Fewer points than the neighbourhood.
  expectBuildError(shapes::barGrid(4, 4, 1.0, 1.0).points, g, "fewer than NeighborhoodSize");
  // All on a line; a single point repeated.
  std::vector<double> line;
  for (int i = 0; i < 100; ++i)
  {
    line.insert(line.end(), { 0.1 * i, 0.2 * i, -0.05 * i });
  }
  expectBuildError(line, g, "line");
  std::vector<double> single;
  for (int i = 0; i < 100; ++i)
  {
    single.insert(single.end(), { 1.0, 1.0, 1.0 });
  }
  expectBuildError(single, g, "single point");
  // Neighbourhood smaller than the basis needs.
  GeometryOptions small;
  small.neighborhoodSize = 5;
  expectBuildError(bar.points, small, "basis");
  GeometryOptions fewNodes;
  fewNodes.numberOfNodes = 10;
  expectBuildError(bar.points, fewNodes, "NumberOfNodes");
}

TEST(Validation, TargetAndSolverErrors)
{
  const auto bar = shapes::barGrid(20, 6, 1.0, 0.2);
  Status st;
  auto plan = MorphPlan::build(bar.points, GeometryOptions(), st);
  ASSERT_TRUE(plan);
  std::vector<double> shorter(bar.points.begin(), bar.points.end() - 3);
  Status t = plan->setTarget(shorter);
  EXPECT_FALSE(t.ok());
  EXPECT_NE(t.message.find("same number of points"), std::string::npos) << t.message;
  auto nan = bar.points;
  nan[4] = std::nan("");
  EXPECT_FALSE(plan->setTarget(nan).ok());
  Frame f;
  EXPECT_FALSE(plan->frame(0.5, f).ok()) << "no target yet";

  SolverOptions s;
  s.material.youngsModulus = 0.0;
  EXPECT_NE(plan->setSolverOptions(s).message.find("YoungsModulus"), std::string::npos);
  s = SolverOptions();
  s.material.poissonRatio = 0.5;
  EXPECT_NE(plan->setSolverOptions(s).message.find("PoissonRatio"), std::string::npos);
  s.material.poissonRatio = -1.0;
  EXPECT_FALSE(plan->setSolverOptions(s).ok());
  s = SolverOptions();
  s.incrementalSteps = 0;
  EXPECT_NE(plan->setSolverOptions(s).message.find("IncrementalSteps"), std::string::npos);
  s = SolverOptions();
  s.material.thickness = -1.0;
  EXPECT_NE(plan->setSolverOptions(s).message.find("Thickness"), std::string::npos);
  s = SolverOptions();
  s.anchors.assign(5, 1);
  EXPECT_NE(plan->setSolverOptions(s).message.find("anchor"), std::string::npos);

  // The plan stays usable after rejected calls.
  ASSERT_TRUE(plan->setSolverOptions(SolverOptions()).ok());
  ASSERT_TRUE(plan->setTarget(shapes::bendBar(bar.points, 1.0)).ok());
  EXPECT_TRUE(plan->frame(0.5, f).ok());
  EXPECT_FALSE(plan->frame(std::nan(""), f).ok());
}

TEST(Validation, CancelReturnsCancelledAndLeavesThePlanUsable)
{
  const auto bar = shapes::barGrid(40, 8, 1.0, 0.2);
  Status st;
  auto cancelled = MorphPlan::build(bar.points, GeometryOptions(), st, [](double, const char*) { return false; });
  EXPECT_EQ(cancelled, nullptr);
  EXPECT_EQ(st.code, Status::Code::Cancelled);
  auto plan = MorphPlan::build(bar.points, GeometryOptions(), st);
  ASSERT_TRUE(plan->setTarget(shapes::bendBar(bar.points, 3.0)).ok());
  Frame f;
  int calls = 0;
  Status c = plan->frame(1.0, f, [&](double, const char*) { return ++calls < 3; });
  EXPECT_EQ(c.code, Status::Code::Cancelled);
  EXPECT_TRUE(plan->frame(1.0, f).ok());
  EXPECT_EQ(f.positions.size(), bar.points.size());
}
