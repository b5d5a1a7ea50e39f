// Registration (issue 11) against ground truth: a corresponded pair of ../shared/data with the target
// resampled independently (points drawn on its triangles, another count, shuffled), so the true place
// of source vertex i is target vertex i. Error: mean distance to the true place over the diagonal.
#include "MorphTesting.h"
#include "Registration.h"
#include "Shapes.h"

#include <gtest/gtest.h>

#include <chrono>
#include <cmath>
#include <cstdio>

using namespace pointmorph;

namespace
{
struct Outcome
{
  Status status;
  RegistrationResult result;
  double error = 0.0; // mean distance to the true places over the diagonal
  double seconds = 0.0;
};

/// Register src onto a resampling (count points, seed) of tgt, optionally turned and moved, and measure
/// against tgt's vertices (turned and moved alike).
Outcome registerResampled(const shapes::Mesh& src, const shapes::Mesh& tgt, std::size_t count, unsigned seed,
  const RegistrationOptions& options, bool turn, const char* name)
{
  const shapes::Resampling sampled = shapes::resampleSurface(tgt, count, seed);
  shapes::Points targetPoints = sampled.points, targetNormals = sampled.normals, truth = tgt.points;
  if (turn)
  {
    const Eigen::Vector3d shift(0.7, -1.3, 2.1);
    const double d = shapes::diagonal(tgt.points);
    targetPoints = shapes::rotateAndMove(sampled.points, seed + 1, d * shift);
    targetNormals = shapes::rotateAndMove(sampled.normals, seed + 1, Eigen::Vector3d::Zero());
    truth = shapes::rotateAndMove(tgt.points, seed + 1, d * shift);
  }
  Outcome o;
  const auto t0 = std::chrono::steady_clock::now();
  o.status =
    registerSurfaces(src.points, shapes::vertexNormals(src), targetPoints, targetNormals, options, o.result);
  o.seconds = std::chrono::duration<double>(std::chrono::steady_clock::now() - t0).count();
  if (o.status)
  {
    o.error = shapes::meanPointError(o.result.positions, truth);
  }
  std::printf(
    "%s: %zu -> %zu points%s: mean error %.4g of the diagonal, residual %.3g, coverage %.3f, "
    "target->output %.3g, rigid residual %.3g (%d candidates), %zu nodes, %d factorisations, %.2f s\n",
    name, src.points.size() / 3, count, turn ? " (turned and moved)" : "", o.error, o.result.meanResidual,
    o.result.targetCoverage, o.result.meanTargetToOutput, o.result.rigidResidual, o.result.rigidCandidates,
    o.result.nodes, o.result.factorizations, o.seconds);
  return o;
}
} // namespace

TEST(Registration, HumanManToWomanResampled)
{
  shapes::Mesh man, woman;
  POINTMORPH_REQUIRE_DATA(shapes::readObj(shapes::dataPath("human/human_man.obj"), man) &&
      shapes::readObj(shapes::dataPath("human/human_woman.obj"), woman),
    "human/human_man.obj and human/human_woman.obj");
  const Outcome o = registerResampled(man, woman, 8000, 11, RegistrationOptions(), false, "human");
  ASSERT_TRUE(o.status) << o.status.message;
  EXPECT_LE(o.error, 0.005);
}

TEST(Registration, HumanTurnedAndMoved)
{
  shapes::Mesh man, woman;
  POINTMORPH_REQUIRE_DATA(shapes::readObj(shapes::dataPath("human/human_man.obj"), man) &&
      shapes::readObj(shapes::dataPath("human/human_woman.obj"), woman),
    "human/human_man.obj and human/human_woman.obj");
  const Outcome o = registerResampled(man, woman, 8000, 11, RegistrationOptions(), true, "human");
  ASSERT_TRUE(o.status) << o.status.message;
  EXPECT_LE(o.error, 0.005);
}

TEST(Registration, CatReferenceToPose01)
{
  shapes::Mesh ref, pose;
  POINTMORPH_REQUIRE_DATA(shapes::readObj(shapes::dataPath("cat/cat-reference.obj"), ref) &&
      shapes::readObj(shapes::dataPath("cat/cat-01.obj"), pose),
    "cat/cat-reference.obj and cat/cat-01.obj");
  for (bool turn : { false, true })
  {
    const Outcome plain = registerResampled(ref, pose, 9000, 21, RegistrationOptions(), turn, "cat");
    ASSERT_TRUE(plain.status) << plain.status.message;
    EXPECT_LE(plain.error, 0.02);
    // The landmarks' target ids are ids of the (turned) resampled target: the same draw as above.
    const shapes::Resampling sampled = shapes::resampleSurface(pose, 9000, 21);
    RegistrationOptions withLandmarks;
    withLandmarks.landmarks = shapes::extremeLandmarks(ref.points, pose.points, sampled.points);
    const Outcome marked = registerResampled(ref, pose, 9000, 21, withLandmarks, turn, "cat, six landmarks");
    ASSERT_TRUE(marked.status) << marked.status.message;
    EXPECT_LE(marked.error, 0.01);
  }
}
