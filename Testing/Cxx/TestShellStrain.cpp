// Strain linearisation (membrane and Koiter bending) against centred finite differences, and the
// frame independence of the constitutive matrix.
#include "ShellStrain.h"

#include <Eigen/Dense>
#include <gtest/gtest.h>

#include <random>

using namespace pointmorph;

namespace
{
struct Patch
{
  std::vector<Eigen::Vector2d> local;
  std::vector<Eigen::Vector3d> x;
  std::vector<std::size_t> ids;
  ShapeFunctions sf;
};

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
      // A doubly curved, sheared, rotated patch so that every term of the linearisation is exercised.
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
  return p;
}
} // namespace

TEST(ShellStrain, LinearisationMatchesCentredFiniteDifferences)
{
  for (unsigned seed = 1; seed <= 3; ++seed)
  {
    Patch p = curvedPatch(seed);
    SurfaceGeometry g;
    ASSERT_TRUE(evaluateGeometry(p.sf, p.ids, p.x, g));
    std::mt19937 rng(100 + seed);
    std::normal_distribution<double> N(0.0, 1.0);
    std::vector<Eigen::Vector3d> u(p.x.size());
    for (auto& v : u)
    {
      v = Eigen::Vector3d(N(rng), N(rng), N(rng));
    }
    Voigt dEps = Voigt::Zero(), dKap = Voigt::Zero();
    for (std::size_t a = 0; a < p.x.size(); ++a)
    {
      Eigen::Matrix3d M, B;
      strainBlocks(g, p.sf, a, M, B);
      dEps += M * u[a];
      dKap += B * u[a];
    }
    const double h = 1e-6;
    auto shifted = [&](double s) {
      std::vector<Eigen::Vector3d> y = p.x;
      for (std::size_t a = 0; a < y.size(); ++a)
      {
        y[a] += s * u[a];
      }
      SurfaceGeometry gs;
      EXPECT_TRUE(evaluateGeometry(p.sf, p.ids, y, gs));
      return gs;
    };
    const SurfaceGeometry gp = shifted(h), gm = shifted(-h);
    const Voigt fdEps = (membraneStrain(gp.g, g.g) - membraneStrain(gm.g, g.g)) / (2 * h);
    const Voigt fdKap = (bendingStrain(gp.b, g.b) - bendingStrain(gm.b, g.b)) / (2 * h);
    EXPECT_LT((dEps - fdEps).norm(), 1e-5 * fdEps.norm()) << dEps.transpose() << " vs " << fdEps.transpose();
    EXPECT_LT((dKap - fdKap).norm(), 1e-5 * fdKap.norm()) << dKap.transpose() << " vs " << fdKap.transpose();
  }
}

TEST(ShellStrain, RigidMotionsHaveNoStrain)
{
  Patch p = curvedPatch(5);
  SurfaceGeometry g;
  ASSERT_TRUE(evaluateGeometry(p.sf, p.ids, p.x, g));
  const Eigen::Vector3d w(0.3, -1.2, 0.7), v(1.0, 2.0, -0.5);
  Voigt dEps = Voigt::Zero(), dKap = Voigt::Zero();
  double scale = 0;
  for (std::size_t a = 0; a < p.x.size(); ++a)
  {
    Eigen::Matrix3d M, B;
    strainBlocks(g, p.sf, a, M, B);
    const Eigen::Vector3d u = w.cross(p.x[a]) + v;
    dEps += M * u;
    dKap += B * u;
    scale = std::max(scale, B.norm() * u.norm());
  }
  EXPECT_LT(dEps.norm(), 1e-12 * scale);
  EXPECT_LT(dKap.norm(), 1e-12 * scale);
}

TEST(ShellStrain, ConstitutiveMatrixIsFrameIndependent)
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
    EXPECT_NEAR(ep.dot(Dp * ep), e.dot(D * e), 1e-12);
  }
  // nu = 0: the Frobenius norm of the strain (the paper's energy).
  const Voigt e = toVoigt(E);
  EXPECT_NEAR(e.dot(constitutiveMatrix(Eigen::Matrix2d::Identity(), 0.0) * e), E.squaredNorm(), 1e-14);
}
