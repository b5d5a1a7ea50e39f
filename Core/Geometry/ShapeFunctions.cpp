#include "Geometry/ShapeFunctions.h"

#include <Eigen/Eigenvalues>

#include <cmath>

namespace pointmorph
{

namespace
{
// Basis p(xi) and its derivatives for M = 3 (linear) or 6 (quadratic) terms. Index 0: value; 1, 2:
// d/dxi1, d/dxi2; 3, 4, 5: d11, d12, d22. Fixed sizes: the moment matrices are 3x3 or 6x6 and Eigen
// unrolls them (the dynamic-size version took 70% of the bar's plan set-up).
template <int M>
void basisAt(const Eigen::Vector2d& xi, Eigen::Matrix<double, M, 1> p[6])
{
  for (int i = 0; i < 6; ++i)
  {
    p[i].setZero();
  }
  const double x = xi(0), y = xi(1);
  p[0](0) = 1.0;
  p[0](1) = x;
  p[0](2) = y;
  p[1](1) = 1.0;
  p[2](2) = 1.0;
  if constexpr (M == 6)
  {
    p[0](3) = x * x;
    p[0](4) = x * y;
    p[0](5) = y * y;
    p[1](3) = 2.0 * x;
    p[1](4) = y;
    p[2](4) = x;
    p[2](5) = 2.0 * y;
    p[3](3) = 2.0;
    p[4](4) = 1.0;
    p[5](5) = 2.0;
  }
}

template <int M>
Eigen::Matrix<double, M, 1> basisValue(const Eigen::Vector2d& xi)
{
  Eigen::Matrix<double, M, 1> p;
  const double x = xi(0), y = xi(1);
  p(0) = 1.0;
  p(1) = x;
  p(2) = y;
  if constexpr (M == 6)
  {
    p(3) = x * x;
    p(4) = x * y;
    p(5) = y * y;
  }
  return p;
}

// Weight of a node at scaled offset delta = xi - xi_I and its derivatives with respect to xi.
void weightAt(const Eigen::Vector2d& delta, double& w, Eigen::Vector2d& dw, Eigen::Matrix2d& ddw)
{
  const double d = delta.norm();
  if (d >= 1.0)
  {
    w = 0.0;
    dw.setZero();
    ddw.setZero();
    return;
  }
  w = quarticSpline(d);
  // w'(d)/d = -12 + 24 d - 12 d^2 is finite at d = 0, so dw = g(d) delta is smooth.
  const double g = -12.0 + 24.0 * d - 12.0 * d * d;
  dw = g * delta;
  ddw = g * Eigen::Matrix2d::Identity();
  if (d > 0.0)
  {
    // g'(d) / d * delta delta^T with g'(d) = 24 - 24 d; delta delta^T / d -> 0 as d -> 0.
    ddw += ((24.0 - 24.0 * d) / d) * (delta * delta.transpose());
  }
}
} // namespace

double quarticSpline(double d)
{
  if (d >= 1.0)
  {
    return 0.0;
  }
  const double d2 = d * d;
  return 1.0 - 6.0 * d2 + 8.0 * d2 * d - 3.0 * d2 * d2;
}

namespace
{
template <int M>
void evaluateShapeFunctionsOf(const std::vector<Eigen::Vector2d>& nodes, double radius,
  const Eigen::Vector2d& x, double conditionLimit, ShapeFunctions& out)
{
  using Vec = Eigen::Matrix<double, M, 1>;
  using Mat = Eigen::Matrix<double, M, M>;
  constexpr int m = M;
  const std::size_t n = nodes.size();
  const Eigen::Vector2d xi = x / radius;

  std::vector<Vec> pI(n);
  std::vector<double> w(n);
  std::vector<Eigen::Vector2d> dw(n);
  std::vector<Eigen::Matrix2d> ddw(n);
  Mat A = Mat::Zero(), A1 = Mat::Zero(), A2 = Mat::Zero();
  Mat A11 = Mat::Zero(), A12 = Mat::Zero(), A22 = Mat::Zero();
  for (std::size_t I = 0; I < n; ++I)
  {
    const Eigen::Vector2d xiI = nodes[I] / radius;
    pI[I] = basisValue<M>(xiI);
    weightAt(xi - xiI, w[I], dw[I], ddw[I]);
    const Mat pp = pI[I] * pI[I].transpose();
    A += w[I] * pp;
    A1 += dw[I](0) * pp;
    A2 += dw[I](1) * pp;
    A11 += ddw[I](0, 0) * pp;
    A12 += ddw[I](0, 1) * pp;
    A22 += ddw[I](1, 1) * pp;
  }

  // Inverse (or pseudo-inverse) through the symmetric eigen-decomposition: the same code path gives
  // the condition number, the inverse and the fallback.
  Eigen::SelfAdjointEigenSolver<Mat> eig(A);
  const Vec lambda = eig.eigenvalues();
  const double lmax = std::max(lambda(m - 1), 0.0);
  const double lmin = std::max(lambda(0), 0.0);
  out.condition = lmin > 0.0 ? lmax / lmin : INFINITY;
  out.pseudoInverse = !(out.condition < conditionLimit);
  Vec inv;
  for (int i = 0; i < m; ++i)
  {
    const bool keep = lambda(i) > 0.0 && (!out.pseudoInverse || lambda(i) * conditionLimit > lmax);
    inv(i) = keep ? 1.0 / lambda(i) : 0.0;
  }
  const Mat Ainv = eig.eigenvectors() * inv.asDiagonal() * eig.eigenvectors().transpose();

  Vec p[6];
  basisAt<M>(xi, p);
  const Vec g = Ainv * p[0];
  const Vec g1 = Ainv * (p[1] - A1 * g);
  const Vec g2 = Ainv * (p[2] - A2 * g);
  const Vec g11 = Ainv * (p[3] - 2.0 * A1 * g1 - A11 * g);
  const Vec g12 = Ainv * (p[4] - A1 * g2 - A2 * g1 - A12 * g);
  const Vec g22 = Ainv * (p[5] - 2.0 * A2 * g2 - A22 * g);

  out.radius = radius;
  out.phi.resize(n);
  out.d1.resize(n);
  out.d2.resize(n);
  out.d11.resize(n);
  out.d12.resize(n);
  out.d22.resize(n);
  const double s1 = 1.0 / radius, s2 = s1 * s1; // d/dtheta = (1/r) d/dxi
  for (std::size_t I = 0; I < n; ++I)
  {
    const double gp = g.dot(pI[I]);
    const double g1p = g1.dot(pI[I]), g2p = g2.dot(pI[I]);
    out.phi[I] = w[I] * gp;
    out.d1[I] = s1 * (dw[I](0) * gp + w[I] * g1p);
    out.d2[I] = s1 * (dw[I](1) * gp + w[I] * g2p);
    out.d11[I] = s2 * (ddw[I](0, 0) * gp + 2.0 * dw[I](0) * g1p + w[I] * g11.dot(pI[I]));
    out.d12[I] = s2 * (ddw[I](0, 1) * gp + dw[I](0) * g2p + dw[I](1) * g1p + w[I] * g12.dot(pI[I]));
    out.d22[I] = s2 * (ddw[I](1, 1) * gp + 2.0 * dw[I](1) * g2p + w[I] * g22.dot(pI[I]));
  }
}
} // namespace

void evaluateShapeFunctions(const std::vector<Eigen::Vector2d>& nodes, double radius,
  const Eigen::Vector2d& x, Basis basis, double conditionLimit, ShapeFunctions& out)
{
  if (basis == Basis::Quadratic)
  {
    evaluateShapeFunctionsOf<6>(nodes, radius, x, conditionLimit, out);
  }
  else
  {
    evaluateShapeFunctionsOf<3>(nodes, radius, x, conditionLimit, out);
  }
}

void shapeFunctionsWithSupportGuard(const std::vector<Eigen::Vector2d>& nodes, double radius,
  const Eigen::Vector2d& x, Basis basis, double conditionLimit, ShapeFunctions& out, int maxGrowth)
{
  double r = radius;
  for (int grow = 0; grow <= maxGrowth; ++grow, r *= 1.25)
  {
    evaluateShapeFunctions(nodes, r, x, basis, conditionLimit, out);
    if (!out.pseudoInverse)
    {
      return;
    }
  }
  // Never well conditioned (e.g. a strip two points wide): keep the local support, pseudo-invert.
  evaluateShapeFunctions(nodes, radius, x, basis, conditionLimit, out);
}

} // namespace pointmorph
