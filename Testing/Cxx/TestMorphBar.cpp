// The bar of docs/Design.md section 5: a 40 x 8 grid on 1.0 x 0.2 bent into a half cylinder.
#include "MorphPlan.h"
#include "MorphTesting.h"
#include "Numerics/Parallel.h"
#include "Shapes.h"

#include <Eigen/Geometry>
#include <gtest/gtest.h>

#include <algorithm>
#include <cmath>

using namespace pointmorph;

namespace
{
constexpr double Pi = 3.14159265358979323846;

struct BarCase
{
  shapes::Mesh flat = shapes::barGrid(40, 8, 1.0, 0.2);
  shapes::Points bent = shapes::bendBar(flat.points, Pi);
  double diag = shapes::diagonal(flat.points);
};

std::unique_ptr<MorphPlan> makePlan(const BarCase& bar, const GeometryOptions& g, const SolverOptions& s)
{
  Status st;
  auto plan = MorphPlan::build(bar.flat.points, g, st);
  EXPECT_TRUE(st.ok()) << st.message;
  EXPECT_TRUE(plan->setSolverOptions(s).ok());
  EXPECT_TRUE(plan->setTarget(bar.bent).ok());
  return plan;
}
} // namespace

TEST(MorphBar, CorrectedMethodMeetsTheDesignNumbers)
{
  BarCase bar;
  GeometryOptions g;
  SolverOptions s;
  auto plan = makePlan(bar, g, s);
  Frame f1, fmid, f0;
  ASSERT_TRUE(plan->frame(1.0, f1).ok());
  ASSERT_TRUE(plan->frame(0.5, fmid).ok());
  ASSERT_TRUE(plan->frame(0.0, f0).ok());
  const double end = shapes::rmsAfterAlignment(f1.positions, bar.bent) / bar.diag;
  const double mid =
    shapes::rmsAfterAlignment(fmid.positions, shapes::bendBar(bar.flat.points, Pi / 2)) / bar.diag;
  const double edges = shapes::edgeLengthRms(fmid.positions, bar.flat.points, bar.flat.edges);
  const auto blend = linearBlend(bar.flat.points, bar.bent, 0.5);
  const double blendEdges = shapes::edgeLengthRms(blend, bar.flat.points, bar.flat.edges);
  std::printf(
    "bar: endpoint %.3g, mid-frame %.3g, edge RMS %.3g, blend edge RMS %.3g\n", end, mid, edges, blendEdges);
  // Measured: endpoint 1.6e-15 (round-off), mid-frame 1.0e-4, edge RMS 2.7e-4 against 0.097 for the blend.
  EXPECT_LT(end, morphtesting::ConvergedEndpoint);
  EXPECT_LT(mid, 3e-4);
  EXPECT_LT(edges, 2e-3);
  EXPECT_GT(blendEdges, 100.0 * edges);
  // t = 0 is the source exactly; t = 1 lands on the target in place (not only up to a rigid motion).
  for (std::size_t i = 0; i < f0.positions.size(); ++i)
  {
    EXPECT_NEAR(f0.positions[i], bar.flat.points[i], 1e-12);
  }
  double maxStart = 0.0, maxEnd = 0.0;
  for (std::size_t i = 0; i < f1.positions.size(); ++i)
  {
    maxStart = std::max(maxStart, std::abs(f0.positions[i] - bar.flat.points[i]));
    maxEnd = std::max(maxEnd, std::abs(f1.positions[i] - bar.bent[i]));
  }
  std::printf("bar: t = 0 off the source by %.3g, t = 1 off the target in place by %.3g of diag (max)\n",
    maxStart / bar.diag, maxEnd / bar.diag);
  EXPECT_LT(maxEnd / bar.diag, morphtesting::ConvergedEndpoint);
  // Energy densities in the interior (away from the boundary's one-sided supports): an isometric bend
  // has bending density beta/2 k^2 (kappa = [k, 0, 0], D11 = 1 for a unit metric) at t = 1 and a
  // quarter of it at t = 0.5; the stretching density is a small fraction of it.
  const double h = 0.01 * bar.diag, nu = 0.3;
  const double beta = h * h * h / (12 * (1 - nu * nu));
  const double exact = 0.5 * beta * Pi * Pi;
  double b1 = 0, bm = 0, s1 = 0;
  int count = 0;
  for (int j = 2; j < 6; ++j)
  {
    for (int i = 5; i < 35; ++i, ++count)
    {
      b1 += f1.bendingEnergy[j * 40 + i];
      bm += fmid.bendingEnergy[j * 40 + i];
      s1 += f1.stretchingEnergy[j * 40 + i];
    }
  }
  b1 /= count;
  bm /= count;
  s1 /= count;
  std::printf("bar interior densities: bending %.4g (exact %.4g), mid %.4g, stretching %.3g; total bending "
              "at t = 0.5 over t = 1: %.5f\n",
    b1, exact, bm, s1, fmid.totalBendingEnergy / f1.totalBendingEnergy);
  EXPECT_NEAR(b1, exact, 0.02 * exact);
  EXPECT_NEAR(bm, 0.25 * exact, 0.02 * 0.25 * exact);
  EXPECT_LT(s1, 0.05 * b1);
  // The totals too (boundary included): half the curvature, a quarter of the bending energy. Measured
  // 0.2503.
  EXPECT_NEAR(fmid.totalBendingEnergy / f1.totalBendingEnergy, 0.25, 0.003);
}

TEST(MorphBar, ArbitraryTimeBetweenStepsIsOnTheArc)
{
  BarCase bar;
  auto plan = makePlan(bar, GeometryOptions(), SolverOptions());
  Frame f;
  ASSERT_TRUE(plan->frame(0.37, f).ok());
  // Served by Hermite interpolation of the cached path: no solve.
  EXPECT_EQ(f.diagnostics.solves, 0);
  const auto arc = shapes::bendBar(bar.flat.points, 0.37 * Pi);
  const double err = shapes::rmsAfterAlignment(f.positions, arc) / bar.diag;
  // Converging that frame at t with two more Gauss-Newton iterations changes it by less than its error.
  SolverOptions exact;
  exact.frameIterations = 2;
  auto converged = makePlan(bar, GeometryOptions(), exact);
  Frame g;
  ASSERT_TRUE(converged->frame(0.37, g).ok());
  EXPECT_EQ(g.diagnostics.solves, 2);
  const double errConverged = shapes::rmsAfterAlignment(g.positions, arc) / bar.diag;
  const double gap = shapes::rmsAfterAlignment(f.positions, g.positions) / bar.diag;
  std::printf("bar t=0.37: interpolated %.3g, converged %.3g, gap %.3g\n", err, errConverged, gap);
  EXPECT_LT(err, 3e-4);
  EXPECT_LT(errConverged, 3e-4);
  EXPECT_LT(gap, 1e-4);
}

TEST(MorphBar, PaperReadingIsWorse)
{
  BarCase bar;
  GeometryOptions g;
  SolverOptions corrected, naive;
  naive.update = UpdateRule::NaiveIncrement;
  auto a = makePlan(bar, g, corrected);
  auto b = makePlan(bar, g, naive);
  Frame fa, fb;
  ASSERT_TRUE(a->frame(1.0, fa).ok());
  ASSERT_TRUE(b->frame(1.0, fb).ok());
  const double ea = shapes::rmsAfterAlignment(fa.positions, bar.bent) / bar.diag;
  const double eb = shapes::rmsAfterAlignment(fb.positions, bar.bent) / bar.diag;
  std::printf("bar endpoint: corrected %.3g, naive increments %.3g\n", ea, eb);
  // Measured: corrected 1.6e-15 (round-off), naive increments 1.5e-2. The naive miss must stay a real
  // miss: 15x the corrected method's own mid-frame error (1e-4), not only above the round-off of ea.
  EXPECT_LT(ea, morphtesting::ConvergedEndpoint);
  EXPECT_GT(eb, 1.5e-3);
}

TEST(MorphBar, ResultsDoNotDependOnTheThreadCount)
{
  BarCase bar;
  Frame a, b;
  setThreadCount(2);
  {
    auto plan = makePlan(bar, GeometryOptions(), SolverOptions());
    ASSERT_TRUE(plan->frame(0.5, a).ok());
  }
  setThreadCount(1);
  {
    auto plan = makePlan(bar, GeometryOptions(), SolverOptions());
    ASSERT_TRUE(plan->frame(0.5, b).ok());
  }
  setThreadCount(2);
  ASSERT_EQ(a.positions.size(), b.positions.size());
  for (std::size_t i = 0; i < a.positions.size(); ++i)
  {
    ASSERT_EQ(a.positions[i], b.positions[i]) << "bit-identical frames expected at " << i;
  }
}

// The frames' normals: unit vectors, oriented by the reference normals once at t = 0 and kept along the
// path, so that the flat bar's +z side becomes the half cylinder's inner side (the bend is towards +z:
// the axis is the line x = 0, z = 1/pi), and placed like the positions (at t = 1 in place).
TEST(MorphBar, NormalsAreTheCylindersAndKeepTheReferenceSide)
{
  BarCase bar;
  auto plan = makePlan(bar, GeometryOptions(), SolverOptions());
  const std::size_t n = bar.flat.points.size() / 3;
  std::vector<double> up(3 * n, 0.0);
  for (std::size_t i = 0; i < n; ++i)
  {
    up[3 * i + 2] = 1.0;
  }
  ASSERT_TRUE(plan->setReferenceNormals(up).ok());
  EXPECT_FALSE(plan->setReferenceNormals(std::vector<double>(3, 1.0)).ok()); // wrong count refused
  Frame f0, fh, f1;
  ASSERT_TRUE(plan->frame(0.0, f0).ok());
  ASSERT_TRUE(plan->frame(0.5, fh).ok());
  ASSERT_TRUE(plan->frame(1.0, f1).ok());
  const auto worstAngle = [&](const Frame& f, double k, double& unitError) {
    double worst = 0.0;
    unitError = 0.0;
    for (std::size_t i = 0; i < n; ++i)
    {
      const Eigen::Vector3d m(f.normals[3 * i], f.normals[3 * i + 1], f.normals[3 * i + 2]);
      const double a = k * bar.flat.points[3 * i];
      const Eigen::Vector3d exact(-std::sin(a), 0.0, std::cos(a)); // towards the axis
      unitError = std::max(unitError, std::abs(m.norm() - 1.0));
      worst = std::max(worst, std::atan2(m.cross(exact).norm(), m.dot(exact)));
    }
    return worst;
  };
  double u0, uh, u1;
  const double a0 = worstAngle(f0, 0.0, u0), ah = worstAngle(fh, Pi / 2, uh), a1 = worstAngle(f1, Pi, u1);
  std::printf("bar normals: worst angle %.3g (t = 0), %.3g (t = 0.5), %.3g rad (t = 1); unit length off by "
              "%.2g\n",
    a0, ah, a1, std::max({ u0, uh, u1 }));
  // Measured: 0 at t = 0 (the flat bar's chart normals are exact), 1.4e-3 at t = 0.5 and 6.1e-4 rad at
  // t = 1. The positions at t = 1 are the target's to round-off (detail offsets), the normals are the
  // quadratic MLS approximant's: its error on the cylinder, largest at the one-sided boundary supports.
  EXPECT_LT(a0, 1e-12);
  EXPECT_LT(ah, 1e-2);
  EXPECT_LT(a1, 5e-3);
  EXPECT_LT(std::max({ u0, uh, u1 }), 1e-14); // unit vectors to round-off
  // The opposite reference flips every normal and nothing else.
  for (double& v : up)
  {
    v = -v;
  }
  ASSERT_TRUE(plan->setReferenceNormals(up).ok());
  Frame g1;
  ASSERT_TRUE(plan->frame(1.0, g1).ok());
  EXPECT_EQ(g1.positions, f1.positions);
  EXPECT_EQ(g1.diagnostics.solves, 0); // the path stayed cached
  for (std::size_t i = 0; i < g1.normals.size(); ++i)
  {
    EXPECT_EQ(g1.normals[i], -f1.normals[i]);
  }
}

// The path's energy range, in every frame: known at t = 0 (where every energy is 0), the same at every t,
// and holding the later frames' energies: the bottom at or below each frame's smallest value, the top
// (the 99th percentile of all points of the cached states) above the interior's exact bending density
// at t = 1 and above all but the hottest few percent of any frame's points.
TEST(MorphBar, EnergyRangeHoldsOverThePath)
{
  BarCase bar;
  auto plan = makePlan(bar, GeometryOptions(), SolverOptions());
  Frame f0;
  ASSERT_TRUE(plan->frame(0.0, f0).ok());
  const double* s = f0.stretchingEnergyRange;
  const double* b = f0.bendingEnergyRange;
  const double h = 0.01 * bar.diag, nu = 0.3;
  const double exact = 0.5 * h * h * h / (12 * (1 - nu * nu)) * Pi * Pi; // interior bending at t = 1
  std::printf("bar energy range: stretching [%.3g, %.3g], bending [%.3g, %.3g] (interior bending at t = 1: "
              "%.3g); t = 0 energies max %.3g\n",
    s[0], s[1], b[0], b[1], exact, *std::max_element(f0.bendingEnergy.begin(), f0.bendingEnergy.end()));
  // At t = 0 the energies are 0 (the source), the range is not.
  EXPECT_EQ(*std::max_element(f0.bendingEnergy.begin(), f0.bendingEnergy.end()), 0.0);
  // Measured: bending top 1.003 times the interior's exact value (the top 1% are t = 1 boundary points),
  // stretching top 0.23 of the bending top (the boundary's one-sided supports stretch a little).
  EXPECT_GT(b[1], 0.9 * exact);
  EXPECT_LT(b[1], 3.0 * exact);
  EXPECT_GT(s[1], 0.0);
  EXPECT_LT(s[1], b[1]);
  EXPECT_EQ(b[0], 0.0);
  for (double t : { 0.25, 0.37, 0.5, 0.75, 1.0 })
  {
    Frame f;
    ASSERT_TRUE(plan->frame(t, f).ok());
    EXPECT_EQ(f.bendingEnergyRange[0], b[0]);
    EXPECT_EQ(f.bendingEnergyRange[1], b[1]);
    EXPECT_EQ(f.stretchingEnergyRange[1], s[1]);
    const auto within = [](const std::vector<double>& e, const double* r) {
      return double(std::count_if(e.begin(), e.end(), [&](double v) { return v >= r[0] && v <= r[1]; })) /
        double(e.size());
    };
    const double inB = within(f.bendingEnergy, b), inS = within(f.stretchingEnergy, s);
    std::printf("  t = %.2f: %.1f%% of bending, %.1f%% of stretching densities inside the range\n", t,
      100 * inB, 100 * inS);
    // Measured: all points inside up to t = 0.5, 94.1% (bending) and 97.8% (stretching) at t = 1.
    EXPECT_GT(inB, 0.9);
    EXPECT_GT(inS, 0.9);
  }
}
