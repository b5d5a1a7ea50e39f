// Hard cases of the sampling (issue "Numerical stability"): noise, strongly non-uniform density, exact and
// near duplicates. Each states and asserts a measured bound.
#include "MorphPlan.h"
#include "MorphTesting.h"
#include "Shapes.h"

#include <gtest/gtest.h>

#include <algorithm>
#include <cmath>
#include <memory>
#include <random>

using namespace pointmorph;

namespace
{
constexpr double Pi = 3.14159265358979323846;

using morphtesting::finite;
using morphtesting::Morph;
using morphtesting::runMorph;

/// Bend keeping each point's offset z along the bent normal: (s, y, z) -> (s, y) on the arc + z n.
shapes::Points bendWithOffset(const shapes::Points& p, double k)
{
  shapes::Points out(p.size());
  for (std::size_t i = 0; i < p.size() / 3; ++i)
  {
    const double s = p[3 * i], y = p[3 * i + 1], z = p[3 * i + 2];
    const double R = 1.0 / k, a = s * k;
    out[3 * i] = (R - z) * std::sin(a);
    out[3 * i + 1] = y;
    out[3 * i + 2] = R - (R - z) * std::cos(a);
  }
  return out;
}
} // namespace

TEST(HardSampling, Noise)
{
  // Bar 40 x 8 on 1.0 x 0.2 (spacing h = 1/39) bent into a half cylinder; Gaussian noise of sigma = 1% and
  // 5% of h on all three coordinates, on the source only, on the target only, or on the source and carried
  // along by the target (bent with each point's normal offset). The end frame lands on the target in every
  // case (residual update). The mid-frame is compared with the analytic arc of half the curvature: the
  // floor there is the noise the frame must still carry, sqrt(3) sigma / 2 (half of it at t = 0.5) or
  // sqrt(3) sigma (carried as detail). The bending energy density in the interior at t = 1 against the
  // exact beta/2 k^2 shows the sigma / r^2 amplification.
  const auto flat = shapes::barGrid(40, 8, 1.0, 0.2);
  const double h = 1.0 / 39.0, diag = shapes::diagonal(flat.points);
  const auto bent = shapes::bendBar(flat.points, Pi);
  const auto halfArc = shapes::bendBar(flat.points, Pi / 2);
  const double thickness = 0.01 * diag, nu = 0.3;
  const double exactDensity = 0.5 * std::pow(thickness, 3) / (12 * (1 - nu * nu)) * Pi * Pi;
  // Measured, per noise level and variant (source only, target only, carried as detail):
  //   1%: endpoint 1.6e-15 .. 1.6e-15; mid-frame 2.28e-4, 2.64e-4, 4.53e-4 (floors 2.2e-4, 2.2e-4, 4.3e-4);
  //   5%: endpoint 1.6e-15 .. 2.3e-15; mid-frame 1.19e-3, 1.22e-3, 2.21e-3 (floors 1.1e-3, 1.1e-3, 2.2e-3).
  // So the morph itself adds at most ~20% over the noise it has to carry. Interior bending density at t = 1:
  //   1%: +1.8%, +1.4%, +0.2%; 5%: +60%, +47%, +1.8%: noise on one side only is read as curvature (sigma /
  //   r^2), noise carried on both sides cancels in kappa = b - b0.
  for (double fraction : { 0.01, 0.05 })
  {
    const double sigma = fraction * h;
    const auto noisy = shapes::addNoise(flat.points, sigma, 11);
    struct Variant
    {
      const char* name;
      shapes::Points src, tgt;
      double floor;
    } variants[] = {
      { "source only", noisy, bent, 0.5 * std::sqrt(3.0) * sigma / diag },
      { "target only", flat.points, shapes::addNoise(bent, sigma, 12), 0.5 * std::sqrt(3.0) * sigma / diag },
      { "carried as detail", noisy, bendWithOffset(noisy, Pi), std::sqrt(3.0) * sigma / diag },
    };
    for (const Variant& v : variants)
    {
      Morph m = runMorph(v.src, v.tgt);
      ASSERT_TRUE(m.status.ok()) << v.name << ": " << m.status.message;
      ASSERT_TRUE(finite(m.end.positions) && finite(m.mid.positions));
      const double end = shapes::rmsAfterAlignment(m.end.positions, v.tgt) / diag;
      const double mid = shapes::rmsAfterAlignment(m.mid.positions, halfArc) / diag;
      double density = 0;
      int count = 0;
      for (int j = 2; j < 6; ++j)
      {
        for (int i = 5; i < 35; ++i, ++count)
        {
          density += m.end.bendingEnergy[std::size_t(j * 40 + i)];
        }
      }
      density /= count;
      std::printf("noise %.0f%% of h, %s: endpoint %.3g, mid-frame vs the arc %.3g (floor %.3g), interior "
                  "bending density at t = 1 %+.1f%% off\n",
        100 * fraction, v.name, end, mid, v.floor, 100 * (density / exactDensity - 1));
      EXPECT_LT(end, morphtesting::ConvergedEndpoint);
      EXPECT_LT(mid, 1.5 * v.floor + 2e-5); // 2e-5: the clean bar's own mid-frame error is 4e-5 / 2
      const bool oneSided = v.floor < 0.9 * std::sqrt(3.0) * sigma / diag;
      EXPECT_LT(std::abs(density / exactDensity - 1), fraction < 0.02 || !oneSided ? 0.05 : 1.0);
    }
  }
}

TEST(HardSampling, DensityVaryingTenToOne)
{
  // 800 random points on the 1.0 x 0.2 strip with density rising linearly 1 : 10 along x (inverse CDF of
  // a linear density), bent into a half cylinder.
  std::mt19937 rng(5);
  std::uniform_real_distribution<double> U(0.0, 1.0);
  shapes::Points flat;
  for (int i = 0; i < 800; ++i)
  {
    // density f(u) ~ 1 + 9 u on [0, 1]: F(u) = (u + 4.5 u^2) / 5.5.
    const double c = U(rng) * 5.5;
    const double u = (-1.0 + std::sqrt(1.0 + 18.0 * c)) / 9.0;
    flat.insert(flat.end(), { u - 0.5, 0.2 * (U(rng) - 0.5), 0.0 });
  }
  const auto bent = shapes::bendBar(flat, Pi);
  Morph m = runMorph(flat, bent);
  ASSERT_TRUE(m.status.ok()) << m.status.message;
  const double diag = shapes::diagonal(flat);
  const double end = shapes::rmsAfterAlignment(m.end.positions, bent) / diag;
  const double mid = shapes::rmsAfterAlignment(m.mid.positions, shapes::bendBar(flat, Pi / 2)) / diag;
  const auto& st = m.plan->statistics();
  std::printf("density 1:10: pseudo-inverse charts %d, max cond %.3g, growth %.3g; endpoint %.3g, mid %.3g\n",
    st.pseudoInverseCharts, st.maxMomentCondition, st.meanSupportGrowth, end, mid);
  // Measured: no pseudo-inverse chart, max cond(A) 3.5e3, no support growth; endpoint 1.1e-15, mid-frame
  // 4.1e-5 (the uniform 40 x 8 bar: 1.0e-4).
  EXPECT_EQ(st.pseudoInverseCharts, 0);
  EXPECT_LT(end, morphtesting::ConvergedEndpoint);
  EXPECT_LT(mid, 2e-4);
}

TEST(HardSampling, ExactDuplicates)
{
  const auto flat = shapes::barGrid(40, 8, 1.0, 0.2);
  const double diag = shapes::diagonal(flat.points);
  const std::size_t n = flat.points.size() / 3;
  for (int every : { 5, 1 })
  {
    // Every 5th point, or every point, appended a second time (same position in source and target).
    auto src = flat.points;
    std::vector<std::size_t> original;
    for (std::size_t i = 0; i < n; i += std::size_t(every))
    {
      src.insert(src.end(), { flat.points[3 * i], flat.points[3 * i + 1], flat.points[3 * i + 2] });
      original.push_back(i);
    }
    const auto tgt = shapes::bendBar(src, Pi);
    Morph m = runMorph(src, tgt);
    std::printf("duplicates (every %d): %s\n", every, m.status.ok() ? "ok" : m.status.message.c_str());
    ASSERT_TRUE(m.status.ok()) << m.status.message;
    ASSERT_TRUE(finite(m.end.positions) && finite(m.mid.positions));
    const double end = shapes::rmsAfterAlignment(m.end.positions, tgt) / diag;
    double split = 0.0; // a duplicate must move with its original
    for (std::size_t d = 0; d < original.size(); ++d)
    {
      for (int c = 0; c < 3; ++c)
      {
        split = std::max(split,
          std::abs(m.mid.positions[3 * (n + d) + std::size_t(c)] -
            m.mid.positions[3 * original[d] + std::size_t(c)]));
      }
    }
    std::printf("duplicates (every %d): endpoint %.3g, max split of a duplicate pair at t = 0.5 %.3g\n",
      every, end, split / diag);
    // Measured: ok; endpoint 1.7e-15 (every 5th) and 3.4e-8 (every point: every node has a twin, the
    // last step stops on its update below 1e-6 of the diagonal before round-off); a duplicate and its
    // original end bit-identical (split 0): coincident nodes get identical shape functions and identical
    // loads, and their difference mode, although singular, is never excited.
    EXPECT_LT(end, every == 1 ? 3e-7 : morphtesting::ConvergedEndpoint);
    EXPECT_EQ(split, 0.0);
  }
}

TEST(HardSampling, NearDuplicates)
{
  const auto flat = shapes::barGrid(40, 8, 1.0, 0.2);
  const double diag = shapes::diagonal(flat.points), h = 1.0 / 39.0;
  const std::size_t n = flat.points.size() / 3;
  for (double eps : { 1e-3, 1e-6, 1e-9, 1e-12 })
  {
    auto src = flat.points;
    std::mt19937 rng(3);
    std::uniform_real_distribution<double> U(-1.0, 1.0);
    for (std::size_t i = 0; i < n; i += 3)
    {
      src.insert(src.end(),
        { flat.points[3 * i] + eps * h * U(rng), flat.points[3 * i + 1] + eps * h * U(rng),
          flat.points[3 * i + 2] });
    }
    const auto tgt = shapes::bendBar(src, Pi);
    Morph m = runMorph(src, tgt);
    ASSERT_TRUE(m.status.ok()) << eps << ": " << m.status.message;
    ASSERT_TRUE(finite(m.end.positions) && finite(m.mid.positions));
    const double end = shapes::rmsAfterAlignment(m.end.positions, tgt) / diag;
    const double mid = shapes::rmsAfterAlignment(m.mid.positions, shapes::bendBar(src, Pi / 2)) / diag;
    std::printf("near duplicates at %.0e h: endpoint %.3g, mid %.3g, pseudo-inverse charts %d\n", eps, end,
      mid, m.plan->statistics().pseudoInverseCharts);
    // Measured: endpoint 1.7e-15, 2.3e-6, 6.0e-9, 5.6e-9 for 1e-3, 1e-6, 1e-9, 1e-12 h; mid-frame 8.1e-5
    // throughout. At 1e-6 h the pair's difference mode is nearly singular but not exactly (it is at 1e-9
    // and below, where the weights agree to rounding): the regularised solve picks up a little of it, and
    // the nearly singular pairs stop the last step on its update (below 1e-6 of the diagonal) before
    // round-off.
    EXPECT_LT(end, eps > 1e-4 ? morphtesting::ConvergedEndpoint : eps > 1e-7 ? 2e-5 : 6e-8);
    EXPECT_LT(mid, 3e-4);
  }
}
