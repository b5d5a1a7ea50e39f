// MLS shape functions: partition of unity, polynomial reproduction, derivatives against centred
// finite differences (libshell style), support guard and pseudo-inverse fallback.
#include "Geometry/ShapeFunctions.h"

#include <gtest/gtest.h>

#include <cmath>
#include <cstdio>
#include <random>

using namespace pointmorph;

namespace
{
std::vector<Eigen::Vector2d> randomCloud(int n, unsigned seed)
{
  std::mt19937 rng(seed);
  std::uniform_real_distribution<double> U(-1.0, 1.0);
  std::vector<Eigen::Vector2d> p;
  while (int(p.size()) < n)
  {
    Eigen::Vector2d x(U(rng), U(rng));
    if (x.norm() < 1.0)
    {
      p.push_back(0.1 * x);
    }
  }
  return p;
}

double quadratic(const Eigen::Vector2d& x)
{
  return 0.3 + 2.0 * x(0) - 1.5 * x(1) + 3.0 * x(0) * x(0) - 0.7 * x(0) * x(1) + 1.1 * x(1) * x(1);
}
} // namespace

TEST(ShapeFunctions, QuarticSplineIsC2)
{
  EXPECT_DOUBLE_EQ(quarticSpline(0.0), 1.0);
  EXPECT_DOUBLE_EQ(quarticSpline(1.0), 0.0);
  // w'(1) = w''(1) = 0 from the left.
  const double h = 1e-4;
  const double d1 = (quarticSpline(1.0) - quarticSpline(1.0 - h)) / h;
  const double d2 = (quarticSpline(1.0) - 2 * quarticSpline(1.0 - h) + quarticSpline(1.0 - 2 * h)) / (h * h);
  std::printf("quartic spline at 1: one-sided w' %.3g, w'' %.3g\n", d1, d2);
  // Measured -4e-8 and 2.4e-3: the one-sided differences' own errors, O(h^2) and O(h).
  EXPECT_NEAR(d1, 0.0, 4e-7);
  EXPECT_NEAR(d2, 0.0, 5e-3);
}

TEST(ShapeFunctions, PartitionOfUnityAndQuadraticReproduction)
{
  double worst[12] = {};
  for (unsigned seed = 1; seed <= 5; ++seed)
  {
    const auto nodes = randomCloud(24, seed);
    ShapeFunctions sf;
    const Eigen::Vector2d x(0.01, -0.02);
    evaluateShapeFunctions(nodes, 0.12, x, Basis::Quadratic, 1e12, sf);
    ASSERT_FALSE(sf.pseudoInverse);
    double sum = 0, s1 = 0, s2 = 0, s11 = 0, s12 = 0, s22 = 0;
    double f = 0, f1 = 0, f2 = 0, f11 = 0, f12 = 0, f22 = 0;
    for (std::size_t I = 0; I < nodes.size(); ++I)
    {
      sum += sf.phi[I];
      s1 += sf.d1[I];
      s2 += sf.d2[I];
      s11 += sf.d11[I];
      s12 += sf.d12[I];
      s22 += sf.d22[I];
      const double v = quadratic(nodes[I]);
      f += sf.phi[I] * v;
      f1 += sf.d1[I] * v;
      f2 += sf.d2[I] * v;
      f11 += sf.d11[I] * v;
      f12 += sf.d12[I] * v;
      f22 += sf.d22[I] * v;
    }
    const double errors[12] = { sum - 1.0, s1, s2, s11, s12, s22, f - quadratic(x),
      f1 - (2.0 + 6.0 * x(0) - 0.7 * x(1)), f2 - (-1.5 - 0.7 * x(0) + 2.2 * x(1)), f11 - 6.0, f12 + 0.7,
      f22 - 2.2 };
    for (int k = 0; k < 12; ++k)
    {
      worst[k] = std::max(worst[k], std::abs(errors[k]));
    }
    // Exact in exact arithmetic. Measured, worst of the 5 clouds: sum - 1 1.3e-15, sums of first
    // derivatives 3.1e-14, of second derivatives 1.8e-12; the quadratic 4.4e-16, its first derivatives
    // 8.9e-15, its second 5.9e-13. Bounds at the round-off floor: derivatives scale as 1 / r and 1 / r^2
    // (r = 0.12), times the moment matrix's condition, times a summation order that may change.
    EXPECT_NEAR(sum, 1.0, 1e-13);
    EXPECT_NEAR(s1, 0.0, 1e-12);
    EXPECT_NEAR(s2, 0.0, 1e-12);
    EXPECT_NEAR(s11, 0.0, 1e-10);
    EXPECT_NEAR(s12, 0.0, 1e-10);
    EXPECT_NEAR(s22, 0.0, 1e-10);
    EXPECT_NEAR(f, quadratic(x), 1e-13);
    EXPECT_NEAR(f1, 2.0 + 6.0 * x(0) - 0.7 * x(1), 1e-12);
    EXPECT_NEAR(f2, -1.5 - 0.7 * x(0) + 2.2 * x(1), 1e-12);
    EXPECT_NEAR(f11, 6.0, 1e-10);
    EXPECT_NEAR(f12, -0.7, 1e-10);
    EXPECT_NEAR(f22, 2.2, 1e-10);
  }
  std::printf(
    "reproduction, worst of 5 clouds: sum-1 %.2g, sums of d1 d2 %.2g %.2g, of d11 d12 d22 %.2g %.2g %.2g; "
    "quadratic f %.2g, f1 f2 %.2g %.2g, f11 f12 f22 %.2g %.2g %.2g\n",
    worst[0], worst[1], worst[2], worst[3], worst[4], worst[5], worst[6], worst[7], worst[8], worst[9],
    worst[10], worst[11]);
}

TEST(ShapeFunctions, LinearBasisCannotReproduceCurvature)
{
  // The paper's linear basis: second derivatives of a quadratic come out wrong (docs/Design.md section 4).
  const auto nodes = randomCloud(24, 7);
  ShapeFunctions sf;
  evaluateShapeFunctions(nodes, 0.12, Eigen::Vector2d::Zero(), Basis::Linear, 1e12, sf);
  double f11 = 0;
  for (std::size_t I = 0; I < nodes.size(); ++I)
  {
    f11 += sf.d11[I] * quadratic(nodes[I]);
  }
  std::printf("linear basis: f11 = %.4g (exact 6)\n", f11);
  // Measured 1.999: wrong by 4, not by rounding.
  EXPECT_GT(std::abs(f11 - 6.0), 1.0);
}

TEST(ShapeFunctions, DerivativesMatchCentredFiniteDifferences)
{
  for (Basis basis : { Basis::Quadratic, Basis::Linear })
  {
    const auto nodes = randomCloud(24, 11);
    const double r = 0.13, h = 1e-5;
    const Eigen::Vector2d x(0.004, 0.007);
    ShapeFunctions c, px, mx, py, my;
    evaluateShapeFunctions(nodes, r, x, basis, 1e12, c);
    evaluateShapeFunctions(nodes, r, x + Eigen::Vector2d(h, 0), basis, 1e12, px);
    evaluateShapeFunctions(nodes, r, x - Eigen::Vector2d(h, 0), basis, 1e12, mx);
    evaluateShapeFunctions(nodes, r, x + Eigen::Vector2d(0, h), basis, 1e12, py);
    evaluateShapeFunctions(nodes, r, x - Eigen::Vector2d(0, h), basis, 1e12, my);
    double scale1 = 0, scale2 = 0;
    for (std::size_t I = 0; I < nodes.size(); ++I)
    {
      scale1 = std::max({ scale1, std::abs(c.d1[I]), std::abs(c.d2[I]) });
      scale2 = std::max({ scale2, std::abs(c.d11[I]), std::abs(c.d12[I]), std::abs(c.d22[I]) });
    }
    double e1 = 0, e2 = 0;
    for (std::size_t I = 0; I < nodes.size(); ++I)
    {
      e1 = std::max({ e1, std::abs(c.d1[I] - (px.phi[I] - mx.phi[I]) / (2 * h)),
        std::abs(c.d2[I] - (py.phi[I] - my.phi[I]) / (2 * h)) });
      e2 = std::max({ e2, std::abs(c.d11[I] - (px.d1[I] - mx.d1[I]) / (2 * h)),
        std::abs(c.d12[I] - (py.d1[I] - my.d1[I]) / (2 * h)),
        std::abs(c.d12[I] - (px.d2[I] - mx.d2[I]) / (2 * h)),
        std::abs(c.d22[I] - (py.d2[I] - my.d2[I]) / (2 * h)) });
    }
    std::printf(
      "%s basis: first derivatives against centred differences %.2g, second %.2g (of the largest)\n",
      basis == Basis::Quadratic ? "quadratic" : "linear", e1 / scale1, e2 / scale2);
    // Measured, relative to the largest derivative: 3.4e-8 / 2.1e-8 (first, quadratic / linear basis),
    // 8.6e-8 / 3.7e-8 (second): the centred differences' rounding, eps / h.
    for (std::size_t I = 0; I < nodes.size(); ++I)
    {
      EXPECT_NEAR(c.d1[I], (px.phi[I] - mx.phi[I]) / (2 * h), 1e-6 * scale1);
      EXPECT_NEAR(c.d2[I], (py.phi[I] - my.phi[I]) / (2 * h), 1e-6 * scale1);
      EXPECT_NEAR(c.d11[I], (px.d1[I] - mx.d1[I]) / (2 * h), 1e-6 * scale2);
      EXPECT_NEAR(c.d12[I], (py.d1[I] - my.d1[I]) / (2 * h), 1e-6 * scale2);
      EXPECT_NEAR(c.d12[I], (px.d2[I] - mx.d2[I]) / (2 * h), 1e-6 * scale2);
      EXPECT_NEAR(c.d22[I], (py.d2[I] - my.d2[I]) / (2 * h), 1e-6 * scale2);
    }
  }
}

TEST(ShapeFunctions, SupportGrowsUntilWellConditioned)
{
  // A sparse, lopsided neighbourhood: the first radius leaves few nodes with weight.
  auto nodes = randomCloud(24, 3);
  ShapeFunctions tight, guarded;
  evaluateShapeFunctions(nodes, 0.035, Eigen::Vector2d::Zero(), Basis::Quadratic, 1e6, tight);
  shapeFunctionsWithSupportGuard(nodes, 0.035, Eigen::Vector2d::Zero(), Basis::Quadratic, 1e6, guarded);
  std::printf(
    "support guard: radius 0.035 -> %.4g, condition %.3g (limit 1e6)\n", guarded.radius, guarded.condition);
  EXPECT_TRUE(tight.pseudoInverse);
  EXPECT_FALSE(guarded.pseudoInverse);
  EXPECT_GT(guarded.radius, 0.035);
  EXPECT_LT(guarded.condition, 1e6);
}

TEST(ShapeFunctions, CollinearNeighbourhoodFallsBackToPseudoInverse)
{
  // Two rows of points (a strip two points wide): x^2 and y^2 are not separable, A is singular.
  std::vector<Eigen::Vector2d> nodes;
  for (int i = 0; i < 12; ++i)
  {
    nodes.emplace_back(0.01 * (i - 5.5), -0.005);
    nodes.emplace_back(0.01 * (i - 5.5), 0.005);
  }
  ShapeFunctions sf;
  shapeFunctionsWithSupportGuard(nodes, 0.07, Eigen::Vector2d::Zero(), Basis::Quadratic, 1e6, sf);
  EXPECT_TRUE(sf.pseudoInverse);
  double sum = 0, fx = 0, fxx = 0;
  for (std::size_t I = 0; I < nodes.size(); ++I)
  {
    EXPECT_TRUE(std::isfinite(sf.phi[I]) && std::isfinite(sf.d11[I]) && std::isfinite(sf.d22[I]));
    sum += sf.phi[I];
    fx += sf.d1[I] * nodes[I](0);
    fxx += sf.d11[I] * nodes[I](0) * nodes[I](0);
  }
  // The honest bound: the dropped eigen-direction mixes 1 with y^2, so reproduction of the constant
  // degrades from round-off to about 3e-5 (measured 2.6e-5), still far below any geometric error; along the
  // strip x and x^2 stay exact (measured 2.2e-16 and 3.6e-15: bounds at the round-off floor).
  std::printf(
    "collinear fallback: sum-1 = %.3g, d/dx x - 1 = %.3g, d2/dx2 x^2 - 2 = %.3g\n", sum - 1, fx - 1, fxx - 2);
  EXPECT_NEAR(sum, 1.0, 1e-4);
  EXPECT_NEAR(fx, 1.0, 1e-12);
  EXPECT_NEAR(fxx, 2.0, 1e-12);
}
