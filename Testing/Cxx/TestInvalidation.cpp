// What each MorphPlan call invalidates: equal solver options keep the cached path (no new
// factorisation), changed ones recompute it, and a new target recomputes it too.
#include "MorphPlan.h"
#include "Shapes.h"

#include <gtest/gtest.h>

using namespace pointmorph;

TEST(Invalidation, EqualSolverOptionsKeepThePath)
{
  const shapes::Mesh bar = shapes::barGrid(20, 6, 1.0, 0.25);
  Status status;
  auto plan = MorphPlan::build(bar.points, GeometryOptions(), status);
  ASSERT_TRUE(plan) << status.message;
  ASSERT_TRUE(plan->setTarget(shapes::bendBar(bar.points, 2.0)));
  SolverOptions options;
  ASSERT_TRUE(plan->setSolverOptions(options));
  Frame a, b;
  ASSERT_TRUE(plan->frame(0.4, a));
  const int factorizations = plan->statistics().factorizations;
  ASSERT_GT(factorizations, 0);

  ASSERT_TRUE(plan->setSolverOptions(options)); // the same options: a no-op
  ASSERT_TRUE(plan->frame(0.4, b));
  EXPECT_EQ(plan->statistics().factorizations, factorizations);
  EXPECT_EQ(a.positions, b.positions);

  options.incrementalSteps = 3; // a change: the path is recomputed
  ASSERT_TRUE(plan->setSolverOptions(options));
  ASSERT_TRUE(plan->frame(0.4, b));
  EXPECT_GT(plan->statistics().factorizations, factorizations);
  EXPECT_NE(a.positions, b.positions);

  const int afterChange = plan->statistics().factorizations;
  ASSERT_TRUE(plan->setTarget(shapes::bendBar(bar.points, 1.0))); // a new target: recomputed
  ASSERT_TRUE(plan->frame(0.4, b));
  EXPECT_GT(plan->statistics().factorizations, afterChange);
}

// The fine level (its neighbours, fits and factor) outlives the path: the automatic model's node loop
// keeps it from one model to the next. A new target or a new material must rebuild it: the frames are
// then those of a plan made for them from the start, to the bit.
TEST(Invalidation, FineLevelFollowsTargetAndMaterial)
{
  const shapes::Mesh bar = shapes::barGrid(24, 6, 1.0, 0.25);
  const std::vector<double> first = shapes::bendBar(bar.points, 2.0), second = shapes::bendBar(bar.points, 1.0);
  GeometryOptions automatic;
  automatic.placement = NodePlacement::Automatic;
  for (const GeometryOptions& geometry : { GeometryOptions(), automatic })
  {
    SolverOptions options;
    options.tolerance = geometry.placement == NodePlacement::Automatic ? 1e-3 : 0.0;
    Status status;
    auto reused = MorphPlan::build(bar.points, geometry, status);
    ASSERT_TRUE(reused) << status.message;
    ASSERT_TRUE(reused->setSolverOptions(options));
    ASSERT_TRUE(reused->setTarget(first));
    Frame a;
    ASSERT_TRUE(reused->frame(0.4, a));
    ASSERT_TRUE(reused->setTarget(second));
    options.material.youngsModulusScale.assign(bar.points.size() / 3, 1.0);
    for (std::size_t p = 0; p < options.material.youngsModulusScale.size() / 2; ++p)
    {
      options.material.youngsModulusScale[p] = 10.0; // a stiff half: the fine level's edge weights change
    }
    ASSERT_TRUE(reused->setSolverOptions(options));
    ASSERT_TRUE(reused->frame(0.4, a));

    auto fresh = MorphPlan::build(bar.points, geometry, status);
    ASSERT_TRUE(fresh) << status.message;
    ASSERT_TRUE(fresh->setSolverOptions(options));
    ASSERT_TRUE(fresh->setTarget(second));
    Frame b;
    ASSERT_TRUE(fresh->frame(0.4, b));
    EXPECT_EQ(a.positions, b.positions);

    // and the fine level did something: the shell's frame alone is elsewhere
    options.fineLevel = false;
    ASSERT_TRUE(fresh->setSolverOptions(options));
    Frame shell;
    ASSERT_TRUE(fresh->frame(0.4, shell));
    EXPECT_NE(shell.positions, b.positions);
  }
}
