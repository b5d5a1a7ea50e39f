// The fine level of a frame (Core/Morph/FineLevel.h): its rotation fit against the SVD's polar
// decomposition, and the level against frames whose answer is known: the ends, a rigid motion (every
// term of its energy met exactly) and a frame with mesh-scale noise on top of that motion.
#include "MorphPlan.h"
#include "Morph/FineLevel.h"
#include "Shapes.h"

#include <Eigen/Dense>
#include <Eigen/Geometry>
#include <gtest/gtest.h>

#include <algorithm>
#include <cmath>
#include <cstdio>
#include <memory>
#include <random>

using namespace pointmorph;

namespace
{
Eigen::Matrix3d svdRotation(const Eigen::Matrix3d& M)
{
  const Eigen::JacobiSVD<Eigen::Matrix3d> svd(M, Eigen::ComputeFullU | Eigen::ComputeFullV);
  Eigen::Matrix3d U = svd.matrixU();
  if ((U * svd.matrixV().transpose()).determinant() < 0.0)
  {
    U.col(2) = -U.col(2);
  }
  return U * svd.matrixV().transpose();
}

Points toPoints(const std::vector<double>& xyz)
{
  Points p;
  for (std::size_t i = 0; i + 2 < xyz.size(); i += 3)
  {
    p.emplace_back(xyz[i], xyz[i + 1], xyz[i + 2]);
  }
  return p;
}

// The bar 40 x 8 bent by 180 degrees, and its plan with the target set.
struct BentBar
{
  shapes::Mesh bar = shapes::barGrid(40, 8, 1.0, 0.2);
  shapes::Points target = shapes::bendBar(bar.points, 3.14159265358979323846);
  std::unique_ptr<MorphPlan> plan;
  BentBar()
  {
    Status st;
    plan = MorphPlan::build(bar.points, GeometryOptions(), st);
    if (plan && !plan->setTarget(target))
    {
      plan.reset();
    }
  }
};

double maxDistance(const Points& a, const Points& b)
{
  double d = 0.0;
  for (std::size_t i = 0; i < a.size(); ++i)
  {
    d = std::max(d, (a[i] - b[i]).norm());
  }
  return d;
}

// A rigid motion of the 1-radius sphere: turned by 110 degrees about a tilted axis and moved.
struct RigidPair
{
  Points source, target;
  Eigen::AngleAxisd turn{ 110.0 * M_PI / 180.0, Eigen::Vector3d(1.0, 2.0, 0.5).normalized() };
  Eigen::Vector3d move{ 0.3, -1.2, 2.0 };
  RigidPair()
  {
    source = toPoints(shapes::sphere(1.0, 0.08));
    for (const auto& p : source)
    {
      target.push_back(turn * p + move);
    }
  }
  Points at(double t) const
  {
    const Eigen::AngleAxisd r(t * turn.angle(), turn.axis());
    Points y;
    for (const auto& p : source)
    {
      y.push_back(r * p + t * move);
    }
    return y;
  }
};
} // namespace

TEST(TestFineLevel, NearestRotationIsThePolarRotation)
{
  std::mt19937 rng(3);
  std::normal_distribution<double> g;
  double worst = 0.0, worstDet = 0.0;
  for (int k = 0; k < 3000; ++k)
  {
    Eigen::Matrix3d M;
    for (int i = 0; i < 9; ++i)
    {
      M(i / 3, i % 3) = g(rng);
    }
    if (k % 3 == 1) // rank 2: a neighbourhood on a plane
    {
      const Eigen::Vector3d n = Eigen::Vector3d(g(rng), g(rng), g(rng)).normalized();
      M = M * (Eigen::Matrix3d::Identity() - n * n.transpose());
    }
    else if (k % 3 == 2) // a rotation times a stretch close to isotropic (near-equal singular values)
    {
      const Eigen::Matrix3d R = Eigen::Quaterniond(g(rng), g(rng), g(rng), g(rng)).normalized().matrix();
      M = R * (Eigen::Matrix3d::Identity() + 1e-3 * (M + M.transpose()));
    }
    const Eigen::Matrix3d R = nearestRotation(M);
    worst = std::max(worst, (R - svdRotation(M)).norm());
    worstDet = std::max(
      worstDet, std::abs(R.determinant() - 1.0) + (R.transpose() * R - Eigen::Matrix3d::Identity()).norm());
  }
  // Measured 6.4e-10 (near-equal singular values: the closed-form eigenvectors are the least accurate
  // there, and the rotation depends on them least) and 1.1e-15.
  EXPECT_LT(worst, 5e-9);
  EXPECT_LT(worstDet, 1e-13);
  // Degenerate input: no direction at all, or one.
  EXPECT_TRUE(nearestRotation(Eigen::Matrix3d::Zero()).allFinite());
  const Eigen::Matrix3d line = Eigen::Vector3d(1, 2, 3) * Eigen::Vector3d(0, 1, 0).transpose();
  const Eigen::Matrix3d Rl = nearestRotation(line);
  EXPECT_NEAR(Rl.determinant(), 1.0, 1e-12);
  EXPECT_NEAR((Rl * Eigen::Vector3d(0, 1, 0) - Eigen::Vector3d(1, 2, 3).normalized()).norm(), 0.0, 1e-12);
}

TEST(TestFineLevel, KeepsTheEndsAndARigidMotion)
{
  const RigidPair pair;
  FineLevel fine;
  ASSERT_TRUE(fine.build(pair.source, pair.target));
  ASSERT_TRUE(fine.ready());
  for (double t : { 1e-9, 0.25, 0.5, 0.75, 1.0 - 1e-9 })
  {
    Points y = pair.at(t);
    const Points exact = y;
    fine.refine(t, y);
    // Every edge takes its rigidly turned vector and every anchor is met: measured up to 1.2e-12, the
    // round-off of a system whose weak anchor (FineAnchorWeight 1e-4 of the median edge weight) leaves
    // it conditioned about 1e4 times the edges' Laplacian's nonzero modes.
    EXPECT_LT(maxDistance(y, exact), 1e-11) << "t = " << t;
  }
  Points y = pair.source;
  fine.refine(0.0, y);
  EXPECT_LT(maxDistance(y, pair.source), 1e-11); // measured 1.2e-12
  y = pair.target;
  fine.refine(1.0, y);
  EXPECT_LT(maxDistance(y, pair.target), 1e-11);
}

TEST(TestFineLevel, RemovesMeshScaleNoiseFromAFrame)
{
  // The rigid frame at t = 0.4 with independent noise of 2% of the point spacing at every point (what
  // offsets blended over a coarse approximant leave): the level takes most of it out, since the
  // neighbourhoods' rotations still see the motion and the edges pull each point back.
  const RigidPair pair;
  FineLevel fine;
  ASSERT_TRUE(fine.build(pair.source, pair.target));
  std::mt19937 rng(5);
  std::normal_distribution<double> g(0.0, 0.02 * 0.08);
  const Points exact = pair.at(0.4);
  Points y = exact;
  for (auto& p : y)
  {
    p += Eigen::Vector3d(g(rng), g(rng), g(rng));
  }
  double before = 0.0, after = 0.0;
  for (std::size_t i = 0; i < y.size(); ++i)
  {
    before += (y[i] - exact[i]).squaredNorm();
  }
  fine.refine(0.4, y);
  for (std::size_t i = 0; i < y.size(); ++i)
  {
    after += (y[i] - exact[i]).squaredNorm();
  }
  // Measured: the rms distance falls to 0.17 of the noise's.
  EXPECT_LT(std::sqrt(after / before), 0.35);
}

TEST(TestFineLevel, BadInputIsRefused)
{
  FineLevel fine;
  EXPECT_FALSE(fine.build(Points(2, Eigen::Vector3d::Zero()), Points(2, Eigen::Vector3d::Zero())));
  const RigidPair pair;
  Points shorter(pair.target.begin(), pair.target.end() - 1);
  EXPECT_FALSE(fine.build(pair.source, shorter));
  EXPECT_FALSE(fine.ready());
  // Every point at one place: no edge, only the anchors; the frame stays as it is.
  const Points same(50, Eigen::Vector3d(1, 2, 3));
  ASSERT_TRUE(fine.build(same, same));
  Points y = same;
  fine.refine(0.5, y);
  EXPECT_LT(maxDistance(y, same), 1e-12);
}

TEST(TestFineLevel, IsAFrameStageThatKeepsThePath)
{
  // The bar 40 x 8 bent by 180 degrees. Turning the fine level off and on again re-solves nothing (no
  // factorisation), changes the in-between frames only, and leaves both ends exact.
  const BentBar bent;
  ASSERT_TRUE(bent.plan);
  MorphPlan* plan = bent.plan.get();
  const shapes::Points& target = bent.target;
  Frame withFine, end, start;
  ASSERT_TRUE(plan->frame(0.5, withFine));
  ASSERT_TRUE(plan->frame(1.0, end));
  ASSERT_TRUE(plan->frame(0.0, start));
  const int factorizations = plan->statistics().factorizations;
  SolverOptions off;
  off.fineLevel = false;
  ASSERT_TRUE(plan->setSolverOptions(off));
  Frame shell, endOff, startOff;
  ASSERT_TRUE(plan->frame(0.5, shell));
  ASSERT_TRUE(plan->frame(1.0, endOff));
  ASSERT_TRUE(plan->frame(0.0, startOff));
  EXPECT_EQ(plan->statistics().factorizations, factorizations);
  EXPECT_EQ(end.positions, endOff.positions);
  EXPECT_EQ(start.positions, startOff.positions);
  double moved = 0.0, toTarget = 0.0;
  for (std::size_t i = 0; i < shell.positions.size(); ++i)
  {
    moved = std::max(moved, std::abs(shell.positions[i] - withFine.positions[i]));
    toTarget = std::max(toTarget, std::abs(end.positions[i] - target[i]));
  }
  const double diag = shapes::diagonal(bent.bar.points);
  // Measured: the fine level moves the mid-frame by 1.3e-4 of the diagonal; the end is the target to 5e-16.
  std::printf("fine level moves the mid-frame by %.2g of the diagonal; end to target %.2g\n", moved / diag,
    toTarget / diag);
  EXPECT_GT(moved / diag, 1e-6);
  EXPECT_LT(moved / diag, 1e-3);
  EXPECT_LT(toTarget / diag, 1e-12);
  ASSERT_TRUE(plan->setSolverOptions(SolverOptions()));
  Frame again;
  ASSERT_TRUE(plan->frame(0.5, again));
  EXPECT_EQ(plan->statistics().factorizations, factorizations);
  EXPECT_EQ(again.positions, withFine.positions);
}

TEST(TestFineLevel, CorrectionsAreExactAtTheStatesAndInterpolatedBetween)
{
  // The bar 40 x 8 bent by 180 degrees, 5 continuation steps: at a state (t = 0.4) the frame is the fine
  // level of the shell's frame exactly; at t = 0.5, between states, it is the Hermite interpolation of
  // the states' corrections, close to the exact refinement. Compared centred (the rigid placement
  // follows each frame's own centroid).
  const BentBar bent;
  ASSERT_TRUE(bent.plan);
  MorphPlan* plan = bent.plan.get();
  FineLevel fine;
  ASSERT_TRUE(fine.build(toPoints(bent.bar.points), toPoints(bent.target)));
  const auto points = [](const Frame& f) { return toPoints(f.positions); };
  const auto centred = [](Points p) {
    Eigen::Vector3d c = Eigen::Vector3d::Zero();
    for (const auto& x : p)
    {
      c += x;
    }
    c /= double(p.size());
    for (auto& x : p)
    {
      x -= c;
    }
    return p;
  };
  const double diag = shapes::diagonal(bent.bar.points);
  double offAt[2] = { 0.0, 0.0 }, correction[2] = { 0.0, 0.0 };
  const double times[2] = { 0.4, 0.5 };
  for (int k = 0; k < 2; ++k)
  {
    SolverOptions on, off;
    off.fineLevel = false;
    Frame shellFrame, fineFrame;
    ASSERT_TRUE(plan->setSolverOptions(off));
    ASSERT_TRUE(plan->frame(times[k], shellFrame));
    ASSERT_TRUE(plan->setSolverOptions(on));
    ASSERT_TRUE(plan->frame(times[k], fineFrame));
    Points exact = points(shellFrame);
    fine.refine(times[k], exact);
    const Points a = centred(points(fineFrame)), b = centred(exact), c = centred(points(shellFrame));
    offAt[k] = maxDistance(a, b) / diag;
    correction[k] = maxDistance(b, c) / diag;
  }
  std::printf("fine level: at the state t = 0.4 %.2g of the diagonal from the exact refinement (correction "
              "%.2g); between, at t = 0.5, %.2g (correction %.2g)\n",
    offAt[0], correction[0], offAt[1], correction[1]);
  // Measured: 5e-16 at the state, 3.3e-6 at t = 0.5 against a correction of 1.6e-4.
  EXPECT_LT(offAt[0], 1e-12);
  EXPECT_LT(offAt[1], 0.2 * correction[1]);
  EXPECT_GT(correction[1], 1e-5);
}

TEST(TestFineLevel, TurnsPastHalfATurnTheWayTheFrameTurns)
{
  // A narrow bar (1 x 0.04, its long edges nearly straight helices) twisted by 3 pi end to end: its ends
  // turn by 270 degrees, which a logarithm takes as 90 degrees the other way. The kinematic turn takes
  // the branch nearest the frame's own turn, so the exact half twist (3 pi / 2) is kept up to the
  // twist's misfit: measured 1.2e-3 of the diagonal (2.9e-2 with the logarithm's branch alone).
  const auto flat = shapes::barGrid(80, 4, 1.0, 0.04);
  FineLevel fine;
  ASSERT_TRUE(fine.build(toPoints(flat.points), toPoints(shapes::twistBar(flat.points, 1.0, 3.0 * M_PI))));
  const Points half = toPoints(shapes::twistBar(flat.points, 1.0, 1.5 * M_PI));
  Points y = half;
  fine.refine(0.5, y);
  const double diag = shapes::diagonal(flat.points);
  std::printf("twist 3 pi, exact half twist refined: %.3g of the diagonal\n", maxDistance(y, half) / diag);
  EXPECT_LT(maxDistance(y, half) / diag, 6e-3);
}

TEST(TestFineLevel, PointsThatPartAreNoNeighbours)
{
  // Two strips 2.5 spacings apart; the target lifts the upper one away by 20 spacings. Points of the two
  // strips are near in the source only: they leave each other's fits (FineKeepRatio), so the frame that
  // moves each strip rigidly (the lower one still, the upper one half way) is kept: measured 1.8e-12 of
  // the diagonal (with the ratio test off, the fits across the gap shear both: 5.8e-3).
  const auto strip = shapes::barGrid(30, 8, 1.0, 0.25);
  const double spacing = 1.0 / 29.0;
  Points source, target, mid;
  for (int s = 0; s < 2; ++s)
  {
    for (const auto& p : toPoints(strip.points))
    {
      const Eigen::Vector3d q = p + Eigen::Vector3d(0.0, 0.0, 2.5 * spacing * s);
      const Eigen::Vector3d lift(0.0, 0.0, 20.0 * spacing * s);
      source.push_back(q);
      target.push_back(q + lift);
      mid.push_back(q + 0.5 * lift);
    }
  }
  FineLevel fine;
  ASSERT_TRUE(fine.build(source, target));
  Points y = mid;
  fine.refine(0.5, y);
  const double diag = 1.0;
  std::printf("two strips parting: the rigid in-between refined %.3g of the diagonal away\n",
    maxDistance(y, mid) / diag);
  EXPECT_LT(
    maxDistance(y, mid) / diag, 1e-11); // round-off of the weak pull's conditioning (TestFineLevel above)
}

TEST(TestFineLevel, ADenseClusterIsJoinedToTheSurface)
{
  // A cluster of 20 points 1/100 of the grid spacing apart, 2.5 spacings above a 30 x 30 grid (an eye
  // over a head): their nearest neighbours are each other, and no grid point has them among its nearest,
  // a component of the edge graph of its own. Joined to the rest by its shortest links, a frame whose
  // cluster lags (moved by 0.3 spacings, as a shell's frame can be off at the node spacing) is refined
  // back to the surface's motion: measured 0.12 of the lag left (the fits about the cluster see it);
  // unjoined, all of it (only the weak pull places the cluster).
  Points source;
  const double h = 1.0 / 29.0;
  for (int i = 0; i < 30; ++i)
  {
    for (int j = 0; j < 30; ++j)
    {
      source.emplace_back(i * h, j * h, 0.0);
    }
  }
  const std::size_t first = source.size();
  for (int c = 0; c < 20; ++c)
  {
    source.emplace_back(0.5 + 0.01 * h * (c % 5), 0.5 + 0.01 * h * (c / 5), 2.5 * h);
  }
  const Eigen::AngleAxisd turn(0.6, Eigen::Vector3d(1.0, 2.0, 0.0).normalized());
  Points target;
  for (const auto& p : source)
  {
    target.push_back(turn * p);
  }
  FineLevel fine;
  ASSERT_TRUE(fine.build(source, target));
  const Eigen::AngleAxisd half(0.3, turn.axis());
  Points exact, y;
  for (std::size_t i = 0; i < source.size(); ++i)
  {
    exact.push_back(half * source[i]);
    y.push_back(exact.back() + (i >= first ? Eigen::Vector3d(0.0, 0.0, 0.3 * h) : Eigen::Vector3d::Zero()));
  }
  fine.refine(0.5, y);
  double lag = 0.0;
  for (std::size_t i = first; i < source.size(); ++i)
  {
    lag = std::max(lag, (y[i] - exact[i]).norm() / (0.3 * h));
  }
  std::printf("dense cluster: %.3g of its lag left after refining\n", lag);
  EXPECT_LT(lag, 0.3);
}

// The kinematic turn's branch, chosen at each t, must not jump between branches that only meet at that t.
// The strip whose last quarter bends by 180 degrees: its tip turns by about pi (the local fits say 3.03
// rad), and near t = 1/2 the branch two turns back, t (theta - 4 pi), passes within 0.03 rad of
// t theta (they meet at t = 1/2). With that branch among the candidates the exactly refined frames at
// t = 0.498 and 0.502 took it on the tip's column and were 2.0e-3 of the diagonal from the exact arcs,
// against 2.0e-4 at t = 0.496, 0.5 and 0.504. The candidates are now the turn and one turn either way.
TEST(TestFineLevel, TheKinematicBranchDoesNotJumpNearHalfTheWay)
{
  const shapes::MorphCase strip = shapes::partialBendCase();
  GeometryOptions geometry;
  geometry.placement = NodePlacement::Automatic;
  SolverOptions options;
  options.tolerance = 1e-3;
  options.frameIterations = 2; // every frame refined exactly at its own t
  Status st;
  auto plan = MorphPlan::build(strip.source.points, geometry, st);
  ASSERT_TRUE(plan) << st.message;
  ASSERT_TRUE(plan->setSolverOptions(options) && plan->setTarget(strip.target));
  const double diag = shapes::diagonal(strip.source.points);
  double lowest = 1e300, highest = 0.0;
  for (double t : { 0.496, 0.498, 0.5, 0.502, 0.504 })
  {
    Frame f;
    ASSERT_TRUE(plan->frame(t, f));
    const shapes::Points exact =
      shapes::bendBarEnd(strip.source.points, strip.barBendStart, t * strip.barCurvature);
    const double d = shapes::maxAfterAlignment(f.positions, exact) / diag;
    std::printf("strip, refined exactly at t = %.3f: %.3g of the diagonal from the exact arc\n", t, d);
    lowest = std::min(lowest, d);
    highest = std::max(highest, d);
  }
  EXPECT_LT(highest, 1e-3);
  EXPECT_LT(highest, 1.5 * lowest) << "a frame jumped";
}

namespace
{
// A flat 2 x 1 sheet folded along x = 0: the half x > 0 turned about the y axis by `angle`.
Points hinge(const Points& flat, double angle)
{
  Points out;
  const Eigen::AngleAxisd turn(angle, Eigen::Vector3d::UnitY());
  for (const auto& p : flat)
  {
    out.push_back(p.x() > 0.0 ? Eigen::Vector3d(turn * p) : p);
  }
  return out;
}

std::vector<double> flat(const Points& p)
{
  std::vector<double> xyz;
  for (const auto& q : p)
  {
    xyz.insert(xyz.end(), { q.x(), q.y(), q.z() });
  }
  return xyz;
}
} // namespace

TEST(TestFineLevel, TrianglesKeepTheEndsAndARigidMotion)
{
  // The triangle term's targets of a rigid motion are its turned edges too (each triangle's own turn
  // relative to its corners' is the identity): the frame stays where it is.
  const shapes::Mesh mesh = shapes::cubeSphere(12);
  const Points source = toPoints(mesh.points);
  const Eigen::AngleAxisd turn(110.0 * M_PI / 180.0, Eigen::Vector3d(1.0, 2.0, 0.5).normalized());
  const Eigen::Vector3d move(0.3, -1.2, 2.0);
  Points target;
  for (const auto& p : source)
  {
    target.push_back(turn * p + move);
  }
  FineLevel fine;
  ASSERT_TRUE(fine.build(source, target, {}, shapes::triangleIds(mesh)));
  for (double t : { 1e-9, 0.3, 0.5, 1.0 - 1e-9 })
  {
    const Eigen::AngleAxisd r(t * turn.angle(), turn.axis());
    Points y;
    for (const auto& p : source)
    {
      y.push_back(r * p + t * move);
    }
    const Points exact = y;
    fine.refine(t, y);
    // Measured 2.4e-12 at t = 1e-9 growing to 3.5e-11 near t = 1: round-off.
    EXPECT_LT(maxDistance(y, exact), 1e-10) << "t = " << t;
  }
  // Triangles that name no source point are refused.
  EXPECT_FALSE(fine.build(source, target, {}, { 0, 1, std::uint32_t(source.size()) }));
  EXPECT_FALSE(fine.build(source, target, {}, { 0, 1 }));
}

TEST(TestFineLevel, TrianglesFoldAHingeAsItTurns)
{
  // A sheet folded by 1.5 rad along one row of its grid, the frame given at the exact fold t 1.5 (the
  // dihedral angles interpolated linearly): the level keeps the fold, and the triangles keep it closer
  // than the point graph alone, whose turns blend the two sides over 16 neighbours.
  // Measured (mean dihedral-angle error over the interior edges, radians): points 3.1e-4, 4.9e-4, 5.5e-4,
  // with the triangles 1.8e-4, 3.0e-4, 3.0e-4 at t = 0.25, 0.5, 0.75.
  const shapes::Mesh sheet = shapes::barGrid(41, 21, 2.0, 1.0); // spacing 0.05
  const Points flatSheet = toPoints(sheet.points);
  const double fold = 1.5;
  const Points folded = hinge(flatSheet, fold);
  FineLevel points, mesh;
  ASSERT_TRUE(points.build(flatSheet, folded));
  ASSERT_TRUE(mesh.build(flatSheet, folded, {}, shapes::triangleIds(sheet)));
  for (double t : { 0.25, 0.5, 0.75 })
  {
    const Points exact = hinge(flatSheet, t * fold);
    Points a = exact, b = exact;
    points.refine(t, a);
    mesh.refine(t, b);
    const std::vector<double> want = flat(exact);
    const double withPoints = shapes::dihedralDeviation(flat(a), want, want, t, sheet);
    const double withTriangles = shapes::dihedralDeviation(flat(b), want, want, t, sheet);
    std::printf(
      "t = %.2f: mean dihedral error, points %.2e, with triangles %.2e\n", t, withPoints, withTriangles);
    EXPECT_LT(withTriangles, 0.8 * withPoints) << "t = " << t;
    EXPECT_LT(withTriangles, 1e-3) << "t = " << t;
  }
}
