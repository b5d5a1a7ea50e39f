// The automatic model's measure of a deformation (DeformationMeasure.h) against shapes whose answer is
// known: a rigid motion (no metric change, no turn), a uniform scale (metric change ln s exactly, no
// turn) and a flat sheet folded along a line (isometric away from the fold; each half turned by half the
// fold angle against the best rotation of the whole).
#include "Geometry/DeformationMeasure.h"

#include <Eigen/Geometry>
#include <gtest/gtest.h>

#include <cmath>
#include <vector>

using namespace pointmorph;

namespace
{
// A flat nx x ny grid of spacing 1 in the x-y plane, centred on x = 0; a slight jitter in y breaks the
// ties of the regular grid's neighbours.
std::vector<Eigen::Vector3d> sheet(int nx, int ny)
{
  std::vector<Eigen::Vector3d> p;
  for (int i = 0; i < nx; ++i)
  {
    for (int j = 0; j < ny; ++j)
    {
      p.emplace_back(i - 0.5 * (nx - 1), j + 0.01 * std::sin(1.7 * i + 0.3 * j), 0.0);
    }
  }
  return p;
}
} // namespace

TEST(DeformationMeasure, RigidMotionHasNoMetricChangeAndNoTurn)
{
  const std::vector<Eigen::Vector3d> s = sheet(60, 20);
  const Eigen::Matrix3d r = Eigen::AngleAxisd(1.1, Eigen::Vector3d(1, 2, 3).normalized()).toRotationMatrix();
  std::vector<Eigen::Vector3d> t;
  for (const auto& p : s)
  {
    t.push_back(r * p + Eigen::Vector3d(4, -2, 7));
  }
  const DeformationMeasure m = measureDeformation(s, t);
  EXPECT_LT(m.metricChange, 1e-12);
  EXPECT_LT(m.turn, 2e-7); // acos near 1 loses half the digits (measured 3.0e-8)
}

TEST(DeformationMeasure, UniformScaleIsItsLogarithm)
{
  const std::vector<Eigen::Vector3d> s = sheet(60, 20);
  std::vector<Eigen::Vector3d> t;
  for (const auto& p : s)
  {
    t.push_back(1.25 * p);
  }
  const DeformationMeasure m = measureDeformation(s, t);
  EXPECT_NEAR(m.metricChange, std::log(1.25), 1e-12);
  EXPECT_LT(m.turn, 2e-7); // measured 2.1e-8
}

// Folding the sheet along x = 0 by 2 a (each half turned by a the other way about the y axis): by
// symmetry the best rotation of the whole is the identity (before a rigid motion of it all), so each point
// away from the fold turns by a against it; edges keep their length but those that cross the fold (their
// chords shorten). The points whose neighbourhood crosses the fold are about 2% of the 200 columns: below the
// 95th percentile.
TEST(DeformationMeasure, FoldedSheetTurnsByHalfTheFold)
{
  const double a = 0.6;
  const std::vector<Eigen::Vector3d> s = sheet(200, 20);
  // and the whole moved rigidly on top, which the measure must see through
  const Eigen::Matrix3d r = Eigen::AngleAxisd(0.9, Eigen::Vector3d(3, -1, 2).normalized()).toRotationMatrix();
  std::vector<Eigen::Vector3d> t;
  for (const auto& p : s)
  {
    const double turn = p.x() < 0.0 ? -a : a;
    t.push_back(r * (Eigen::AngleAxisd(turn, Eigen::Vector3d::UnitY()) * p) + Eigen::Vector3d(1, 2, 3));
  }
  const DeformationMeasure m = measureDeformation(s, t);
  EXPECT_NEAR(m.turn, a, 1e-11); // measured 3.9e-13 off
  EXPECT_GT(m.metricChange, 0.0);
  EXPECT_LT(m.metricChange, 1e-3) << "only the edges across the fold change"; // measured 4.9e-4
  // Unfolded: the measure is symmetric in what it compares.
  const DeformationMeasure back = measureDeformation(t, s);
  EXPECT_NEAR(back.turn, a, 1e-11);
}

TEST(DeformationMeasure, TooFewPointsOrMismatchedSizesMeasureNothing)
{
  const std::vector<Eigen::Vector3d> s = sheet(60, 20);
  const DeformationMeasure none = measureDeformation(s, std::vector<Eigen::Vector3d>(s.size() - 1));
  EXPECT_EQ(none.metricChange, 0.0);
  EXPECT_EQ(none.turn, 0.0);
  const std::vector<Eigen::Vector3d> three(s.begin(), s.begin() + 3);
  EXPECT_EQ(measureDeformation(three, three).turn, 0.0);
}
