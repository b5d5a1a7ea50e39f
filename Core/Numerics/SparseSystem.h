// PointMorph Core: the sparse symmetric stiffness system and its CHOLMOD factorisation.
#pragma once

#include "Numerics/LinearSolver.h"
#include "Status.h"

#include <Eigen/Core>

#include <cstddef>
#include <memory>
#include <vector>

namespace pointmorph
{

struct CholmodContext;
struct Factorization;

/**
 * @class SparseSystem
 * @brief 3N x 3N symmetric matrix over node pairs that share a quadrature point, upper triangle in CSC.
 *
 * The pattern and CHOLMOD's symbolic analysis (fill-reducing ordering, supernodes) are computed once per
 * plan; each factorize() is numeric only. The stiffness K is positive semi-definite with the six rigid
 * modes as null space. Instead of the indefinite saddle-point system [K C^T; C 0] we factor the SPD matrix
 * K + rho I (rho = 1e-10 of the mean diagonal) with supernodal Cholesky and then project the solution onto
 * the constraint C dx = 0 (see MorphPlan); one step of iterative refinement against K removes the
 * O(rho / lambda) error of the soft modes. This keeps the fastest factorisation CHOLMOD has and keeps the
 * constraint rows (which are dense) out of the sparse matrix.
 */
class SparseSystem
{
public:
  SparseSystem();
  ~SparseSystem();
  SparseSystem(const SparseSystem&) = delete;
  SparseSystem& operator=(const SparseSystem&) = delete;

  /// Pattern from the node lists of all quadrature points; runs the symbolic analysis.
  Status setPattern(
    std::size_t nodes, const std::vector<std::vector<std::size_t>>& lists, LinearSolver solver);

  void setZero();
  /// Zero the values of node columns [J0, J1) only (a worker of a column-parallel assembly).
  void setZeroColumns(std::size_t J0, std::size_t J1);
  /// Add a 3x3 block at node pair (I, J), I <= J; for I == J only the upper part is used.
  void addBlock(std::size_t I, std::size_t J, const Eigen::Matrix3d& block);
  /// Locate a block once, add many times (for tight loops): offset of (I, J) in the value array.
  std::size_t blockOffset(std::size_t I, std::size_t J) const;
  void addBlockAt(std::size_t offset, std::size_t I, std::size_t J, const Eigen::Matrix3d& block);

  /// Numeric factorisation of K + rho I; the result can be kept and reused. If `out` holds the only
  /// reference to an earlier factor of this system, its storage is reused.
  Status factorize(std::shared_ptr<const Factorization>& out);

  /// Solve K dx = b with a kept factorisation (plus one refinement step against its own K).
  Status solve(const Factorization& f, const Eigen::VectorXd& b, Eigen::VectorXd& x) const;

  std::size_t dimension() const { return Dim; }
  std::size_t matrixNonZeros() const { return Values.size(); }
  /// Flops of one numeric factorisation (from the symbolic analysis; 0 for CG).
  double factorFlops() const;
  std::size_t factorNonZeros(const Factorization& f) const;

  /// Dense copy of the current (unfactored) matrix, symmetric; tests only.
  Eigen::MatrixXd dense() const;

private:
  void multiply(const std::vector<double>& values, const Eigen::VectorXd& x, Eigen::VectorXd& y) const;

  std::size_t Dim = 0;
  LinearSolver Solver = LinearSolver::CholmodSupernodal;
  std::vector<int> ColumnStart;                   // scalar CSC column pointers (Dim + 1)
  std::vector<int> RowIndex;                      // scalar CSC row indices
  std::vector<double> Values;                     // scalar CSC values
  std::vector<std::vector<std::size_t>> RowNodes; // per node J: sorted nodes I < J sharing a quadrature point
  std::shared_ptr<CholmodContext> Context;
};

} // namespace pointmorph
