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
