// Bad input: a clear error naming the problem and the fix, no crash, inputs untouched.
#include "MorphPlan.h"
#include "Shapes.h"

#include <gtest/gtest.h>

#include <cmath>
#include <atomic>
#include <chrono>
#include <cstdio>
#include <limits>
#include <string>
#include <thread>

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

TEST(Validation, CancelIsHonouredWithinHalfASecond)
{
  // The torus of the paper's Table 1 (12000 surfels, 1024 nodes). A second thread raises the abort flag
  // (as ParaView's Abort button does) while the set-up or the continuation runs; the progress callback
  // only polls it. The call must return within 0.5 s of the flag.
  const auto torus = shapes::torus(1.0, 0.35, 150, 80, 1.0);
  const auto squeezed = shapes::torus(1.0, 0.35, 150, 80, 0.5);
  GeometryOptions g;
  g.numberOfNodes = 1024;
  using Clock = std::chrono::steady_clock;
  for (double delay : { 0.05, 0.3 })
  {
    for (bool duringBuild : { true, false })
    {
      std::atomic<bool> abort{ false };
      std::atomic<long long> raisedAt{ 0 };
      auto progress = [&](double, const char*) { return !abort.load(); };
      std::unique_ptr<MorphPlan> ready;
      if (!duringBuild)
      {
        Status st;
        ready = MorphPlan::build(torus.points, g, st);
        ASSERT_TRUE(ready && ready->setTarget(squeezed.points).ok());
      }
      const Clock::time_point start = Clock::now();
      std::thread raiser([&] {
        std::this_thread::sleep_for(std::chrono::duration<double>(delay));
        raisedAt = (Clock::now() - start).count();
        abort = true;
      });
      Status st;
      Frame f;
      if (duringBuild)
      {
        auto plan = MorphPlan::build(torus.points, g, st, progress);
        EXPECT_TRUE(st.ok() ? plan != nullptr : plan == nullptr);
      }
      else
      {
        st = ready->frame(0.5, f, progress);
      }
      const Clock::time_point returned = Clock::now();
      raiser.join();
      if (st.ok())
      {
        continue; // finished before the flag was raised
      }
      EXPECT_EQ(st.code, Status::Code::Cancelled) << st.message;
      const double latency = std::chrono::duration<double>(returned - start).count() -
        double(raisedAt) * Clock::period::num / Clock::period::den;
      std::printf("abort %.2f s into the %s: returned %.3f s after the flag\n", delay,
        duringBuild ? "set-up" : "continuation", latency);
      EXPECT_LT(latency, 0.5);
      if (ready)
      {
        // Still usable: the next request computes the frame.
        EXPECT_TRUE(ready->frame(0.5, f).ok());
        EXPECT_EQ(f.positions.size(), torus.points.size());
      }
    }
  }
}
