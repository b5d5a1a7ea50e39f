// Bad input: a clear error naming the problem and the fix, no crash, inputs untouched.
#include "MorphPlan.h"
#include "Shapes.h"

#include <gtest/gtest.h>

#include <algorithm>
#include <chrono>
#include <cmath>
#include <cstdio>
#include <limits>
#include <string>

using namespace pointmorph;

namespace
{
// (The source is passed by const reference: that it stays untouched is the compiler's check.)
void expectBuildError(const std::vector<double>& src, const GeometryOptions& g, const char* words)
{
  Status st;
  auto plan = MorphPlan::build(src, g, st);
  EXPECT_EQ(plan, nullptr);
  EXPECT_FALSE(st.ok());
  EXPECT_EQ(st.code, Status::Code::InvalidInput);
  EXPECT_NE(st.message.find(words), std::string::npos) << st.message;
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
  auto cancelled =
    MorphPlan::build(bar.points, GeometryOptions(), st, [](double, const char*) { return false; });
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

TEST(Validation, MoreBadInput)
{
  const auto bar = shapes::barGrid(20, 6, 1.0, 0.2);
  const std::size_t n = bar.points.size() / 3;
  GeometryOptions g;
  // A single point, and three points (a triangle: fewer than the neighbourhood).
  expectBuildError({ 1.0, 2.0, 3.0 }, g, "fewer than NeighborhoodSize");
  expectBuildError({ 0, 0, 0, 1, 0, 0, 0, 1, 0 }, g, "fewer than NeighborhoodSize");
  // Neighbourhood sizes the basis cannot be fitted with, for both bases.
  for (int K : { -1, 0, 2, 5 })
  {
    GeometryOptions k;
    k.neighborhoodSize = K;
    expectBuildError(bar.points, k, "basis");
  }
  GeometryOptions linear;
  linear.basis = Basis::Linear;
  linear.neighborhoodSize = 2;
  expectBuildError(bar.points, linear, "the 3 points");
  linear.neighborhoodSize = 3; // enough for the linear basis, but on a grid the 3 nearest are often collinear
  Status st;
  MorphPlan::build(bar.points, linear, st);
  // Measured: "the surface approximant is degenerate at 80 of 120 points ...": a clear error, not a crash.
  EXPECT_TRUE(st.ok() || st.message.find("degenerate") != std::string::npos) << st.message;
  // Condition limit and area weights out of range.
  for (double limit : { 1.0, 0.0, -5.0, std::nan("") })
  {
    GeometryOptions c;
    c.conditionLimit = limit;
    expectBuildError(bar.points, c, "condition limit");
  }
  GeometryOptions areas;
  areas.areas.assign(n - 1, 0.01);
  expectBuildError(bar.points, areas, "area array");
  areas.areas.assign(n, 0.01);
  areas.areas[3] = -1.0;
  expectBuildError(bar.points, areas, "area weight");
  areas.areas[3] = std::nan("");
  expectBuildError(bar.points, areas, "area weight");
  // Triangles: 3 source point ids each.
  GeometryOptions triangles;
  triangles.triangles = { 0, 1, 2, 3 };
  expectBuildError(bar.points, triangles, "triangle list");
  triangles.triangles = { 0, 1, std::uint32_t(n) };
  expectBuildError(bar.points, triangles, "triangle names point");
  // More nodes than points is the same as all points.
  GeometryOptions many;
  many.numberOfNodes = 10 * n;
  auto plan = MorphPlan::build(bar.points, many, st);
  ASSERT_NE(plan, nullptr) << st.message;
  EXPECT_EQ(plan->statistics().nodes, n);
  // Coordinates out of the range double precision can carry through areas times stiffnesses.
  auto huge = bar.points;
  huge[5] = 1e31;
  expectBuildError(huge, g, "beyond 1e30");
  auto tiny = bar.points;
  for (double& v : tiny)
  {
    v *= 1e-31;
  }
  expectBuildError(tiny, g, "below 1e-30");
  ASSERT_TRUE(plan->setTarget(shapes::bendBar(bar.points, 1.0)).ok());
  EXPECT_NE(plan->setTarget(huge).message.find("beyond 1e30"), std::string::npos);
}

TEST(Validation, MoreSolverErrors)
{
  const auto bar = shapes::barGrid(20, 6, 1.0, 0.2);
  const std::size_t n = bar.points.size() / 3;
  Status st;
  auto plan = MorphPlan::build(bar.points, GeometryOptions(), st);
  ASSERT_TRUE(plan);
  auto expectSolverError = [&](const SolverOptions& s, const char* words) {
    const Status e = plan->setSolverOptions(s);
    EXPECT_EQ(e.code, Status::Code::InvalidInput);
    EXPECT_NE(e.message.find(words), std::string::npos) << e.message;
  };
  for (double bad : { 0.0, -1.0, std::nan(""), double(INFINITY) })
  {
    SolverOptions s;
    s.material.direct = true;
    s.material.alpha = bad;
    expectSolverError(s, "alpha and beta");
    s.material.alpha = 1.0;
    s.material.beta = bad;
    expectSolverError(s, "alpha and beta");
    s = SolverOptions();
    s.material.youngsModulus = bad;
    expectSolverError(s, "YoungsModulus");
  }
  SolverOptions s;
  s.material.thickness = std::nan("");
  expectSolverError(s, "Thickness");
  s = SolverOptions();
  s.material.poissonRatio = std::nan("");
  expectSolverError(s, "PoissonRatio");
  s = SolverOptions();
  s.incrementalSteps = 1001;
  expectSolverError(s, "IncrementalSteps");
  s = SolverOptions();
  s.iterationsPerStep = 0;
  expectSolverError(s, "IterationsPerStep");
  s.iterationsPerStep = 51;
  expectSolverError(s, "IterationsPerStep");
  s = SolverOptions();
  s.finalIterations = -1;
  expectSolverError(s, "final iterations");
  s.finalIterations = 51;
  expectSolverError(s, "final iterations");
  s = SolverOptions();
  s.frameIterations = -1;
  expectSolverError(s, "frame iterations");
  s = SolverOptions();
  s.material.thicknessPerPoint.assign(n + 1, 0.01);
  expectSolverError(s, "per-point thickness");
  s.material.thicknessPerPoint.assign(n, 0.01);
  s.material.thicknessPerPoint[0] = 0.0;
  expectSolverError(s, "thickness is <= 0");
  s = SolverOptions();
  s.material.youngsModulusScale.assign(n, 1.0);
  s.material.youngsModulusScale[2] = std::nan("");
  expectSolverError(s, "Young's modulus scale");
  s = SolverOptions();
  s.anchors.assign(n, 0);
  s.anchors[0] = s.anchors[1] = 1;
  expectSolverError(s, "fewer than 3");
  // The plan is still usable, t outside [0, 1] is clamped, a step index out of range is an error.
  ASSERT_TRUE(plan->setSolverOptions(SolverOptions()).ok());
  ASSERT_TRUE(plan->setTarget(shapes::bendBar(bar.points, 1.0)).ok());
  Frame below, zero;
  ASSERT_TRUE(plan->frame(-3.0, below).ok());
  ASSERT_TRUE(plan->frame(0.0, zero).ok());
  EXPECT_EQ(below.positions, zero.positions);
  std::vector<double> x;
  EXPECT_FALSE(plan->stepState(-1, x).ok());
  EXPECT_FALSE(plan->stepState(SolverOptions().incrementalSteps + 1, x).ok());
  EXPECT_TRUE(plan->stepState(SolverOptions().incrementalSteps, x).ok());
}

TEST(Validation, StiffnessRange)
{
  // Found by FuzzCore (case 5039 of seed 1): YoungsModulus 1e300 overflowed the energy densities to inf
  // on an ok status. Stiffnesses only scale the energy; accept 1e-100 .. 1e100.
  const auto bar = shapes::barGrid(20, 6, 1.0, 0.2);
  Status st;
  auto plan = MorphPlan::build(bar.points, GeometryOptions(), st);
  ASSERT_TRUE(plan);
  SolverOptions s;
  s.material.youngsModulus = 1e300;
  EXPECT_NE(plan->setSolverOptions(s).message.find("YoungsModulus"), std::string::npos);
  s.material.youngsModulus = 1e-300;
  EXPECT_FALSE(plan->setSolverOptions(s).ok());
  s = SolverOptions();
  s.material.direct = true;
  s.material.beta = 1e200;
  EXPECT_NE(plan->setSolverOptions(s).message.find("alpha and beta"), std::string::npos);
  s = SolverOptions();
  s.material.thickness = 1e40;
  EXPECT_NE(plan->setSolverOptions(s).message.find("Thickness"), std::string::npos);
  s = SolverOptions();
  s.material.youngsModulusScale.assign(bar.points.size() / 3, 1e31);
  EXPECT_FALSE(plan->setSolverOptions(s).ok());
  // The ends of the range work and give finite energies.
  for (double E : { 1e-100, 1e100 })
  {
    s = SolverOptions();
    s.material.youngsModulus = E;
    ASSERT_TRUE(plan->setSolverOptions(s).ok());
    ASSERT_TRUE(plan->setTarget(shapes::bendBar(bar.points, 2.0)).ok());
    Frame f;
    const Status fs = plan->frame(0.5, f);
    ASSERT_TRUE(fs.ok()) << E << ": " << fs.message;
    EXPECT_TRUE(std::isfinite(f.totalBendingEnergy) && f.totalBendingEnergy > 0.0) << E;
    EXPECT_TRUE(std::isfinite(f.totalStretchingEnergy)) << E;
  }
}

TEST(Validation, CancelIsHonouredPromptly)
{
  // The benchmark's torus (12000 surfels, as in the paper's Table 1), 1024 nodes. ParaView's Abort button
  // raises a flag that the progress callback polls, so a cancel is seen at the next callback and must then
  // end the call promptly. Deterministic: a first run of each stage counts its callbacks and times the
  // gaps between them (the wait for the next poll); then the stage is cancelled at its first callback and
  // half way through its callbacks, so that the checks always run.
  const shapes::MorphCase torus = shapes::torusCase(12000);
  constexpr double MaxWait = 2.0;
  GeometryOptions g;
  g.numberOfNodes = 1024;
  using Clock = std::chrono::steady_clock;
  auto secondsSince = [](Clock::time_point a) {
    return std::chrono::duration<double>(Clock::now() - a).count();
  };
  for (bool duringBuild : { true, false })
  {
    const char* stage = duringBuild ? "set-up" : "continuation";
    // `started`: when the call that reports progress began.
    auto run = [&](const ProgressCallback& progress, std::unique_ptr<MorphPlan>& plan,
                 Clock::time_point& started) {
      Status st;
      if (duringBuild)
      {
        started = Clock::now();
        plan = MorphPlan::build(torus.source.points, g, st, progress);
        return st;
      }
      // A fresh plan each time: the continuation runs (no cached states).
      plan = MorphPlan::build(torus.source.points, g, st);
      if (!plan || !(st = plan->setTarget(torus.target)))
      {
        ADD_FAILURE() << st.message;
        return st;
      }
      Frame f;
      started = Clock::now();
      return plan->frame(0.5, f, progress);
    };
    // Uncancelled: the number of callbacks and the longest wait between two of them.
    int total = 0;
    double longestGap = 0.0;
    {
      Clock::time_point last = Clock::now();
      std::unique_ptr<MorphPlan> plan;
      const Status st = run(
        [&](double, const char*) {
          longestGap = std::max(longestGap, secondsSince(last));
          last = Clock::now();
          ++total;
          return true;
        },
        plan, last);
      ASSERT_TRUE(st.ok()) << st.message;
      longestGap = std::max(longestGap, secondsSince(last));
    }
    std::printf("%s: %d progress callbacks, longest wait between two %.3f s\n", stage, total, longestGap);
    ASSERT_GE(total, 2) << stage << ": too few callbacks to cancel in the middle";
    // Responsiveness, not speed: the longest wait measured 0.35-0.41 s on the torus with 2 cores at a load of
    // 5 (0.1 s unloaded). 2 s still says "an abort is honoured within a moment", with room for a loaded CI
    // machine; the 0.5 s this had failed there at 0.50-0.52 s.
    EXPECT_LT(longestGap, MaxWait) << stage;
    for (int cancelAt : { 1, total / 2 })
    {
      int calls = 0;
      Clock::time_point refused;
      std::unique_ptr<MorphPlan> plan;
      const Status st = run(
        [&](double, const char*) {
          if (++calls < cancelAt)
          {
            return true;
          }
          refused = Clock::now();
          return false;
        },
        plan, refused);
      const double latency = secondsSince(refused);
      std::printf("%s cancelled at callback %d of %d: returned %.4f s after the refusal, %d callbacks\n",
        stage, cancelAt, total, latency, calls);
      EXPECT_EQ(st.code, Status::Code::Cancelled) << stage << ": " << st.message;
      EXPECT_EQ(calls, cancelAt) << stage << ": no callback after the refusal";
      EXPECT_LT(latency, MaxWait) << stage; // measured <= 0.011 s
      if (duringBuild)
      {
        EXPECT_EQ(plan, nullptr);
      }
      else
      {
        // Still usable: the next request computes the frame.
        ASSERT_NE(plan, nullptr);
        Frame f;
        EXPECT_TRUE(plan->frame(0.5, f).ok());
        EXPECT_EQ(f.positions.size(), torus.source.points.size());
      }
    }
  }
}
