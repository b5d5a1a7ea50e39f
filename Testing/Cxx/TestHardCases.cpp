// Hard cases (issue "Numerical stability"): each states and asserts a measured bound.
#include "MorphPlan.h"
#include "MorphTesting.h"
#include "Shapes.h"

#include <Eigen/Dense>
#include <gtest/gtest.h>

#include <cmath>
#include <cstring>
#include <memory>
#include <tuple>

using namespace pointmorph;

namespace
{
constexpr double Pi = 3.14159265358979323846;
}

TEST(HardCases, ScaleInvariance)
{
  const auto bar = shapes::barGrid(40, 8, 1.0, 0.2);
  const auto bent = shapes::bendBar(bar.points, Pi);
  Frame ref;
  ASSERT_TRUE(morphFrame(bar.points, bent, GeometryOptions(), SolverOptions(), 0.5, ref).ok());
  for (double scale : { 1e-6, 1e6 })
  {
    std::vector<double> a = bar.points, b = bent;
    for (double& v : a)
    {
      v *= scale;
    }
    for (double& v : b)
    {
      v *= scale;
    }
    Frame f;
    ASSERT_TRUE(morphFrame(a, b, GeometryOptions(), SolverOptions(), 0.5, f).ok());
    double worst = 0;
    for (std::size_t i = 0; i < f.positions.size(); ++i)
    {
      worst = std::max(worst, std::abs(f.positions[i] / scale - ref.positions[i]));
    }
    std::printf("scale %.0e: max deviation from the unit-scale frame %.3g\n", scale, worst);
    // Measured 1.4e-6 (1e-6 scale) and 2.1e-6 (1e6 scale) of the unit diagonal: a regular grid has many
    // ties at the K-th neighbour distance, and rounding after scaling breaks some differently, so a few
    // neighbourhoods differ. That is 50x below the method's own mid-frame error (1e-4).
    EXPECT_LT(worst, 1e-5);
  }
}

namespace
{
using morphtesting::finite;
using morphtesting::Morph;
using morphtesting::runMorph;
} // namespace

TEST(HardCases, FarFromTheOrigin)
{
  // A unit bar translated by 1e10: the approximant sums sum_I phi_I,kl x_I with |x_I| ~ 1e10 cancel
  // catastrophically unless they are taken relative to a local reference.
  const auto bar = shapes::barGrid(40, 8, 1.0, 0.2);
  const auto bent = shapes::bendBar(bar.points, Pi);
  const double diag = shapes::diagonal(bar.points);
  for (double offset : { 1e6, 1e10 })
  {
    auto a = bar.points, b = bent;
    for (std::size_t i = 0; i < a.size(); ++i)
    {
      a[i] += offset;
      b[i] += offset;
    }
    Morph m = runMorph(a, b);
    ASSERT_TRUE(m.status.ok()) << m.status.message;
    for (double& v : m.end.positions)
    {
      v -= offset;
    }
    const double err = shapes::rmsAfterAlignment(m.end.positions, bent) / diag;
    std::printf("offset %.0e: endpoint %.3g\n", offset, err);
    // Measured 1.0e-10 (1e6) and 1.5e-6 (1e10; 3.3, i.e. garbage, before the approximant was summed
    // relative to a local reference). The input itself is only resolved to offset * 1.1e-16 of the unit
    // diagonal: 1.1e-10 at 1e6, 1.1e-6 at 1e10, so the endpoint is at the input's resolution.
    EXPECT_LT(err, offset * 1e-15);
  }
  // Beyond 1e12 times its size from the origin the set is rejected with a clear message.
  auto far = bar.points;
  for (double& v : far)
  {
    v += 1e13;
  }
  Status st;
  EXPECT_EQ(MorphPlan::build(far, GeometryOptions(), st), nullptr);
  EXPECT_NE(st.message.find("from the origin"), std::string::npos) << st.message;
}

namespace
{
// Mid-frame distortion: RMS relative edge-length change from the source (an isometric bend keeps every
// edge), ours against the linear blend of positions.
struct BendMeasures
{
  double end = 0, mid = 0, edges = 0, blendEdges = 0;
};

BendMeasures measureBend(
  const Morph& m, const shapes::Mesh& flat, const shapes::Points& bent, double curvature)
{
  BendMeasures r;
  const double diag = shapes::diagonal(flat.points);
  r.end = shapes::rmsAfterAlignment(m.end.positions, bent) / diag;
  r.mid = shapes::rmsAfterAlignment(m.mid.positions, shapes::bendBar(flat.points, 0.5 * curvature)) / diag;
  r.edges = shapes::edgeLengthRms(m.mid.positions, flat.points, flat.edges);
  r.blendEdges = shapes::edgeLengthRms(linearBlend(flat.points, bent, 0.5), flat.points, flat.edges);
  return r;
}
} // namespace

TEST(HardCases, NarrowStripsTwoAndThreePointsWide)
{
  // 60 x 2 and 60 x 3 grids at spacing h = 1/59, bent into a half cylinder. Across the strip the moment
  // matrix cannot see y^2 (two rows) or barely (three rows): the support guard grows the radius, then
  // falls back to the pseudo-inverse.
  for (int rows : { 2, 3 })
  {
    const double h = 1.0 / 59.0;
    const auto flat = shapes::barGrid(60, rows, 1.0, (rows - 1) * h);
    const auto bent = shapes::bendBar(flat.points, Pi);
    Morph m = runMorph(flat.points, bent);
    ASSERT_TRUE(m.status.ok()) << rows << " rows: " << m.status.message;
    ASSERT_TRUE(finite(m.end.positions) && finite(m.mid.positions));
    const PlanStatistics& st = m.plan->statistics();
    const BendMeasures b = measureBend(m, flat, bent, Pi);
    std::printf("strip 60x%d: pseudo-inverse charts %d of %zu, max cond(A) %.3g, mean support growth %.3g; "
                "endpoint %.3g, mid-frame %.3g, edge RMS %.3g (blend %.3g)\n",
      rows, st.pseudoInverseCharts, st.surfels, st.maxMomentCondition, st.meanSupportGrowth, b.end, b.mid,
      b.edges, b.blendEdges);
    // Measured (2 rows / 3 rows): pseudo-inverse charts 120 of 120 (cond inf: y^2 is invisible) / 0 of 180
    // (max cond 1.7e4, no growth needed); endpoint 1.5e-15 / 1.5e-15; mid-frame 5.1e-5 / 3.0e-5; edge RMS
    // 3.9e-4 / 3.1e-4 against 0.108 / 0.103 for the blend. The bend runs along the strip, where the
    // pseudo-inverse keeps the full quadratic; a bend across a two-point strip cannot be represented.
    if (rows == 2)
    {
      EXPECT_EQ(st.pseudoInverseCharts, int(st.surfels));
    }
    else
    {
      EXPECT_EQ(st.pseudoInverseCharts, 0);
      EXPECT_LT(st.maxMomentCondition, 1e5);
    }
    EXPECT_LT(b.end, morphtesting::ConvergedEndpoint);
    EXPECT_LT(b.mid, 2e-4);
    EXPECT_LT(b.edges, 1.5e-3);
    EXPECT_GT(b.blendEdges, 50 * b.edges);
  }
}

TEST(HardCases, StripRolledIntoAFullCircle)
{
  // Curvature 2 pi / L: the two ends meet at t = 1; the mid-frame is a half circle.
  const auto flat = shapes::barGrid(80, 8, 1.0, 7.0 / 79.0);
  const auto ring = shapes::bendBar(flat.points, 2 * Pi);
  Morph m = runMorph(flat.points, ring);
  ASSERT_TRUE(m.status.ok()) << m.status.message;
  const BendMeasures b = measureBend(m, flat, ring, 2 * Pi);
  std::printf("full circle: endpoint %.3g, mid-frame %.3g, edge RMS %.3g (blend %.3g)\n", b.end, b.mid,
    b.edges, b.blendEdges);
  // Measured: endpoint 2.0e-16, mid-frame 4.5e-4, edge RMS 3.9e-3 (blend 0.347: it shrinks the half
  // circle's chord instead of bending it).
  EXPECT_LT(b.end, morphtesting::ConvergedEndpoint);
  EXPECT_LT(b.mid, 1.5e-3);
  EXPECT_LT(b.edges, 1e-2);
  EXPECT_GT(b.blendEdges, 20 * b.edges);
}

TEST(HardCases, StripTwisted180Degrees)
{
  // Twist about the long axis by pi end to end. Not isometric (the long edges become helices 5% longer),
  // so the mid-frame is compared with the half twist only loosely; the blend collapses the far end onto
  // the axis at t = 0.5.
  const auto flat = shapes::barGrid(40, 8, 1.0, 0.2);
  const auto twisted = shapes::twistBar(flat.points, 1.0, Pi);
  Morph m = runMorph(flat.points, twisted);
  ASSERT_TRUE(m.status.ok()) << m.status.message;
  const double diag = shapes::diagonal(flat.points);
  const double end = shapes::rmsAfterAlignment(m.end.positions, twisted) / diag;
  const double mid =
    shapes::rmsAfterAlignment(m.mid.positions, shapes::twistBar(flat.points, 1.0, Pi / 2)) / diag;
  const auto blend = linearBlend(flat.points, twisted, 0.5);
  const double blendMid = shapes::rmsAfterAlignment(blend, shapes::twistBar(flat.points, 1.0, Pi / 2)) / diag;
  const double ours = shapes::edgeLengthDeviation(m.mid.positions, flat.points, twisted, 0.5, flat.edges);
  const double theirs = shapes::edgeLengthDeviation(blend, flat.points, twisted, 0.5, flat.edges);
  std::printf("twist 180: endpoint %.3g, mid-frame vs half twist %.3g (blend %.3g), edge deviation %.3g "
              "(blend %.3g)\n",
    end, mid, blendMid, ours, theirs);
  // Measured: endpoint 7.8e-17; mid-frame against the half twist 4.9e-3 (the path is not the half twist:
  // the membrane target is interpolated linearly in g, the half twist's is not; 9.6e-3 with the fine
  // level's turns the shell's alone); mean edge deviation from the interpolated lengths 2.2e-3 (1.8e-3
  // with the shell's turns alone) against 5.2e-2 for the blend.
  EXPECT_LT(end, morphtesting::ConvergedEndpoint);
  EXPECT_LT(mid, 1e-2);
  EXPECT_LT(ours, 4e-3);
  EXPECT_GT(theirs, 20 * ours);
}

TEST(HardCases, VeryThinAndVeryThickShells)
{
  // alpha / beta from 1e-2 (thick: bending dominates) to 1e8 (very thin: 12 / h^2 with h = 3.5e-4 L).
  // Conditioning from the dense stiffness of a small bar (the complement of the six rigid modes),
  // accuracy from the 40 x 8 half-cylinder bend.
  const auto small = shapes::barGrid(20, 4, 1.0, 0.2);
  const auto flat = shapes::barGrid(40, 8, 1.0, 0.2);
  const auto bent = shapes::bendBar(flat.points, Pi);
  // Measured cond(K) on the complement of the rigid modes: 4.0e9, 4.0e7, 4.0e5, 5.6e4, 5.6e6, 5.6e8 for the
  // ratios below: membrane-limited (1/ratio) when thick, bending-limited (ratio) when thin, best near the
  // automatic thickness (12 / h^2 = 1.2e5). Endpoint 1.6e-15 .. 1.8e-15 from 1 to 1e6, 1.1e-13 at 1e-2
  // and 1.4e-13 at 1e8 (the worst-conditioned systems). Mid-frame 4.1e-5 .. 9.9e-5 up to 1e6, 1.7e-3 at 1e8.
  // Not a convergence problem (4 iterations per step, or 2 frame iterations, give the same 1.8e-3): membrane
  // locking. The discrete membrane strain of the exact arcs is not exactly zero, and at 1e8 it outweighs the
  // bending target that carries the shape.
  const double measured[] = { 4.03e9, 4.03e7, 4.03e5, 5.56e4, 5.55e6, 5.55e8 };
  int index = 0;
  for (double ratio : { 1e-2, 1e0, 1e2, 1e4, 1e6, 1e8 })
  {
    SolverOptions s;
    s.material.direct = true;
    s.material.alpha = 1.0;
    s.material.beta = 1.0 / ratio;
    Status st;
    auto plan = MorphPlan::build(small.points, GeometryOptions(), st);
    ASSERT_TRUE(plan);
    ASSERT_TRUE(plan->setSolverOptions(s).ok());
    std::vector<double> Kv, Tv;
    plan->denseStiffnessAtSource(Kv, Tv);
    const Eigen::Index n = Eigen::Index(std::sqrt(double(Kv.size())));
    Eigen::SelfAdjointEigenSolver<Eigen::MatrixXd> eig(Eigen::Map<const Eigen::MatrixXd>(Kv.data(), n, n));
    const Eigen::VectorXd ev = eig.eigenvalues();
    const double condition = ev(n - 1) / ev(6);
    Morph m = runMorph(flat.points, bent, GeometryOptions(), s);
    ASSERT_TRUE(m.status.ok()) << ratio << ": " << m.status.message;
    const BendMeasures b = measureBend(m, flat, bent, Pi);
    std::printf("alpha/beta %.0e: cond(K) on the complement %.3g, ev6/lmax %.3g; endpoint %.3g, mid %.3g, "
                "edges %.3g\n",
      ratio, condition, ev(6) / ev(n - 1), b.end, b.mid, b.edges);
    EXPECT_LT(condition, 3 * measured[index]);
    EXPECT_GT(condition, measured[index] / 3);
    EXPECT_LT(b.end, morphtesting::ConvergedEndpoint);
    EXPECT_LT(b.mid, ratio < 1e7 ? 3e-4 : 5e-3);
    EXPECT_LT(b.edges, 3e-3);
    ++index;
  }
}

TEST(HardCases, RepeatedRunsAreBitIdentical)
{
  const auto flat = shapes::barGrid(30, 6, 1.0, 0.2);
  const auto twisted = shapes::twistBar(flat.points, 1.0, 2.0);
  GeometryOptions g;
  g.areas.assign(flat.points.size() / 3, 1.0 / 180.0);
  SolverOptions s;
  s.anchors.assign(flat.points.size() / 3, 0);
  for (int i = 0; i < 12; ++i)
  {
    s.anchors[std::size_t(i)] = 1;
  }
  std::vector<Frame> a(3), b(3);
  const double times[3] = { 0.37, 1.0, 0.5 };
  {
    Status st;
    auto plan = MorphPlan::build(flat.points, g, st);
    ASSERT_TRUE(plan && plan->setSolverOptions(s).ok() && plan->setTarget(twisted).ok());
    for (int i = 0; i < 3; ++i)
    {
      ASSERT_TRUE(plan->frame(times[i], a[std::size_t(i)]).ok());
    }
  }
  {
    // A second plan, the frames asked in the opposite order (the cache is filled differently).
    Status st;
    auto plan = MorphPlan::build(flat.points, g, st);
    ASSERT_TRUE(plan && plan->setSolverOptions(s).ok() && plan->setTarget(twisted).ok());
    for (int i = 2; i >= 0; --i)
    {
      ASSERT_TRUE(plan->frame(times[i], b[std::size_t(i)]).ok());
    }
    Frame again;
    ASSERT_TRUE(plan->frame(times[0], again).ok());
    ASSERT_EQ(
      std::memcmp(again.positions.data(), b[0].positions.data(), again.positions.size() * sizeof(double)), 0);
  }
  for (int i = 0; i < 3; ++i)
  {
    const auto& pa = a[std::size_t(i)].positions;
    const auto& pb = b[std::size_t(i)].positions;
    ASSERT_EQ(pa.size(), pb.size());
    EXPECT_EQ(std::memcmp(pa.data(), pb.data(), pa.size() * sizeof(double)), 0) << "t = " << times[i];
    EXPECT_EQ(std::memcmp(a[std::size_t(i)].bendingEnergy.data(), b[std::size_t(i)].bendingEnergy.data(),
                pa.size() / 3 * sizeof(double)),
      0);
  }
  // (The inputs are passed by const reference: that they stay untouched is the compiler's check.)
}

TEST(HardCases, AnEndThatDoesNotLandIsReported)
{
  // A sphere whose cap (z > 0.5) is pushed down by 1.2, turned by 0.3 rad, through its lower half: the
  // target is exactly reachable in the shell's discretisation, yet Gauss-Newton stops in another
  // minimum (measured 0.46 diagonals off with 5 steps, 0.48 with 20 and 0.47 with 50). The status stays
  // ok (the frames are the path's), and PlanStatistics::endpointError says how far the end is, as the
  // t = 1 frame measures it. The bar into the half cylinder lands: its endpointError is at round-off.
  shapes::Points sphere = shapes::sphere(1.0, 0.08);
  shapes::Points pushed = sphere;
  for (std::size_t p = 0; p < pushed.size(); p += 3)
  {
    if (pushed[p + 2] > 0.5)
    {
      const double c = std::cos(0.3), s = std::sin(0.3), x = pushed[p], y = pushed[p + 1];
      pushed[p] = c * x - s * y;
      pushed[p + 1] = s * x + c * y;
      pushed[p + 2] -= 1.2;
    }
  }
  const auto bar = shapes::barGrid(40, 8, 1.0, 0.2);
  const auto bent = shapes::bendBar(bar.points, Pi);
  for (const auto& [name, source, target, expectLanded] :
    { std::tuple<const char*, const shapes::Points*, const shapes::Points*, bool>{
        "sphere, cap through", &sphere, &pushed, false },
      { "bar into half cylinder", &bar.points, &bent, true } })
  {
    Status status;
    auto plan = MorphPlan::build(*source, GeometryOptions(), status);
    ASSERT_TRUE(plan && status.ok()) << name;
    ASSERT_TRUE(plan->setTarget(*target).ok()) << name;
    Frame end;
    ASSERT_TRUE(plan->frame(1.0, end).ok()) << name;
    double worst = 0;
    for (std::size_t i = 0; i < target->size(); i += 3)
    {
      worst = std::max(worst,
        std::hypot(end.positions[i] - (*target)[i], end.positions[i + 1] - (*target)[i + 1],
          end.positions[i + 2] - (*target)[i + 2]));
    }
    const double diag = shapes::diagonal(*source);
    const double reported = plan->statistics().endpointError;
    std::printf("%s: endpointError %.3e, the t = 1 frame's largest distance to the target %.3e of the "
                "diagonal\n",
      name, reported, worst / diag);
    // The t = 1 frame is placed by the same end alignment: the two agree to round-off.
    EXPECT_NEAR(reported, worst / diag, 1e-12) << name;
    if (expectLanded)
    {
      EXPECT_LT(reported, 1e-12) << name; // measured at the round-off floor
    }
    else
    {
      EXPECT_GT(reported, 0.1) << name; // measured 0.46
      EXPECT_GT(reported, MorphPlan::EndpointTolerance) << name;
    }
  }
}

TEST(HardCases, TheKnownEndCostsOneAssembly)
{
  // At t = 1 the minimiser is the target's own nodes up to a rigid motion (its forms are measured from
  // them): the last step jumps there where the t = 1 energy falls all the way (landOnTarget) instead of
  // iterating Gauss-Newton onto it. The fixed continuation then factorises twice per step (the last
  // step: at x_{N-1} for its tangent, on the target for the end tangent), steps by need at most twice in the
  // last step, and the end is the minimiser: the strain left at t = 1 is at round-off. (The cap pushed
  // through the sphere, where the target is not downhill, is AnEndThatDoesNotLandIsReported.)
  const auto bar = shapes::barGrid(40, 8, 1.0, 0.2);
  const auto bent = shapes::bendBar(bar.points, Pi);
  for (const double tolerance : { 0.0, 1e-3 })
  {
    SolverOptions options;
    options.tolerance = tolerance;
    Status status;
    auto plan = MorphPlan::build(bar.points, GeometryOptions(), status);
    ASSERT_TRUE(plan && status.ok());
    ASSERT_TRUE(plan->setSolverOptions(options).ok());
    ASSERT_TRUE(plan->setTarget(bent).ok());
    Frame end;
    ASSERT_TRUE(plan->frame(1.0, end).ok());
    const PlanStatistics& stats = plan->statistics();
    std::printf("tolerance %g: %d steps, %d factorisations, %d iterations at the end, endpoint %.3e, "
                "residual energy at t = 1 %.3e\n",
      tolerance, stats.continuationSteps, stats.factorizations, stats.iterationsAtEnd, stats.endpointError,
      end.totalResidualEnergy);
    // These two hold with the iteration to 1e-6 as well (measured 6.6e-15 and 9e-30 with the
    // jump switched off): the counts below are what the jump changes (12 and 4 without it).
    EXPECT_LT(stats.endpointError, 1e-12);
    if (tolerance == 0.0)
    {
      EXPECT_EQ(stats.continuationSteps, 5);
      EXPECT_EQ(stats.factorizations, 2 * stats.continuationSteps); // the last step does not iterate on
      EXPECT_EQ(stats.iterationsAtEnd, 2);
    }
    else
    {
      // The last step starts on the target where it is downhill of the state before, else after one
      // iteration: here after one (from the half-bent bar the straight way to the bent one shortens it).
      EXPECT_EQ(stats.iterationsAtEnd, 2);
    }
    Frame mid;
    ASSERT_TRUE(plan->frame(0.5, mid).ok());
    // The strain left at t = 1, against the bending the path carries half way (its scale): round-off.
    EXPECT_LT(end.totalResidualEnergy, 1e-20 * mid.totalBendingEnergy);
  }
}
