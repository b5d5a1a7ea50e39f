// Options that change the path but not the end: anchors, heterogeneous materials, detail offsets,
// interpolation between cached steps.
#include "MorphPlan.h"
#include "MorphTesting.h"
#include "Shapes.h"

#include <Eigen/Dense>
#include <gtest/gtest.h>

#include <cmath>
#include <utility>

using namespace pointmorph;

namespace
{
constexpr double Pi = 3.14159265358979323846;

std::unique_ptr<MorphPlan> plan(const shapes::Points& a, const shapes::Points& b, const SolverOptions& s)
{
  Status st;
  auto p = MorphPlan::build(a, GeometryOptions(), st);
  EXPECT_TRUE(p && p->setSolverOptions(s).ok() && p->setTarget(b).ok());
  return p;
}

double maxDiff(const std::vector<double>& a, const std::vector<double>& b)
{
  double m = 0;
  for (std::size_t i = 0; i < a.size(); ++i)
  {
    m = std::max(m, std::abs(a[i] - b[i]));
  }
  return m;
}
} // namespace

TEST(MorphOptions, AnchorRegionFollowsItsRigidPath)
{
  const auto bar = shapes::barGrid(40, 8, 1.0, 0.2);
  const auto bent = shapes::bendBar(bar.points, Pi);
  SolverOptions s;
  s.anchors.assign(bar.points.size() / 3, 0);
  std::vector<int> ids;
  for (std::size_t i = 0; i < s.anchors.size(); ++i)
  {
    if (i % 40 < 3) // the three left-most columns
    {
      s.anchors[i] = 1;
      ids.push_back(int(i));
    }
  }
  auto p = plan(bar.points, bent, s);
  Frame f, end;
  ASSERT_TRUE(p->frame(0.5, f).ok());
  ASSERT_TRUE(p->frame(1.0, end).ok());
  // The anchored columns stay where the interpolated rigid motion of the anchor region puts them.
  std::vector<Eigen::Vector3d> a0, a1;
  for (int i : ids)
  {
    a0.emplace_back(bar.points[3 * i], bar.points[3 * i + 1], bar.points[3 * i + 2]);
    a1.emplace_back(bent[3 * i], bent[3 * i + 1], bent[3 * i + 2]);
  }
  Eigen::Vector3d c0 = Eigen::Vector3d::Zero(), c1 = Eigen::Vector3d::Zero(), cf = Eigen::Vector3d::Zero();
  for (std::size_t k = 0; k < ids.size(); ++k)
  {
    c0 += a0[k];
    c1 += a1[k];
    cf += Eigen::Vector3d(f.positions[3 * ids[k]], f.positions[3 * ids[k] + 1], f.positions[3 * ids[k] + 2]);
  }
  c0 /= double(ids.size());
  c1 /= double(ids.size());
  cf /= double(ids.size());
  const double diag = shapes::diagonal(bar.points);
  const double err = (cf - 0.5 * (c0 + c1)).norm() / diag;
  std::printf(
    "anchored: centroid of the anchor region off its interpolated path by %.3g of diag; endpoint %.3g\n", err,
    maxDiff(end.positions, bent) / diag);
  // Measured: 2.8e-17 and 7.1e-15 (max): the anchors are held on their path to round-off.
  EXPECT_LT(err, 1e-12);
  EXPECT_LT(maxDiff(end.positions, bent) / diag, morphtesting::ConvergedEndpoint);
  // Without anchors the left end is not held there: the free placement moves it more.
  auto q = plan(bar.points, bent, SolverOptions());
  Frame g;
  ASSERT_TRUE(q->frame(0.5, g).ok());
  Eigen::Vector3d cg = Eigen::Vector3d::Zero();
  for (int i : ids)
  {
    cg += Eigen::Vector3d(g.positions[3 * i], g.positions[3 * i + 1], g.positions[3 * i + 2]);
  }
  cg /= double(ids.size());
  const double free = (cg - 0.5 * (c0 + c1)).norm() / diag;
  std::printf("without anchors: the same centroid off the anchors' path by %.3g of diag\n", free);
  // Measured 3.8e-2: without anchors the free rigid placement moves the left end by 4% of the diagonal.
  EXPECT_GT(free, 4e-3);
}

TEST(MorphOptions, HeterogeneousMaterial)
{
  const auto bar = shapes::barGrid(40, 8, 1.0, 0.2);
  // Bend and stretch at once: the in-between strains are incompatible, so the material matters.
  auto target = shapes::bendBar(shapes::stretchX(bar.points, 1.3), Pi / 1.3);
  const std::size_t n = bar.points.size() / 3;
  SolverOptions uniform, scaled, mixed;
  scaled.material.youngsModulusScale.assign(n, 7.0); // a uniform scale of E changes nothing
  mixed.material.youngsModulusScale.assign(n, 1.0);
  for (std::size_t i = 0; i < n; ++i)
  {
    if (i % 40 < 20)
    {
      mixed.material.youngsModulusScale[i] = 100.0; // left half much stiffer
    }
  }
  Frame fu, fs, fm, em;
  ASSERT_TRUE(plan(bar.points, target, uniform)->frame(0.5, fu).ok());
  ASSERT_TRUE(plan(bar.points, target, scaled)->frame(0.5, fs).ok());
  auto pm = plan(bar.points, target, mixed);
  ASSERT_TRUE(pm->frame(0.5, fm).ok());
  ASSERT_TRUE(pm->frame(1.0, em).ok());
  const double diag = shapes::diagonal(bar.points);
  std::printf("material: uniform x7 vs uniform %.3g, stiff-left vs uniform %.3g, endpoint %.3g\n",
    maxDiff(fs.positions, fu.positions) / diag, maxDiff(fm.positions, fu.positions) / diag,
    maxDiff(em.positions, target) / diag);
  // Measured 2.8e-14: the scale changes the arithmetic only, and the mid-frame (two iterations a step)
  // carries that rounding through the solves.
  EXPECT_LT(maxDiff(fs.positions, fu.positions) / diag, 3e-13);
  // Measured 4.0e-4: the stiff half keeps its interpolated strains, the soft half takes the misfit, in
  // the shell and in the fine level, whose edges weigh the same stiffness (with uniform edge weights
  // 1.7e-5: the fine level's kinematic turns know no material).
  EXPECT_GT(maxDiff(fm.positions, fu.positions) / diag, 1e-4);
  // Measured 1.3e-15 (max).
  EXPECT_LT(maxDiff(em.positions, target) / diag, morphtesting::ConvergedEndpoint);
}

TEST(MorphOptions, DetailOffsetsLandExactlyOnTheTarget)
{
  // Coarse nodes: the node approximant cannot carry every surfel, the detail offsets do.
  const auto bar = shapes::barGrid(60, 12, 1.0, 0.2);
  const auto bent = shapes::bendBar(bar.points, Pi);
  const double diag = shapes::diagonal(bar.points);
  for (bool detail : { true, false })
  {
    Status st;
    GeometryOptions g;
    g.numberOfNodes = 200;
    auto p = MorphPlan::build(bar.points, g, st);
    ASSERT_TRUE(p);
    SolverOptions s;
    s.detailOffsets = detail;
    ASSERT_TRUE(p->setSolverOptions(s).ok());
    ASSERT_TRUE(p->setTarget(bent).ok());
    Frame f0, f1;
    ASSERT_TRUE(p->frame(0.0, f0).ok());
    ASSERT_TRUE(p->frame(1.0, f1).ok());
    std::printf("200 nodes, detail offsets %s: t=0 off by %.3g, t=1 off by %.3g of diag\n",
      detail ? "on" : "off", maxDiff(f0.positions, bar.points) / diag, maxDiff(f1.positions, bent) / diag);
    EXPECT_LT(maxDiff(f0.positions, bar.points) / diag, 1e-12);
    // Measured: 4.7e-15 with detail offsets (round-off), 2.3e-4 without (the approximant's own error).
    EXPECT_LT(maxDiff(f1.positions, bent) / diag, detail ? morphtesting::ConvergedEndpoint : 1e-3);
    if (!detail)
    {
      EXPECT_GT(maxDiff(f1.positions, bent) / diag, 5e-5);
    }
  }
}

TEST(MorphOptions, FrameCacheGivesTheDirectFrames)
{
  // The frame cache combines cached jets; without it a frame sums the K neighbours of the Hermite-
  // interpolated node positions. The jet is linear in the node values, so both agree to rounding:
  // positions, energy densities, totals, at cached steps and between them.
  const auto bar = shapes::barGrid(60, 12, 1.0, 0.2);
  const auto bent = shapes::bendBar(bar.points, Pi);
  const double diag = shapes::diagonal(bar.points);
  SolverOptions cached, direct;
  direct.frameCache = false;
  auto a = plan(bar.points, bent, cached);
  auto b = plan(bar.points, bent, direct);
  ASSERT_TRUE(a && b);
  for (double t : { 0.0, 0.13, 0.4, 0.5, 0.77, 1.0 })
  {
    Frame fa, fb;
    ASSERT_TRUE(a->frame(t, fa).ok());
    ASSERT_TRUE(b->frame(t, fb).ok());
    ASSERT_EQ(fa.positions.size(), fb.positions.size());
    double maxBending = 0;
    for (double e : fb.bendingEnergy)
    {
      maxBending = std::max(maxBending, e);
    }
    std::printf(
      "t = %.2f: positions differ by %.2g of the diagonal, bending density by %.2g relative, totals "
      "by %.2g and %.2g of the total bending\n",
      t, maxDiff(fa.positions, fb.positions) / diag,
      maxDiff(fa.bendingEnergy, fb.bendingEnergy) / std::max(maxBending, 1e-300),
      std::abs(fa.totalBendingEnergy - fb.totalBendingEnergy) / std::max(fb.totalBendingEnergy, 1e-300),
      std::abs(fa.totalStretchingEnergy - fb.totalStretchingEnergy) /
        std::max(fb.totalBendingEnergy, 1e-300));
    // Measured: positions 0 .. 1.6e-16 of the diagonal; bending densities 0 .. 4.0e-13 relative to the
    // largest (a density squares a curvature difference b - b0, whose cancellation amplifies the rounding
    // of the positions); totals 0 .. 2.6e-15 (bending) and 0 .. 2.4e-14 (stretching) of the total bending.
    // Bounds at the round-off floor: the two paths sum in a different order.
    EXPECT_LT(maxDiff(fa.positions, fb.positions) / diag, 1e-13) << "t = " << t;
    EXPECT_LT(maxDiff(fa.bendingEnergy, fb.bendingEnergy), 1e-11 * maxBending + 1e-300) << "t = " << t;
    EXPECT_NEAR(fa.totalBendingEnergy, fb.totalBendingEnergy, 1e-12 * std::abs(fb.totalBendingEnergy));
    EXPECT_NEAR(
      fa.totalStretchingEnergy, fb.totalStretchingEnergy, 1e-12 * std::abs(fb.totalBendingEnergy) + 1e-300);
  }
  EXPECT_GT(a->statistics().frameCacheBytes, 0u);
  EXPECT_EQ(b->statistics().frameCacheBytes, 0u);
}

TEST(MorphOptions, FrameCacheBudgetDecidesWhetherTheCacheIsKept)
{
  // The bar 60 x 12 at 5 steps: 6 states x 2 jets x 720 surfels x sizeof(ApproximantJet). A budget just
  // above that keeps the cache, just below (or 0) skips it; the frames are the same to rounding either
  // way (FrameCacheGivesTheDirectFrames), so the budget only trades memory for time.
  const auto bar = shapes::barGrid(60, 12, 1.0, 0.2);
  const auto bent = shapes::bendBar(bar.points, Pi);
  SolverOptions kept;
  auto a = plan(bar.points, bent, kept);
  ASSERT_TRUE(a);
  Frame fa;
  ASSERT_TRUE(a->frame(0.4, fa).ok());
  const std::size_t bytes = a->statistics().frameCacheBytes;
  std::printf("frame cache of the bar 60 x 12: %zu bytes (%.0f per surfel)\n", bytes, bytes / 720.0);
  ASSERT_GT(bytes, 0u);
  const double mib = double(bytes) / double(1 << 20);
  for (const auto& [budget, expectKept] :
    { std::pair<double, bool>{ 1.01 * mib, true }, { 0.99 * mib, false }, { 0.0, false } })
  {
    SolverOptions s;
    s.frameCacheBudget = budget;
    auto p = plan(bar.points, bent, s);
    ASSERT_TRUE(p);
    Frame f;
    ASSERT_TRUE(p->frame(0.4, f).ok());
    EXPECT_EQ(p->statistics().frameCacheBytes, expectKept ? bytes : 0u) << "budget " << budget << " MiB";
    EXPECT_LT(maxDiff(f.positions, fa.positions), 1e-13) << "budget " << budget << " MiB";
  }
  // A budget that is negative, not a number or beyond the rule is refused with its name.
  SolverOptions bad;
  for (double v : { -1.0, std::nan(""), 2e6 })
  {
    bad.frameCacheBudget = v;
    const Status s = a->setSolverOptions(bad);
    EXPECT_EQ(s.code, Status::Code::InvalidInput) << v;
    EXPECT_NE(s.message.find("FrameCacheBudget"), std::string::npos) << s.message;
  }
}
