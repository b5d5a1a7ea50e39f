// The rigid modes are an exact null space of K; a rigid target gives a rigid path with zero energy.
#include "MorphPlan.h"
#include "Shapes.h"

#include <Eigen/Dense>
#include <gtest/gtest.h>

#include <cmath>

using namespace pointmorph;

TEST(RigidModes, ExactNullSpaceOfTheStiffness)
{
  // A curved patch (part of a bent bar) so that bending couples all directions.
  const auto flat = shapes::barGrid(14, 8, 0.5, 0.3);
  const auto curved = shapes::bendBar(flat.points, 2.0);
  Status st;
  GeometryOptions g;
  auto plan = MorphPlan::build(curved, g, st);
  ASSERT_TRUE(st.ok()) << st.message;
  std::vector<double> Kv, Tv;
  plan->denseStiffnessAtSource(Kv, Tv);
  const Eigen::Index n = Eigen::Index(std::sqrt(double(Kv.size())));
  const Eigen::Map<const Eigen::MatrixXd> K(Kv.data(), n, n);
  const Eigen::Map<const Eigen::MatrixXd> T(Tv.data(), n, 6);
  const double ratio = (K * T).norm() / (K.norm() * T.norm());
  std::printf("||K T|| / (||K|| ||T||) = %.3g\n", ratio);
  EXPECT_LT(ratio, 1e-12);
  // Exactly six near-zero eigenvalues, and the seventh clearly positive.
  Eigen::SelfAdjointEigenSolver<Eigen::MatrixXd> eig(K);
  const Eigen::VectorXd ev = eig.eigenvalues();
  const double lmax = ev(n - 1);
  std::printf("eigenvalues/lmax: %.3g .. %.3g | %.3g; condition on the complement %.3g\n", ev(0) / lmax,
    ev(5) / lmax, ev(6) / lmax, lmax / ev(6));
  for (int i = 0; i < 6; ++i)
  {
    EXPECT_LT(std::abs(ev(i)) / lmax, 1e-12);
  }
  // Measured: rigid eigenvalues below 3.3e-17 of the largest (round-off), the seventh 3.5e-6.
  EXPECT_GT(ev(6) / lmax, 3e-7);
}

TEST(RigidModes, RigidTargetGivesARigidPathAndNoEnergy)
{
  const auto flat = shapes::barGrid(30, 8, 1.0, 0.2);
  const auto src = shapes::bendBar(flat.points, 1.5);
  const Eigen::Vector3d axis = Eigen::Vector3d(1, -1, 2).normalized();
  const Eigen::Matrix3d R = Eigen::AngleAxisd(2.5, axis).toRotationMatrix();
  const Eigen::Vector3d c(0.3, -2.0, 1.0);
  shapes::Points tgt(src.size());
  for (std::size_t i = 0; i < src.size() / 3; ++i)
  {
    const Eigen::Vector3d y = R * Eigen::Vector3d(src[3 * i], src[3 * i + 1], src[3 * i + 2]) + c;
    tgt[3 * i] = y.x();
    tgt[3 * i + 1] = y.y();
    tgt[3 * i + 2] = y.z();
  }
  Status st;
  auto plan = MorphPlan::build(src, GeometryOptions(), st);
  ASSERT_TRUE(plan);
  ASSERT_TRUE(plan->setTarget(tgt).ok());
  const double diag = shapes::diagonal(src);
  for (double t : { 0.0, 0.25, 0.5, 0.9, 1.0 })
  {
    Frame f;
    ASSERT_TRUE(plan->frame(t, f).ok());
    EXPECT_TRUE(f.diagnostics.rigidShortcut);
    EXPECT_EQ(f.diagnostics.solves, 0);
    // Rigid, and on the geodesic: the rotation at t turns by 2.5 t about the target's axis (the shortcut's
    // zero energies are its own assignment, not a check).
    const double rigid = shapes::rmsAfterAlignment(f.positions, src) / diag;
    const double rotation =
      (shapes::bestRotation(src, f.positions) - Eigen::AngleAxisd(2.5 * t, axis).toRotationMatrix()).norm();
    std::printf("rigid shortcut t = %.2f: off rigid by %.3g of diag, rotation off the geodesic by %.3g\n", t,
      rigid, rotation);
    EXPECT_LT(rigid, 1e-12) << t;
    EXPECT_LT(rotation, 1e-12) << t;
  }
  Frame end;
  ASSERT_TRUE(plan->frame(1.0, end).ok());
  double worst = 0;
  for (std::size_t i = 0; i < tgt.size(); ++i)
  {
    worst = std::max(worst, std::abs(end.positions[i] - tgt[i]) / diag);
  }
  std::printf("rigid shortcut t = 1: off the target by %.3g of diag (max)\n", worst);
  EXPECT_LT(worst, 1e-12);
}

TEST(RigidModes, NearlyRigidTargetThroughTheElasticSolveStaysRigid)
{
  // A rigid motion plus 1e-7 noise misses the shortcut and goes through the full solve: the path must
  // still be rigid to the noise level.
  const auto flat = shapes::barGrid(30, 8, 1.0, 0.2);
  const auto src = shapes::bendBar(flat.points, 1.5);
  const Eigen::Matrix3d R = Eigen::AngleAxisd(1.0, Eigen::Vector3d(0, 0, 1)).toRotationMatrix();
  shapes::Points tgt = shapes::addNoise(src, 1e-7, 3);
  for (std::size_t i = 0; i < src.size() / 3; ++i)
  {
    const Eigen::Vector3d y = R * Eigen::Vector3d(tgt[3 * i], tgt[3 * i + 1], tgt[3 * i + 2]);
    tgt[3 * i] = y.x();
    tgt[3 * i + 1] = y.y();
    tgt[3 * i + 2] = y.z();
  }
  Status st;
  auto plan = MorphPlan::build(src, GeometryOptions(), st);
  ASSERT_TRUE(plan->setTarget(tgt).ok());
  const double diag = shapes::diagonal(src);
  Frame f;
  ASSERT_TRUE(plan->frame(0.5, f).ok());
  EXPECT_FALSE(f.diagnostics.rigidShortcut);
  const double err = shapes::rmsAfterAlignment(f.positions, src) / diag;
  std::printf("nearly rigid target, mid-frame deviation from rigid: %.3g\n", err);
  EXPECT_LT(err, 1e-6);
}
