// PointMorph Core: moving least squares shape functions with full first and second derivatives.
#pragma once

#include "Geometry/Basis.h"

#include <Eigen/Core>

#include <vector>

namespace pointmorph
{

/// Values of the MLS shape functions phi_I of a neighbourhood at one evaluation point, and their full
/// derivatives with respect to the chart coordinates theta (not the scaled ones).
struct ShapeFunctions
{
  std::vector<double> phi, d1, d2, d11, d12, d22;
  double radius = 0.0;    ///< support radius used (after growth)
  double condition = 0.0; ///< cond(A) of the scaled moment matrix at the evaluation point
  bool pseudoInverse = false;
  std::size_t size() const { return phi.size(); }
};

/// Quartic spline weight w(d) = 1 - 6d^2 + 8d^3 - 3d^4 on d in [0,1] (C2, as second derivatives need).
double quarticSpline(double d);

/**
 * Evaluate the MLS shape functions of `nodes` (chart coordinates) at `x` for a fixed support radius.
 * Coordinates are scaled by 1/radius (xi = theta / r) so that the moment matrix is well scaled; the basis
 * is centred at the chart origin, not at x, so that the derivative formulas
 *   gamma = A^-1 p, gamma_k = A^-1 (p_k - A_k gamma),
 *   gamma_kl = A^-1 (p_kl - A_k gamma_l - A_l gamma_k - A_kl gamma)
 * are exact. If cond(A) >= conditionLimit the pseudo-inverse (eigenvalues below lambda_max /
 * conditionLimit dropped) is used and pseudoInverse is set; derivatives are then approximate.
 */
void evaluateShapeFunctions(const std::vector<Eigen::Vector2d>& nodes, double radius,
  const Eigen::Vector2d& x, Basis basis, double conditionLimit, ShapeFunctions& out);

/**
 * Choose the support: start at `radius`, grow by 1.25 (at most `maxGrowth` times) until cond(A) at x is
 * below conditionLimit, then evaluate. Falls back to the pseudo-inverse if the limit is never met
 * (nearly collinear neighbourhoods).
 */
void shapeFunctionsWithSupportGuard(const std::vector<Eigen::Vector2d>& nodes, double radius,
  const Eigen::Vector2d& x, Basis basis, double conditionLimit, ShapeFunctions& out, int maxGrowth = 8);

} // namespace pointmorph
