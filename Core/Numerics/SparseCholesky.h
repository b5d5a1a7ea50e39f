// PointMorph Core, Numerics: a scalar sparse SPD matrix factorised once by CHOLMOD and solved for many
// right-hand sides (the mesh-scale level of a frame, Morph/FineLevel.h).
#pragma once

#include "Status.h"

#include <Eigen/Core>
#include <Eigen/SparseCore>

#include <cstddef>
#include <memory>
#include <vector>

namespace pointmorph
{

/**
 * @class SparseCholesky
 * @brief A symmetric positive definite n x n sparse matrix, its CHOLMOD factor (Eigen's CholmodSupport:
 * supernodal LL^T with CHOLMOD's fill-reducing ordering), and solves with it.
 *
 * SparseSystem holds the 3N x 3N Gauss-Newton systems over node pairs; this is for the scalar systems
 * whose three coordinates share one matrix, so one factor serves all three columns of a right-hand side.
 * Not thread-safe: CHOLMOD's workspace belongs to the factor.
 *
 * @sa SparseSystem
 */
class SparseCholesky
{
public:
  SparseCholesky();
  ~SparseCholesky();
  SparseCholesky(const SparseCholesky&) = delete;
  SparseCholesky& operator=(const SparseCholesky&) = delete;
  SparseCholesky(SparseCholesky&&) noexcept;
  SparseCholesky& operator=(SparseCholesky&&) noexcept;

  /// Factorise the matrix with these entries (duplicates are summed; both triangles or only the upper
  /// one, as given: only the upper triangle is read). Fails if it is not positive definite.
  Status factorize(std::size_t n, const std::vector<Eigen::Triplet<double>>& entries);
  bool ready() const;
  std::size_t dimension() const { return Dim; }
  /// Solve A X = B (B: n rows, any number of columns). Requires ready().
  void solve(const Eigen::MatrixXd& B, Eigen::MatrixXd& X) const;

private:
  struct Impl;
  std::unique_ptr<Impl> Factor;
  std::size_t Dim = 0;
};

} // namespace pointmorph
