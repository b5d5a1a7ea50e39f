// The shell-energy kernel the solver calls (ShellEnergyKernel, and the assembled system of a whole plan)
// against centred finite differences, libshell-style: the force against differences of the energy
// everywhere, the stiffness against differences of the force where the residual vanishes (there the
// Gauss-Newton stiffness is the exact Hessian), each over an epsilon sweep. Plus rigid motions and the
// frame independence of the constitutive matrix.
#include "MorphPlan.h"
#include "Shell/ShellEnergy.h"
#include "Shapes.h"

#include <Eigen/Dense>
#include <gtest/gtest.h>

#include <algorithm>
#include <cmath>
#include <cstdio>
#include <random>

using namespace pointmorph;

namespace
{
using Config = std::vector<Eigen::Vector3d>;

struct Patch
{
  std::vector<Eigen::Vector2d> local;
  Config x;
  std::vector<std::size_t> ids;
  ShapeFunctions sf;
  std::vector<double> packed;
};

// A doubly curved, sheared, rotated patch of 24 nodes, so that every term of the energy is exercised.
Patch curvedPatch(unsigned seed)
{
  std::mt19937 rng(seed);
  std::uniform_real_distribution<double> U(-1.0, 1.0);
  Patch p;
  while (p.local.size() < 24)
  {
    Eigen::Vector2d t(U(rng), U(rng));
    if (t.norm() < 1.0)
    {
      t *= 0.1;
      p.local.push_back(t);
      Eigen::Vector3d y(t(0) + 0.3 * t(1), t(1), 2.0 * t(0) * t(0) - 1.3 * t(0) * t(1) + 0.7 * t(1) * t(1));
      y += 0.002 * Eigen::Vector3d(U(rng), U(rng), U(rng));
      p.x.push_back(Eigen::AngleAxisd(0.4, Eigen::Vector3d(1, 2, 3).normalized()) * y);
    }
  }
  for (std::size_t i = 0; i < p.x.size(); ++i)
  {
    p.ids.push_back(i);
  }
  evaluateShapeFunctions(p.local, 0.13, Eigen::Vector2d::Zero(), Basis::Quadratic, 1e12, p.sf);
  p.packed.resize(6 * p.sf.size());
  packShapeFunctions(p.sf, p.packed.data());
  return p;
}

Config perturbed(const Config& x, double sigma, unsigned seed)
{
  std::mt19937 rng(seed);
  std::normal_distribution<double> N(0.0, sigma);
  Config y = x;
  for (auto& v : y)
  {
    v += Eigen::Vector3d(N(rng), N(rng), N(rng));
  }
  return y;
}

/// One quadrature point: rest forms from the patch, target forms from a deformed copy, a material.
struct Point
{
  Patch patch;
  Eigen::Matrix2d g0, b0, gT, bT;
  Eigen::Matrix3d D;
  double wa = 0.0, wb = 0.0;

  SurfaceGeometry geometry(const Config& x) const
  {
    SurfaceGeometry g;
    EXPECT_TRUE(evaluateGeometry(patch.sf, patch.ids, x, g));
    return g;
  }
  // The kernel as the assembly drives it, at configuration x and time t (residual update rule).
  void set(ShellEnergyKernel& k, const SurfaceGeometry& g, double t) const
  {
    k.setPoint(
      g, patch.packed.data(), patch.x.size(), D, wa, wb, residualStrains(g.g, g.b, g0, b0, gT, bT, t));
    k.prepareStiffness();
  }
  double energy(const Config& x, double t) const
  {
    ShellEnergyKernel k;
    const SurfaceGeometry g = geometry(x);
    set(k, g, t);
    return k.energy().total();
  }
  Eigen::VectorXd force(const Config& x, double t) const
  {
    ShellEnergyKernel k;
    const SurfaceGeometry g = geometry(x);
    set(k, g, t);
    Eigen::VectorXd f(3 * x.size());
    for (std::size_t a = 0; a < x.size(); ++a)
    {
      f.segment<3>(3 * a) = k.force(a);
    }
    return f;
  }
  Eigen::MatrixXd stiffness(const Config& x, double t) const
  {
    ShellEnergyKernel k;
    const SurfaceGeometry g = geometry(x);
    set(k, g, t);
    const std::size_t n = x.size();
    Eigen::MatrixXd K = Eigen::MatrixXd::Zero(3 * n, 3 * n);
    for (std::size_t b = 0; b < n; ++b)
    {
      for (std::size_t a = 0; a <= b; ++a)
      {
        K.block<3, 3>(3 * a, 3 * b) = k.block(a, b);
        K.block<3, 3>(3 * b, 3 * a) = k.block(a, b).transpose();
      }
    }
    return K;
  }
};

Point makePoint(unsigned seed)
{
  Point p;
  p.patch = curvedPatch(seed);
  const SurfaceGeometry rest = p.geometry(p.patch.x);
  p.g0 = rest.g;
  p.b0 = rest.b;
  const SurfaceGeometry deformed = p.geometry(perturbed(p.patch.x, 0.01, 50 + seed));
  p.gT = deformed.g;
  p.bT = deformed.b;
  p.D = constitutiveMatrix(p.g0, 0.3);
  // A thin shell (alpha / beta = 12 / h^2, h = 0.02 of a 0.2 patch): both terms matter at this size.
  p.wa = 0.7 * 1.0;
  p.wb = 0.7 * 0.02 * 0.02 / 12.0;
  return p;
}

Config shifted(const Config& x, std::size_t i, double h)
{
  Config y = x;
  y[i / 3][int(i % 3)] += h;
  return y;
}

/// Relative errors of the centred-difference gradient of `value` against `analytic`, for each epsilon.
template <class Value, class Analytic>
std::vector<double> sweep(const Config& x, const std::vector<double>& eps, Value value, Analytic analytic)
{
  std::vector<double> errors;
  for (double h : eps)
  {
    Eigen::MatrixXd fd(analytic.rows(), analytic.cols());
    for (std::size_t i = 0; i < 3 * x.size(); ++i)
    {
      fd.col(Eigen::Index(i)) = (value(shifted(x, i, h)) - value(shifted(x, i, -h))) / (2.0 * h);
    }
    errors.push_back((fd - analytic).norm() / analytic.norm());
  }
  return errors;
}

// The shared shape of every sweep: the error falls as h^2 (a factor of ~100 per decade) until round-off
// takes over, so the best epsilon is far below both ends, and the first decades show the h^2 law.
void expectSecondOrder(const std::vector<double>& errors, double best)
{
  const double smallest = *std::min_element(errors.begin(), errors.end());
  std::printf("relative error over eps 1e-2 ..:");
  for (double e : errors)
  {
    std::printf(" %.1e", e);
  }
  std::printf("\n");
  EXPECT_LT(smallest, best);
  EXPECT_GT(errors[0] / errors[1], 30.0) << "not second order from 1e-2 to 1e-3";
  EXPECT_GT(errors[1] / errors[2], 30.0) << "not second order from 1e-3 to 1e-4";
}

const std::vector<double> Epsilons = { 1e-2, 1e-3, 1e-4, 1e-5, 1e-6, 1e-7 };
} // namespace

TEST(ShellEnergy, ForceIsMinusTheEnergyGradient)
{
  for (unsigned seed = 1; seed <= 3; ++seed)
  {
    const Point p = makePoint(seed);
    const Config x = perturbed(p.patch.x, 0.005, 70 + seed);
    for (double t : { 0.0, 0.6, 1.0 })
    {
      const Eigen::VectorXd f = p.force(x, t);
      // Scaled coordinates: a patch 0.2 across, so a step h moves a node by h x 0.2.
      const std::vector<double> errors = sweep(
        x, Epsilons,
        [&](const Config& y) {
          Eigen::VectorXd e(1);
          e(0) = p.energy(y, t);
          return e;
        },
        Eigen::MatrixXd(-f.transpose()));
      // Measured: 1.2e-10 .. 3.1e-10 at the best epsilon (1e-6 .. 1e-7).
      expectSecondOrder(errors, 3e-9);
    }
  }
}

TEST(ShellEnergy, StiffnessIsTheHessianAtZeroResidual)
{
  for (unsigned seed = 1; seed <= 3; ++seed)
  {
    const Point p = makePoint(seed);
    // Zero residual at the rest shape for t = 0 and at a configuration whose forms are the target's for
    // t = 1 (the target forms are made from exactly that configuration).
    const Config target = perturbed(p.patch.x, 0.01, 50 + seed);
    for (const auto& [x, t] : { std::pair<Config, double>{ p.patch.x, 0.0 }, { target, 1.0 } })
    {
      ASSERT_LT(p.force(x, t).norm(), 1e-12 * p.force(perturbed(x, 0.005, 9), t).norm())
        << "residual not zero";
      const Eigen::MatrixXd K = p.stiffness(x, t);
      const std::vector<double> errors = sweep(
        x, Epsilons, [&](const Config& y) { return Eigen::VectorXd(-p.force(y, t)); }, K);
      // Measured: 2.6e-11 .. 5.1e-11 at the best epsilon (1e-6).
      expectSecondOrder(errors, 5e-10);
    }
  }
}

TEST(ShellEnergy, StiffnessDropsOnlyTheResidualTerms)
{
  // Away from zero residual the Gauss-Newton stiffness differs from the Hessian by terms linear in the
  // residual: halving the distance to the target halves the difference.
  const Point p = makePoint(4);
  const Config target = perturbed(p.patch.x, 0.01, 54);
  double previous = 0.0;
  for (double s : { 0.02, 0.01, 0.005 })
  {
    const Config x = perturbed(target, s * 0.01 / 0.02 * 0.5, 77);
    const Eigen::MatrixXd K = p.stiffness(x, 1.0);
    const double e = sweep(
      x, { 1e-5 }, [&](const Config& y) { return Eigen::VectorXd(-p.force(y, 1.0)); }, K)
                       .front();
    if (previous > 0.0)
    {
      EXPECT_NEAR(previous / e, 2.0, 0.3);
    }
    previous = e;
  }
}

// The kernel as the assembly calls it: D and the geometry are temporaries that end with the setPoint()
// statement. The force, energy and blocks read afterwards must equal those of a kernel whose inputs are
// alive. A kernel that kept their addresses read dead stack slots here (stack-use-after-scope under
// POINTMORPH_SANITIZE; garbage or a match by luck without it).
TEST(ShellEnergy, KernelOwnsWhatItReadsAfterSetPoint)
{
  const Point p = makePoint(5);
  const Config x = perturbed(p.patch.x, 0.004, 91);
  const double t = 0.7;
  const Eigen::MatrixXd K = p.stiffness(x, t);
  const Eigen::VectorXd f = p.force(x, t);
  const double e = p.energy(x, t);
  ShellEnergyKernel k;
  const auto setFromTemporaries = [&](ShellEnergyKernel& kernel) {
    const SurfaceGeometry g = p.geometry(x); // dies when this lambda returns
    kernel.setPoint(g, p.patch.packed.data(), x.size(), constitutiveMatrix(p.g0, 0.3), p.wa, p.wb,
      residualStrains(g.g, g.b, p.g0, p.b0, p.gT, p.bT, t));
  };
  setFromTemporaries(k);
  // Overwrite the stack the temporaries used, so that a dangling read cannot match by luck.
  {
    volatile double scratch[512];
    for (int i = 0; i < 512; ++i)
    {
      scratch[i] = 1e300;
    }
    (void)scratch[7];
  }
  k.prepareStiffness();
  EXPECT_NEAR(k.energy().total(), e, 1e-14 * std::abs(e));
  double forceError = 0.0, blockError = 0.0;
  for (std::size_t b = 0; b < x.size(); ++b)
  {
    forceError = std::max(forceError, (k.force(b) - f.segment<3>(3 * b)).norm());
    for (std::size_t a = 0; a <= b; ++a)
    {
      blockError = std::max(blockError, (k.block(a, b) - K.block<3, 3>(3 * a, 3 * b)).norm());
    }
  }
  EXPECT_LT(forceError, 1e-13 * f.norm());
  EXPECT_LT(blockError, 1e-13 * K.norm());
}

TEST(ShellEnergy, RigidMotionsHaveNoEnergyForceOrStiffness)
{
  const Point p = makePoint(5);
  const Config& x = p.patch.x;
  const Eigen::Matrix3d R =
    Eigen::AngleAxisd(1.1, Eigen::Vector3d(0.3, -1.2, 0.7).normalized()).toRotationMatrix();
  Config moved = x;
  for (auto& v : moved)
  {
    v = R * v + Eigen::Vector3d(1.0, 2.0, -0.5);
  }
  const double scale = p.energy(perturbed(x, 0.005, 3), 0.0);
  std::printf("rigid: energy %.1e of a deformed one, force %.1e\n", p.energy(moved, 0.0) / scale,
    p.force(moved, 0.0).norm() / p.force(perturbed(x, 0.005, 3), 0.0).norm());
  // Round-off floors: measured energy 3.6e-28 of a deformed shape's (strains of 1e-14, squared), force
  // 2.0e-14 of a deformed shape's, |K u| below 1.7e-16 of |K| |u|.
  EXPECT_LT(p.energy(moved, 0.0), 1e-26 * scale);
  EXPECT_LT(p.force(moved, 0.0).norm(), 1e-12 * p.force(perturbed(x, 0.005, 3), 0.0).norm());
  // K u = 0 for the infinitesimal rigid motions u = w x x + v.
  const Eigen::MatrixXd K = p.stiffness(x, 0.0);
  for (int mode = 0; mode < 6; ++mode)
  {
    Eigen::VectorXd u(3 * x.size());
    for (std::size_t a = 0; a < x.size(); ++a)
    {
      const Eigen::Vector3d e = Eigen::Vector3d::Unit(mode % 3);
      u.segment<3>(3 * a) = mode < 3 ? e : Eigen::Vector3d(e.cross(x[a]));
    }
    std::printf("rigid mode %d: |K u| %.1e of |K| |u|\n", mode, (K * u).norm() / (K.norm() * u.norm()));
    EXPECT_LT((K * u).norm(), 1e-14 * K.norm() * u.norm()) << "mode " << mode;
  }
}

TEST(ShellEnergy, AssembledSystemMatchesFiniteDifferences)
{
  // The whole plan as the continuation assembles it (Assembly.cpp's scatter over all quadrature points):
  // a 20 x 6 strip bent into an arc, all points nodes, so that the target forms are reachable exactly.
  const shapes::Mesh bar = shapes::barGrid(20, 6, 1.0, 0.25);
  const shapes::Points arc = shapes::bendBar(bar.points, 2.0);
  GeometryOptions g;
  g.neighborhoodSize = 16;
  Status status;
  auto plan = MorphPlan::build(bar.points, g, status);
  ASSERT_TRUE(plan) << status.message;
  ASSERT_EQ(plan->statistics().nodes, bar.points.size() / 3);
  ASSERT_TRUE(plan->setTarget(arc));
  const std::vector<std::size_t>& ids = plan->nodeIndices();
  auto nodesOf = [&](const shapes::Points& pts) {
    Config x(ids.size());
    for (std::size_t i = 0; i < ids.size(); ++i)
    {
      x[i] = Eigen::Vector3d(pts[3 * ids[i]], pts[3 * ids[i] + 1], pts[3 * ids[i] + 2]);
    }
    return x;
  };
  auto flat = [](const Config& x) {
    std::vector<double> v;
    for (const auto& p : x)
    {
      v.insert(v.end(), { p.x(), p.y(), p.z() });
    }
    return v;
  };
  auto energy = [&](const Config& x, double t) {
    double e = 0.0;
    std::vector<double> f;
    EXPECT_TRUE(plan->systemAt(flat(x), t, e, f));
    return e;
  };
  auto load = [&](const Config& x, double t) {
    double e = 0.0;
    std::vector<double> f;
    EXPECT_TRUE(plan->systemAt(flat(x), t, e, f));
    return Eigen::VectorXd(Eigen::Map<Eigen::VectorXd>(f.data(), Eigen::Index(f.size())));
  };
  auto stiffness = [&](const Config& x, double t) {
    double e = 0.0;
    std::vector<double> f, K;
    EXPECT_TRUE(plan->systemAt(flat(x), t, e, f, &K));
    const Eigen::Index n = Eigen::Index(f.size());
    return Eigen::MatrixXd(Eigen::Map<Eigen::MatrixXd>(K.data(), n, n));
  };
  // Force: halfway, from a perturbed shape. Every node moves, so every scatter path is exercised.
  const Config half = perturbed(nodesOf(shapes::bendBar(bar.points, 1.0)), 0.003, 11);
  const Eigen::VectorXd f = load(half, 0.5);
  const std::vector<double> fErrors = sweep(
    half, { 1e-2, 1e-3, 1e-4, 1e-5, 1e-6 },
    [&](const Config& y) {
      Eigen::VectorXd e(1);
      e(0) = energy(y, 0.5);
      return e;
    },
    Eigen::MatrixXd(-f.transpose()));
  // Measured: 1.4e-9 at the best epsilon (1e-6).
  expectSecondOrder(fErrors, 1e-8);
  // Stiffness: at the exactly reached target (t = 1) and at the source (t = 0): zero residual.
  for (const auto& [x, t] : { std::pair<Config, double>{ nodesOf(arc), 1.0 }, { nodesOf(bar.points), 0.0 } })
  {
    ASSERT_LT(load(x, t).norm(), 1e-10 * f.norm());
    const Eigen::MatrixXd K = stiffness(x, t);
    const std::vector<double> kErrors = sweep(
      x, { 1e-2, 1e-3, 1e-4, 1e-5, 1e-6 }, [&](const Config& y) { return Eigen::VectorXd(-load(y, t)); }, K);
    // Measured: 2.1e-10 at the best epsilon (1e-6).
    expectSecondOrder(kErrors, 2e-9);
  }
}

TEST(ShellEnergy, ConstitutiveMatrixIsTheOrthonormalFrameLaw)
{
  // The definition: D = Q^T D0 Q, Q taking covariant Voigt strains to those in an orthonormal frame of
  // g0 (g0 = L L^T, eps_hat = L^-1 eps L^-T), D0 the isotropic plane-stress law. constitutiveMatrix is a
  // closed form of it; they must agree to round-off on skewed, stretched metrics.
  const Eigen::Matrix2d metrics[] = { (Eigen::Matrix2d() << 1.0, 0.0, 0.0, 1.0).finished(),
    (Eigen::Matrix2d() << 2.3, 0.7, 0.7, 0.9).finished(),
    (Eigen::Matrix2d() << 0.04, -0.03, -0.03, 5.0).finished(),
    (Eigen::Matrix2d() << 1e-4, 2e-5, 2e-5, 3e-4).finished() };
  for (const Eigen::Matrix2d& g0 : metrics)
  {
    for (double nu : { 0.0, 0.3, 0.49, -0.5 })
    {
      Eigen::Matrix3d D0;
      D0 << 1.0, nu, 0.0, nu, 1.0, 0.0, 0.0, 0.0, 0.5 * (1.0 - nu);
      const Eigen::Matrix2d Li = Eigen::Matrix2d(g0.llt().matrixL()).inverse();
      // the strain tensors of the Voigt unit vectors (the third is an engineering shear)
      const Eigen::Matrix2d unit[3] = { (Eigen::Matrix2d() << 1.0, 0.0, 0.0, 0.0).finished(),
        (Eigen::Matrix2d() << 0.0, 0.0, 0.0, 1.0).finished(),
        (Eigen::Matrix2d() << 0.0, 0.5, 0.5, 0.0).finished() };
      Eigen::Matrix3d Q;
      for (int c = 0; c < 3; ++c)
      {
        Q.col(c) = toVoigt(Li * unit[c] * Li.transpose());
      }
      const Eigen::Matrix3d reference = Q.transpose() * D0 * Q;
      const Eigen::Matrix3d D = constitutiveMatrix(g0, nu);
      EXPECT_LE((D - reference).cwiseAbs().maxCoeff(), 1e-14 * reference.cwiseAbs().maxCoeff())
        << "g0 = " << g0 << ", nu = " << nu;
      EXPECT_EQ((D - D.transpose()).cwiseAbs().maxCoeff(), 0.0);
    }
  }
}

TEST(ShellEnergy, ConstitutiveMatrixIsFrameIndependent)
{
  // A strain given in an orthonormal frame, re-expressed in a sheared, stretched parameterisation:
  // theta = A theta' gives g0' = A^T A and eps' = A^T eps A. The energy must not change.
  Eigen::Matrix2d E;
  E << 0.3, -0.1, -0.1, 0.7;
  Eigen::Matrix2d A;
  A << 1.7, 0.4, -0.2, 0.6;
  for (double nu : { 0.0, 0.3, 0.45, -0.5 })
  {
    const Eigen::Matrix3d D = constitutiveMatrix(Eigen::Matrix2d::Identity(), nu);
    const Eigen::Matrix3d Dp = constitutiveMatrix(A.transpose() * A, nu);
    const Voigt e = toVoigt(E), ep = toVoigt(A.transpose() * E * A);
    EXPECT_NEAR(ep.dot(Dp * ep), e.dot(D * e), 1e-14);
  }
  // nu = 0: the Frobenius norm of the strain (the paper's energy).
  const Voigt e = toVoigt(E);
  EXPECT_NEAR(e.dot(constitutiveMatrix(Eigen::Matrix2d::Identity(), 0.0) * e), E.squaredNorm(), 1e-15);
}
