// Continuation steps by need (SolverOptions::tolerance): every in-between frame within the tolerance of
// the converged path, an EstimatedError that tracks the measured error, few steps for a small
// deformation and more for a large one, and t = 1 still on the target.
#include "MorphPlan.h"
#include "MorphTesting.h"
#include "Numerics/Parallel.h"
#include "Shapes.h"

#include <gtest/gtest.h>

#include <algorithm>
#include <cmath>
#include <cstdio>
#include <memory>
#include <string>
#include <vector>

using namespace pointmorph;

namespace
{
struct PathCheck
{
  double worstError = 0.0;      // max over frames of the largest point distance to the converged path
  double estimateAtWorst = 0.0; // EstimatedError of that frame
  int steps = 0;
  int factorizations = 0;
  std::size_t nodes = 0;
  double endpoint = 0.0;
};

// The bar 40 x 8 bent by `angle`, morphed with a tolerance, against frames iterated to convergence at
// their own t (frameIterations), at t = 0.05, 0.15, ..., 0.95. Distances over the diagonal.
// automatic: the automatic model (NodePlacement::Automatic) chooses the nodes as well; the reference is
// then the finest model (every point a node) converged at each t.
// stretch: the target is stretched by it along the bar before the bend (a metric that changes everywhere
// alike), or with stretchFrom only beyond x = stretchFrom (x -> stretchFrom + stretch (x - stretchFrom);
// the bar runs from x = -0.5 to 0.5).
constexpr double Everywhere = -1e300;
PathCheck checkPath(double angle, double tolerance, bool automatic = false, double stretch = 1.0,
  double stretchFrom = Everywhere, bool fineLevel = true)
{
  const shapes::Mesh bar = shapes::barGrid(40, 8, 1.0, 0.2);
  shapes::Points stretched = bar.points;
  for (std::size_t q = 0; q < stretched.size(); q += 3)
  {
    stretched[q] =
      stretched[q] > stretchFrom ? stretchFrom + stretch * (stretched[q] - stretchFrom) : stretched[q];
  }
  if (stretchFrom == Everywhere)
  {
    stretched = shapes::stretchX(bar.points, stretch);
  }
  const shapes::Points target = shapes::bendBar(stretched, angle);
  const double diag = shapes::diagonal(bar.points);
  SolverOptions adaptive;
  adaptive.tolerance = tolerance;
  adaptive.fineLevel = fineLevel;
  SolverOptions converged;
  converged.frameIterations = 8;
  converged.fineLevel = fineLevel;
  PathCheck c;
  Status st;
  GeometryOptions geometry;
  if (automatic)
  {
    geometry.placement = NodePlacement::Automatic;
  }
  auto plan = MorphPlan::build(bar.points, geometry, st);
  auto ref = MorphPlan::build(bar.points, GeometryOptions(), st);
  EXPECT_TRUE(plan && ref) << st.message;
  EXPECT_TRUE(plan->setSolverOptions(adaptive) && ref->setSolverOptions(converged));
  EXPECT_TRUE(plan->setTarget(target) && ref->setTarget(target));
  for (int i = 0; i < 10; ++i)
  {
    const double t = 0.05 + 0.1 * i;
    Frame a, b;
    EXPECT_TRUE(plan->frame(t, a));
    EXPECT_TRUE(ref->frame(t, b));
    double d = 0.0;
    for (std::size_t q = 0; q < a.positions.size(); q += 3)
    {
      d = std::max(d,
        std::hypot(a.positions[q] - b.positions[q], a.positions[q + 1] - b.positions[q + 1],
          a.positions[q + 2] - b.positions[q + 2]));
    }
    if (d / diag > c.worstError)
    {
      c.worstError = d / diag;
      c.estimateAtWorst = a.diagnostics.estimatedError;
    }
    EXPECT_GE(a.diagnostics.estimatedError, 0.0);
  }
  if (automatic)
  {
    // The bend turns by far more than an articulated scene's 0.75 rad, but its metric does not change
    // (isometric) or changes everywhere alike (stretched): not articulated, the node loop's model.
    const PlanStatistics& s = plan->statistics();
    EXPECT_FALSE(s.articulatedModel);
    EXPECT_GT(s.turn, 1.0);
    if (stretch == 1.0)
    {
      EXPECT_LT(s.metricChange, 1e-3);
    }
    else if (stretchFrom != Everywhere)
    {
      // Only a part stretches: the measure takes it for a pose (the median metric change is about 0),
      // and the articulated model's first step finds the forms compatible: the loop after it.
      EXPECT_LT(s.metricMedian, 0.5 * s.metricChange);
      EXPECT_GE(s.modelLevels.size(), 2u);
      EXPECT_EQ(s.modelLevels.empty() ? 0u : s.modelLevels.front(), 320u)
        << "the articulated model was not tried first";
    }
    else
    {
      EXPECT_NEAR(s.metricChange, 0.5 * std::abs(std::log(stretch)), 0.1 * std::abs(std::log(stretch)))
        << "about half the edges run along the bar";
      EXPECT_GT(s.metricMedian, 0.8 * s.metricChange) << "the stretch is everywhere alike";
    }
  }
  Frame end;
  EXPECT_TRUE(plan->frame(1.0, end));
  c.endpoint = shapes::rmsAfterAlignment(end.positions, target) / diag;
  c.steps = plan->statistics().continuationSteps;
  c.factorizations = plan->statistics().factorizations;
  c.nodes = plan->statistics().nodes;
  std::printf("angle %.3f tolerance %.0e%s: %zu nodes, %d steps (%d rejected), %d factorisations, worst path "
              "error %.2e, its estimate %.2e, endpoint %.1e\n",
    angle, tolerance, automatic ? " (automatic model)" : "", c.nodes, c.steps,
    plan->statistics().rejectedSteps, c.factorizations, c.worstError, c.estimateAtWorst, c.endpoint);
  return c;
}

// The automatic model at `tolerance` on a case with exact frames: at t = 0.05, 0.15, .., 0.95 each frame's
// EstimatedError and its distance to exactAt(t) (largest point distance after alignment, of the diagonal).
struct EstimatesAlongThePath
{
  std::vector<double> estimate, distance;
  std::size_t nodes = 0;
  int steps = 0;
};
template <class ExactAt>
EstimatesAlongThePath estimatesAlongThePath(
  const shapes::MorphCase& c, double tolerance, const ExactAt& exactAt)
{
  EstimatesAlongThePath r;
  GeometryOptions geometry;
  geometry.placement = NodePlacement::Automatic;
  SolverOptions options;
  options.tolerance = tolerance;
  Status st;
  auto plan = MorphPlan::build(c.source.points, geometry, st);
  EXPECT_TRUE(plan) << st.message;
  if (!plan || !plan->setSolverOptions(options) || !plan->setTarget(c.target))
  {
    ADD_FAILURE() << "the plan did not take its options and target";
    return r;
  }
  const double diag = shapes::diagonal(c.source.points);
  for (int i = 0; i < 10; ++i)
  {
    const double t = 0.05 + 0.1 * i;
    Frame f;
    EXPECT_TRUE(plan->frame(t, f));
    r.estimate.push_back(f.diagnostics.estimatedError);
    r.distance.push_back(shapes::maxAfterAlignment(f.positions, exactAt(t)) / diag);
  }
  r.nodes = plan->statistics().nodes;
  r.steps = plan->statistics().continuationSteps;
  return r;
}
} // namespace

TEST(AdaptiveContinuation, HonoursTheToleranceWithAnHonestEstimate)
{
  // The half cylinder (180 degrees). Measured: 1e-2: 1 step, error 1.6e-3; 1e-3: 2 steps, 7.9e-4; 1e-4:
  // 3 steps, 8.6e-5; estimates within 0.9-1.0 of the errors.
  // Checked on the shell's path with the fine level off, and with it (the default) on the refined frames,
  // whose estimate adds the interpolated corrections' error at each segment's midpoint (measured at 1e-2,
  // 1e-3, 1e-4, 1e-5: 1.4e-3, 6.7e-4, 7.3e-5, 5.5e-6 against the estimates 2.9e-3, 1.4e-3, 1.4e-4,
  // 4.6e-6; the shell's alone 1.4e-3, 6.8e-4, 9.7e-5, 7.0e-6 against 1.4e-3, 7.1e-4, 9.9e-5, 6.0e-6).
  int previousSteps = 0;
  for (double tolerance : { 1e-2, 1e-3, 1e-4, 1e-5 })
  {
    const PathCheck c = checkPath(3.14159265358979323846, tolerance, false, 1.0, Everywhere, false);
    EXPECT_LE(c.worstError, tolerance);
    EXPECT_GT(c.estimateAtWorst, c.worstError / 3.0);
    EXPECT_LT(c.estimateAtWorst, c.worstError * 3.0);
    EXPECT_GE(c.steps, previousSteps) << "a tighter tolerance took fewer steps";
    previousSteps = c.steps;
    EXPECT_LT(c.endpoint, morphtesting::ConvergedEndpoint);
    const PathCheck f = checkPath(3.14159265358979323846, tolerance);
    EXPECT_LE(f.worstError, tolerance);
    EXPECT_GT(f.estimateAtWorst, f.worstError / 3.0);
    EXPECT_LT(f.endpoint, morphtesting::ConvergedEndpoint);
  }
}

// A bend whose metric changes too: the bar stretched 5% along its length and bent by 180 degrees
// (without the measure's median condition, on where the metric changes, it would take the articulated
// model and miss Tolerance 1e-4 5.5x, with no estimate). Its steps by need converge: the node loop meets
// the tolerance. Measured: 1e-3: 320 nodes (every point), 6 steps, worst 5.3e-5, estimate 2.0e-4;
// 1e-4: 15 steps, worst 4.6e-5, estimate 2.7e-4 (high: with every point a node the loop stops at its
// cap, and its node part is half the distance between the last two models).
TEST(AdaptiveContinuation, AutomaticModelHonoursTheToleranceOnAStretchedBend)
{
  for (double tolerance : { 1e-3, 1e-4 })
  {
    const PathCheck c = checkPath(3.14159265358979323846, tolerance, true, 1.05);
    EXPECT_LE(c.worstError, tolerance);
    EXPECT_GT(c.estimateAtWorst, c.worstError / 3.0) << "the estimate is low";
    EXPECT_LT(c.endpoint, morphtesting::ConvergedEndpoint);
  }
}

// The same bend with only a part stretched (x 1.1 beyond x = 0.1, x 1.2 beyond 0.25). The measure
// takes it for a pose; the articulated model's first step then finds the energy at 1.6e-4 and 9.4e-5
// of its start (ArticulatedResidual: compatible forms, the poses keep 2.6e-3 or more), and the node
// loop meets the tolerance (the articulated model alone: 7.0e-4 and 7.7e-4 off, no estimate).
TEST(AdaptiveContinuation, AutomaticModelHonoursTheToleranceOnAPartlyStretchedBend)
{
  for (const auto& [stretch, from] : { std::pair<double, double>{ 1.1, 0.1 }, { 1.2, 0.25 } })
  {
    const PathCheck c = checkPath(3.14159265358979323846, 1e-4, true, stretch, from);
    EXPECT_LE(c.worstError, 1e-4);
    EXPECT_GE(c.estimateAtWorst, 0.0) << "the loop's frames carry an estimate";
    EXPECT_LT(c.endpoint, morphtesting::ConvergedEndpoint);
  }
}

TEST(AdaptiveContinuation, AutomaticModelHonoursTheTolerance)
{
  // The automatic model on the half cylinder: nodes and steps chosen for the tolerance, every frame
  // within it of the finest model's converged path, fewer factorisations for a looser tolerance.
  // Measured: 1e-3: 320 nodes (every point), 5 steps, error 9.3e-5, estimate 0.8x; 1e-2: 256 nodes,
  // error 1.2e-3, estimate 4.4x: on this 320-point bar 128 and 256 nodes differ by 1e-2, and with two
  // models the node part is taken as half of that (the 200 x 20 bar of the benchmark: 0.98x).
  int previousFactorizations = 1 << 30;
  for (double tolerance : { 1e-3, 1e-2 })
  {
    const PathCheck c = checkPath(3.14159265358979323846, tolerance, true);
    EXPECT_LE(c.worstError, tolerance);
    EXPECT_GT(c.estimateAtWorst, c.worstError / 3.0) << "the estimate is low";
    EXPECT_LE(c.estimateAtWorst, tolerance) << "the estimate exceeds the tolerance it claims to meet";
    if (tolerance == 1e-3)
    {
      EXPECT_LT(c.estimateAtWorst, c.worstError * 3.0);
    }
    EXPECT_LT(c.factorizations, previousFactorizations) << "a looser tolerance cost more";
    previousFactorizations = c.factorizations;
    EXPECT_LT(c.endpoint, morphtesting::ConvergedEndpoint);
  }
}

// The automatic model's loop honours an abort (at any level: after the first model's path), and the next
// frame runs it again from the start to the same frames; 1 and 2 threads give the same frames.
TEST(AdaptiveContinuation, AutomaticModelAbortsAndRepeats)
{
  const shapes::Mesh bar = shapes::barGrid(40, 8, 1.0, 0.2);
  const shapes::Points target = shapes::bendBar(bar.points, 3.14159265358979323846);
  GeometryOptions geometry;
  geometry.placement = NodePlacement::Automatic;
  SolverOptions options;
  options.tolerance = 1e-2;
  std::vector<double> reference;
  for (int threads : { 1, 2 })
  {
    setThreadCount(threads);
    Status st;
    auto plan = MorphPlan::build(bar.points, geometry, st);
    ASSERT_TRUE(plan) << st.message;
    ASSERT_TRUE(plan->setSolverOptions(options));
    ASSERT_TRUE(plan->setTarget(target));
    Frame f;
    int calls = 0;
    bool late = false;
    const Status cancelled = plan->frame(0.37, f, [&](double fraction, const char*) {
      ++calls;
      late = late || fraction > 0.5; // the second model's part of the loop
      return !late;
    });
    EXPECT_EQ(cancelled.code, Status::Code::Cancelled) << cancelled.message << " after " << calls << " calls";
    ASSERT_TRUE(plan->frame(0.37, f));
    EXPECT_GE(plan->statistics().modelLevels.size(), 2u);
    if (reference.empty())
    {
      reference = f.positions;
    }
    EXPECT_EQ(f.positions, reference) << threads << " threads";
  }
  setThreadCount(0);
  Status st;
  auto fresh = MorphPlan::build(bar.points, geometry, st);
  ASSERT_TRUE(fresh && fresh->setSolverOptions(options) && fresh->setTarget(target));
  Frame f;
  ASSERT_TRUE(fresh->frame(0.37, f));
  EXPECT_EQ(f.positions, reference) << "a plan whose loop was aborted gives other frames";
}

TEST(AdaptiveContinuation, SmallDeformationTakesOneStep)
{
  const PathCheck c = checkPath(0.2, 1e-3);
  EXPECT_EQ(c.steps, 1);
  EXPECT_LE(c.worstError, 1e-3);
  EXPECT_LT(c.endpoint, morphtesting::ConvergedEndpoint);
}

TEST(AdaptiveContinuation, ToleranceOutOfRangeIsAnError)
{
  const shapes::Mesh bar = shapes::barGrid(20, 6, 1.0, 0.25);
  Status st;
  auto plan = MorphPlan::build(bar.points, GeometryOptions(), st);
  ASSERT_TRUE(plan) << st.message;
  for (double bad : { -1e-3, std::nan(""), 0.5 })
  {
    SolverOptions o;
    o.tolerance = bad;
    const Status s = plan->setSolverOptions(o);
    EXPECT_EQ(s.code, Status::Code::InvalidInput) << bad;
    EXPECT_NE(s.message.find("Tolerance is "), std::string::npos) << s.message;
  }
}

// The automatic model at `tolerance` and the fixed model it should equal on an articulated scene: 2048
// nodes by shape, K = 16, `steps` steps of 3 iterations; both with the target set.
struct ArticulatedPair
{
  std::unique_ptr<MorphPlan> automatic, fixed;
};
ArticulatedPair articulatedPair(const shapes::Mesh& src, const shapes::Mesh& tgt, double tolerance, int steps)
{
  GeometryOptions automatic;
  automatic.placement = NodePlacement::Automatic;
  SolverOptions options;
  options.tolerance = tolerance;
  GeometryOptions articulated;
  articulated.numberOfNodes = 2048;
  articulated.neighborhoodSize = 16;
  SolverOptions fixedSteps;
  fixedSteps.incrementalSteps = steps;
  fixedSteps.iterationsPerStep = 3;
  Status st;
  ArticulatedPair pair{ MorphPlan::build(src.points, automatic, st),
    MorphPlan::build(src.points, articulated, st) };
  EXPECT_TRUE(pair.automatic && pair.fixed) << st.message;
  EXPECT_TRUE(pair.automatic->setSolverOptions(options) && pair.automatic->setTarget(tgt.points));
  EXPECT_TRUE(pair.fixed->setSolverOptions(fixedSteps) && pair.fixed->setTarget(tgt.points));
  return pair;
}

// An articulated pose: parts turn against each other (turn 1.39 rad on horse_ref -> horse-01) while the
// metric changes (0.078), so the interpolated forms belong to no surface, Gauss-Newton converges only
// linearly and steps by need stall (before the measure the loop found that on its 256-node level, at 1.5x
// the fixed model's time). The automatic model takes the articulated model at setTarget instead: 2048
// nodes by shape with 16 neighbours, 2 fixed steps of 3 iterations, no node loop and no EstimatedError:
// its frames are those of that fixed model bit for bit, in half the fixed default's factorisations.
TEST(AdaptiveContinuation, AutomaticModelTakesTheArticulatedModelOnPoses)
{
  shapes::Mesh src, tgt;
  POINTMORPH_REQUIRE_DATA(shapes::readObj(shapes::dataPath("horse/horse_ref.obj"), src) &&
      shapes::readObj(shapes::dataPath("horse/horse-01.obj"), tgt),
    "horse/horse_ref.obj and horse/horse-01.obj");
  ArticulatedPair pair = articulatedPair(src, tgt, 1e-2, 2);
  ASSERT_TRUE(pair.automatic && pair.fixed);
  MorphPlan* plan = pair.automatic.get();
  MorphPlan* fixed = pair.fixed.get();
  Status st;
  auto defaults = MorphPlan::build(src.points, GeometryOptions(), st);
  ASSERT_TRUE(defaults) << st.message;
  ASSERT_TRUE(defaults->setTarget(tgt.points));
  Frame a, b, c;
  ASSERT_TRUE(plan->frame(0.37, a));
  ASSERT_TRUE(fixed->frame(0.37, b));
  ASSERT_TRUE(defaults->frame(0.37, c));
  const PlanStatistics& s = plan->statistics();
  std::printf("horse-01, automatic at 1e-2: metric change %.4f, turn %.3f, articulated %d, levels",
    s.metricChange, s.turn, int(s.articulatedModel));
  for (std::size_t l : s.modelLevels)
  {
    std::printf(" %zu", l);
  }
  std::printf(", K %d, %d factorisations (fixed default: %d)\n", s.neighbors, s.factorizations,
    defaults->statistics().factorizations);
  EXPECT_TRUE(s.articulatedModel);
  EXPECT_NEAR(s.metricChange, 0.078, 0.005);
  EXPECT_NEAR(s.turn, 1.39, 0.05);
  ASSERT_EQ(s.modelLevels.size(), 1u) << "no node loop for an articulated scene";
  EXPECT_EQ(s.modelLevels.back(), 2048u);
  EXPECT_EQ(s.nodes, 2048u);
  EXPECT_EQ(s.neighbors, 16);
  EXPECT_EQ(s.modelError, -1.0);
  EXPECT_LT(a.diagnostics.estimatedError, 0.0) << "the articulated model claims an estimate it does not have";
  EXPECT_EQ(s.continuationSteps, 2);
  EXPECT_EQ(s.factorizations, fixed->statistics().factorizations);
  EXPECT_EQ(s.factorizations, 5); // 3 at t = 1/2, the first at t = 1 (the tangent there), the end tangent
  EXPECT_EQ(defaults->statistics().factorizations, 10);
  EXPECT_EQ(a.positions, b.positions) << "the articulated model's frames differ from its fixed model's";
  EXPECT_NE(a.positions, c.positions);
  Frame end;
  ASSERT_TRUE(plan->frame(1.0, end));
  EXPECT_LT(shapes::rmsAfterAlignment(end.positions, tgt.points) / shapes::diagonal(src.points),
    morphtesting::ConvergedEndpoint);
  // A second target that is not articulated (the source itself moved rigidly) gets the loop's model back.
  std::vector<double> moved = src.points;
  for (std::size_t q = 0; q < moved.size(); q += 3)
  {
    moved[q] += 0.1;
  }
  ASSERT_TRUE(plan->setTarget(moved));
  ASSERT_TRUE(plan->frame(0.5, a));
  EXPECT_FALSE(plan->statistics().articulatedModel);
  EXPECT_EQ(plan->statistics().neighbors, 24);
  EXPECT_LT(plan->statistics().metricChange, 1e-12);
  // And the pose again: the articulated model once more, frames as before.
  ASSERT_TRUE(plan->setTarget(tgt.points));
  ASSERT_TRUE(plan->frame(0.37, a));
  EXPECT_EQ(a.positions, b.positions);
}

// The articulated model's steps: at least one per ArticulatedTurn of the measured turn, and one more
// where a state does not settle (ArticulatedSettle). cat-reference -> cat-05: its 2 steps' state at
// t = 1/2 has not settled after its 3 iterations, so the path is solved again with 3 steps (the most for
// a 2-step start), with progress that goes on from the abandoned try: the frames of the fixed 2048-node,
// K 16, 3 x 3 model bit for bit, in its 8 factorisations plus the 3 of the unsettled try (it does not
// settle with 3 either: its first state 0.897; 3 is the most, so it ends there). cat-07 turns by more
// than 2 x ArticulatedTurn, so it starts at 3 steps and settles there: the same frames in 8
// factorisations (with 2 steps first: 8 + 3). Measured (Benchmarks/AUTOMATIC_MODEL.md): with 2 steps
// cat-07 had 1.23x the fixed default's edge distortion, with 3 0.99x.
TEST(AdaptiveContinuation, ArticulatedModelTakesAStepMoreWhereAStateDoesNotSettle)
{
  for (const char* pose : { "cat/cat-07.obj", "cat/cat-05.obj" })
  {
    shapes::Mesh src, tgt;
    POINTMORPH_REQUIRE_DATA(shapes::readObj(shapes::dataPath("cat/cat-reference.obj"), src) &&
        shapes::readObj(shapes::dataPath(pose), tgt),
      "cat/cat-reference.obj and the cat pose");
    ArticulatedPair pair = articulatedPair(src, tgt, 1e-3, 3);
    ASSERT_TRUE(pair.automatic && pair.fixed);
    MorphPlan* plan = pair.automatic.get();
    MorphPlan* fixed = pair.fixed.get();
    std::vector<double> fractions;
    const ProgressCallback record = [&](double f, const char*) {
      fractions.push_back(f);
      return true;
    };
    Frame a, b;
    ASSERT_TRUE(plan->frame(0.37, a, record));
    ASSERT_TRUE(fixed->frame(0.37, b));
    const PlanStatistics& s = plan->statistics();
    std::printf("%s: articulated %d, %d steps, %d factorisations (fixed 3 x 3: %d)\n", pose,
      int(s.articulatedModel), s.continuationSteps, s.factorizations, fixed->statistics().factorizations);
    EXPECT_TRUE(s.articulatedModel);
    EXPECT_EQ(s.continuationSteps, 3);
    EXPECT_EQ(fixed->statistics().factorizations, 8);
    EXPECT_EQ(s.factorizations, std::string(pose) == "cat/cat-07.obj" ? 8 : 8 + 3);
    EXPECT_EQ(a.positions, b.positions);
    ASSERT_FALSE(fractions.empty());
    EXPECT_TRUE(std::is_sorted(fractions.begin(), fractions.end())) << "progress ran backwards on the retry";
    Frame end;
    ASSERT_TRUE(plan->frame(1.0, end));
    EXPECT_LT(shapes::rmsAfterAlignment(end.positions, tgt.points) / shapes::diagonal(src.points),
      morphtesting::ConvergedEndpoint);
  }
}

// The stall rule, the articulated model's second way in: with the measure off (detectArticulation) the
// node loop runs on horse-01, its steps by need stall on the second level, and the loop takes the
// articulated model: the same frames as when the measure chose it. Measured: levels 128 (its steps
// converge), 256 (stalls), then 2048.
TEST(AdaptiveContinuation, AutomaticModelTakesTheArticulatedModelWhereStepsStall)
{
  shapes::Mesh src, tgt;
  POINTMORPH_REQUIRE_DATA(shapes::readObj(shapes::dataPath("horse/horse_ref.obj"), src) &&
      shapes::readObj(shapes::dataPath("horse/horse-01.obj"), tgt),
    "horse/horse_ref.obj and horse/horse-01.obj");
  GeometryOptions looping;
  looping.placement = NodePlacement::Automatic;
  looping.detectArticulation = false;
  GeometryOptions measuring;
  measuring.placement = NodePlacement::Automatic;
  SolverOptions options;
  options.tolerance = 1e-2;
  Status st;
  auto plan = MorphPlan::build(src.points, looping, st);
  auto measured = MorphPlan::build(src.points, measuring, st);
  ASSERT_TRUE(plan && measured) << st.message;
  ASSERT_TRUE(plan->setSolverOptions(options) && plan->setTarget(tgt.points));
  ASSERT_TRUE(measured->setSolverOptions(options) && measured->setTarget(tgt.points));
  Frame a, b;
  ASSERT_TRUE(plan->frame(0.37, a));
  ASSERT_TRUE(measured->frame(0.37, b));
  const PlanStatistics& s = plan->statistics();
  std::printf("horse-01, the loop at 1e-2: levels");
  for (std::size_t l : s.modelLevels)
  {
    std::printf(" %zu", l);
  }
  std::printf(
    ", %d factorisations (measured: %d)\n", s.factorizations, measured->statistics().factorizations);
  ASSERT_GE(s.modelLevels.size(), 2u) << "the loop did not run";
  EXPECT_LE(s.modelLevels.size(), 3u) << "the loop went on past the stall";
  EXPECT_EQ(s.modelLevels.back(), 2048u);
  EXPECT_TRUE(s.articulatedModel);
  EXPECT_EQ(s.neighbors, 16);
  EXPECT_EQ(s.modelError, -1.0);
  EXPECT_LT(a.diagnostics.estimatedError, 0.0);
  EXPECT_EQ(s.continuationSteps, measured->statistics().continuationSteps);
  EXPECT_GT(s.factorizations, measured->statistics().factorizations);
  EXPECT_EQ(a.positions, b.positions) << "the stall's articulated model differs from the measured one's";
  // New solver options clear the states: the loop runs again and stalls again, to the same frames.
  options.tolerance = 5e-3;
  ASSERT_TRUE(plan->setSolverOptions(options));
  ASSERT_TRUE(plan->frame(0.37, a));
  EXPECT_EQ(plan->statistics().modelLevels.back(), 2048u);
  EXPECT_EQ(a.positions, b.positions);
}

// A flat square bent into a spherical cap: the surface strains everywhere alike (not at joints: no pose),
// and its path starts as sqrt(t), so that no step from the flat sheet converges. The loop stalls there
// and takes the fixed model (the options' steps and iterations, every point a node up to 2048): its
// frames are the fixed model's, to the bit, with no EstimatedError.
TEST(AdaptiveContinuation, AutomaticModelTakesTheFixedModelWhereStepsStallWithoutJoints)
{
  const int nx = 31;
  const shapes::Mesh flat = shapes::barGrid(nx, nx, 1.0, 1.0);
  std::vector<double> cap = flat.points;
  for (std::size_t q = 0; q < cap.size(); q += 3)
  {
    cap[q + 2] = std::sqrt(0.64 - cap[q] * cap[q] - cap[q + 1] * cap[q + 1]) - 0.8;
  }
  GeometryOptions automatic, fixed;
  automatic.placement = NodePlacement::Automatic;
  SolverOptions options, fixedOptions;
  options.tolerance = 1e-3;
  Status st;
  auto plan = MorphPlan::build(flat.points, automatic, st);
  auto reference = MorphPlan::build(flat.points, fixed, st);
  ASSERT_TRUE(plan && reference) << st.message;
  ASSERT_TRUE(plan->setSolverOptions(options) && plan->setTarget(cap));
  ASSERT_TRUE(reference->setSolverOptions(fixedOptions) && reference->setTarget(cap));
  Frame a, b;
  for (double t : { 0.25, 0.5 })
  {
    ASSERT_TRUE(plan->frame(t, a));
    ASSERT_TRUE(reference->frame(t, b));
    EXPECT_EQ(a.positions, b.positions) << "t = " << t;
    EXPECT_LT(a.diagnostics.estimatedError, 0.0);
  }
  const PlanStatistics& s = plan->statistics();
  EXPECT_GT(s.metricMedian, 0.5 * s.metricChange); // no joints (measured 0.84; a pose is below 0.5)
  ASSERT_EQ(s.modelLevels.size(), 2u);
  EXPECT_EQ(s.modelLevels.back(), std::size_t(nx * nx));
  EXPECT_TRUE(s.fixedModel);
  EXPECT_FALSE(s.articulatedModel);
  EXPECT_EQ(s.continuationSteps, options.incrementalSteps);
  EXPECT_EQ(s.neighbors, 40); // every point a node: K raised so that a support holds 40 points
}

// The partial bend (the benchmark strip: its last quarter bends by 180 degrees) with the filter's
// default, the automatic model at Tolerance 1e-3: every frame within the tolerance of the exact arcs, and
// its EstimatedError at least that distance and within the tolerance, so that the default says nothing.
// Measured: 256 nodes, distances 2e-5 - 1.9e-4, estimates 1.84-3.45x them, the largest 4.0e-4 (2.9-11x
// and 6.1e-4 with the shell's segment errors; 3.7e-3 while the fine level's kinematic turn could take a
// branch two turns away near t = 1/2).
TEST(AdaptiveContinuation, PartialBendAtTheDefaultEstimatesWithinTheTolerance)
{
  const shapes::MorphCase strip = shapes::partialBendCase();
  const double tolerance = 1e-3;
  const EstimatesAlongThePath r = estimatesAlongThePath(strip, tolerance, [&](double t) {
    return shapes::bendBarEnd(strip.source.points, strip.barBendStart, t * strip.barCurvature);
  });
  for (std::size_t i = 0; i < r.estimate.size(); ++i)
  {
    EXPECT_GE(r.estimate[i], r.distance[i]) << "frame " << i;
    EXPECT_LE(r.estimate[i], 5.0 * r.distance[i]) << "frame " << i;
  }
  const double worst = *std::max_element(r.distance.begin(), r.distance.end());
  const double largest = *std::max_element(r.estimate.begin(), r.estimate.end());
  std::printf("strip at Tolerance 1e-3: %zu nodes, worst distance to the arcs %.2e, largest estimate %.2e\n",
    r.nodes, worst, largest);
  EXPECT_LE(worst, tolerance);
  EXPECT_LE(largest, tolerance);
}

// The bar bent by 180 degrees at Tolerance 1e-2 (one continuation step on 256 nodes) and 1e-3 (two): the
// path's part of EstimatedError is measured on the frames a user gets (the interpolated path refined by the
// interpolated correction, against the converged frame refined, at a segment's quarter points and
// midpoint), not on the shell's, whose interpolation error the fine level mostly takes out. Measured:
// estimates 1.24-2.61x the distance to the exact arcs at 1e-2 and 1.26-6.2x at 1e-3 (the frames' own
// distances jitter by 2x from one t to the next); with the shell's segment errors 11.9-25x and 2.8-32x,
// the largest 1.5e-3 and 4.1e-4 where the frames are 1.2e-4 and 3.4e-5 off at most.
TEST(AdaptiveContinuation, BarEstimateMeasuredOnTheRefinedFrames)
{
  const shapes::MorphCase bar = shapes::barCase();
  const double tolerances[2] = { 1e-2, 1e-3 }, over[2] = { 4.0, 10.0 }, most[2] = { 5e-4, 2e-4 };
  for (int c = 0; c < 2; ++c)
  {
    const EstimatesAlongThePath r = estimatesAlongThePath(
      bar, tolerances[c], [&](double t) { return shapes::bendBar(bar.source.points, t * bar.barCurvature); });
    for (std::size_t i = 0; i < r.estimate.size(); ++i)
    {
      EXPECT_GE(r.estimate[i], r.distance[i]) << "tolerance " << tolerances[c] << ", frame " << i;
      EXPECT_LE(r.estimate[i], over[c] * r.distance[i]) << "tolerance " << tolerances[c] << ", frame " << i;
    }
    const double worst = *std::max_element(r.distance.begin(), r.distance.end());
    const double largest = *std::max_element(r.estimate.begin(), r.estimate.end());
    std::printf("bar at Tolerance %.0e: %zu nodes, %d steps, worst distance to the arcs %.2e, largest "
                "estimate %.2e\n",
      tolerances[c], r.nodes, r.steps, worst, largest);
    EXPECT_LE(largest, most[c]); // the shell's segment errors alone: 1.5e-3 and 4.1e-4
  }
}
