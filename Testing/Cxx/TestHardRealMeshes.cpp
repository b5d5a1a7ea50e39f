// Hard real pairs (issue "Numerical stability"): large rotations (the cat's poses, its tail twisted) and
// thin features (the horse's legs). Skipped when ../shared/data is absent (failed under CI=true). The meshes
// have 7207 (cat) and 8431 (horse) points; 1000 (cat) and 1500 (horse) nodes instead of the automatic 2048
// kept the whole executable near 25 s on 2 shared cores before the fork-join threading (6 s since).
#include "MorphPlan.h"
#include "MorphTesting.h"
#include "Shapes.h"

#include <gtest/gtest.h>

#include <algorithm>
#include <chrono>
#include <cmath>
#include <memory>

using namespace pointmorph;

namespace
{
struct PairResult
{
  double endRms = 0, endMax = 0, ours = 0, blend = 0;
  int pseudoInverse = 0;
};

struct Pair
{
  shapes::Mesh src, tgt;
  std::unique_ptr<MorphPlan> plan;
  const char* name = "";

  // false: data absent (the caller skips, or fails under CI).
  bool load(const char* from, const char* to, std::size_t nodes)
  {
    name = to;
    if (!shapes::readObj(shapes::dataPath(from), src) || !shapes::readObj(shapes::dataPath(to), tgt))
    {
      return false;
    }
    EXPECT_EQ(src.points.size(), tgt.points.size());
    GeometryOptions g;
    g.numberOfNodes = nodes;
    Status st;
    plan = MorphPlan::build(src.points, g, st);
    EXPECT_TRUE(st.ok()) << st.message;
    EXPECT_TRUE(plan && plan->setTarget(tgt.points).ok());
    return true;
  }

  // Frames t = 1 and t = 0.5 with `finalIterations` extra Gauss-Newton iterations at t = 1 (defaults
  // otherwise).
  PairResult run(int finalIterations)
  {
    PairResult r;
    if (!plan)
    {
      ADD_FAILURE() << "no plan";
      return r;
    }
    const auto t0 = std::chrono::steady_clock::now();
    SolverOptions so;
    so.finalIterations = finalIterations;
    EXPECT_TRUE(plan->setSolverOptions(so).ok());
    Frame end, mid;
    const Status se = plan->frame(1.0, end), sm = plan->frame(0.5, mid);
    EXPECT_TRUE(se.ok()) << se.message;
    EXPECT_TRUE(sm.ok()) << sm.message;
    if (!se.ok() || !sm.ok())
    {
      r.endRms = INFINITY;
      return r;
    }
    const double seconds = std::chrono::duration<double>(std::chrono::steady_clock::now() - t0).count();
    auto finite = [](const std::vector<double>& v) {
      return std::all_of(v.begin(), v.end(), [](double x) { return std::isfinite(x); });
    };
    EXPECT_TRUE(finite(end.positions) && finite(mid.positions) && finite(mid.bendingEnergy));
    const double diag = shapes::diagonal(src.points);
    double sum = 0;
    for (std::size_t i = 0; i < end.positions.size(); ++i)
    {
      r.endMax = std::max(r.endMax, std::abs(end.positions[i] - tgt.points[i]) / diag);
      sum += std::pow(end.positions[i] - tgt.points[i], 2);
    }
    r.endRms = std::sqrt(sum / double(end.positions.size() / 3)) / diag;
    r.ours = shapes::edgeLengthDeviation(mid.positions, src.points, tgt.points, 0.5, src.edges);
    r.blend = shapes::edgeLengthDeviation(
      linearBlend(src.points, tgt.points, 0.5), src.points, tgt.points, 0.5, src.edges);
    r.pseudoInverse = plan->statistics().pseudoInverseCharts;
    std::printf("-> %s: %zu nodes, %d pseudo-inverse charts, %d final iterations, %.1f s; endpoint RMS %.3g "
                "(max %.3g) of diag; mean edge deviation at t = 0.5: ours %.4f, blend %.4f\n",
      name, plan->statistics().nodes, r.pseudoInverse, finalIterations, seconds, r.endRms, r.endMax, r.ours,
      r.blend);
    return r;
  }
};
} // namespace

TEST(HardRealMeshes, CatReferenceToPose05)
{
  Pair p;
  POINTMORPH_REQUIRE_DATA(
    p.load("cat/cat-reference.obj", "cat/cat-05.obj", 1000), "cat/cat-reference.obj, cat/cat-05.obj");
  const PairResult r = p.run(SolverOptions().finalIterations);
  // Measured: 58 pseudo-inverse charts (thin ear and tail tips); endpoint RMS 1.4e-13 of the diagonal (max
  // 9.4e-13: the thin tips are the worst conditioned); mean edge deviation at t = 0.5 0.0167 against 0.158
  // for the blend.
  EXPECT_LT(r.endRms, morphtesting::ConvergedEndpoint);
  EXPECT_LT(r.endMax, 1e-11);
  EXPECT_LT(r.ours, 0.03);
  EXPECT_GT(r.blend, 5 * r.ours);
}

TEST(HardRealMeshes, CatReferenceToPose07)
{
  Pair p;
  POINTMORPH_REQUIRE_DATA(
    p.load("cat/cat-reference.obj", "cat/cat-07.obj", 1000), "cat/cat-reference.obj, cat/cat-07.obj");
  // The tail turns by about 180 degrees. With a fixed count (5 steps, 2 iterations, 1 final) t = 1 used
  // to miss the target: endpoint RMS 2.0e-2 of the diagonal (max 4.3e-2), Gauss-Newton still in its slow
  // phase. The last step now iterates until its update is below 1e-6 of the diagonal (FinalTolerance):
  // measured 2.0e-12 at the defaults (max 2.6e-11: the loop stops on the update, one iteration short of
  // round-off here), 2.2e-15 (max 2.4e-14) with ten final iterations.
  const PairResult defaults = p.run(SolverOptions().finalIterations);
  const PairResult converged = p.run(10);
  EXPECT_LT(defaults.endRms, 2e-11);
  EXPECT_LT(converged.endRms, morphtesting::ConvergedEndpoint);
  // Mean edge deviation at t = 0.5: 0.026 against 0.334 for the blend.
  EXPECT_LT(converged.ours, 0.04);
  EXPECT_GT(converged.blend, 5 * converged.ours);
}

TEST(HardRealMeshes, HorseReferenceToPose08)
{
  Pair p;
  POINTMORPH_REQUIRE_DATA(
    p.load("horse/horse_ref.obj", "horse/horse-08.obj", 1500), "horse/horse_ref.obj, horse/horse-08.obj");
  const PairResult r = p.run(SolverOptions().finalIterations);
  // Measured: no pseudo-inverse chart; endpoint RMS 2.1e-14 of the diagonal (max 9.6e-14); mean edge
  // deviation at t = 0.5 0.0042 against 0.0395 for the blend (the legs fold without shrinking).
  EXPECT_LT(r.endRms, morphtesting::ConvergedEndpoint);
  EXPECT_LT(r.endMax, morphtesting::ConvergedEndpoint);
  EXPECT_LT(r.ours, 0.01);
  EXPECT_GT(r.blend, 5 * r.ours);
}
