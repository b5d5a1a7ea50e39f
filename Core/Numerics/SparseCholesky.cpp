// PointMorph Core, Numerics: SparseCholesky, Eigen's CholmodSupport around CHOLMOD's supernodal LL^T.
#include "Numerics/SparseCholesky.h"

#include <Eigen/CholmodSupport>

namespace pointmorph
{

struct SparseCholesky::Impl
{
  Eigen::CholmodSupernodalLLT<Eigen::SparseMatrix<double>, Eigen::Upper> llt;
};

SparseCholesky::SparseCholesky() = default;
SparseCholesky::~SparseCholesky() = default;
SparseCholesky::SparseCholesky(SparseCholesky&&) noexcept = default;
SparseCholesky& SparseCholesky::operator=(SparseCholesky&&) noexcept = default;

Status SparseCholesky::factorize(std::size_t n, const std::vector<Eigen::Triplet<double>>& entries)
{
  Factor.reset();
  Dim = 0;
  Eigen::SparseMatrix<double> A{ Eigen::Index(n), Eigen::Index(n) };
  std::vector<Eigen::Triplet<double>> upper;
  upper.reserve(entries.size());
  for (const auto& e : entries)
  {
    if (e.row() <= e.col())
    {
      upper.push_back(e);
    }
  }
  A.setFromTriplets(upper.begin(), upper.end());
  auto f = std::make_unique<Impl>();
  f->llt.compute(A);
  if (f->llt.info() != Eigen::Success)
  {
    return Status::numerical("the sparse Cholesky factorisation failed: the matrix is not positive definite");
  }
  Factor = std::move(f);
  Dim = n;
  return Status::success();
}

bool SparseCholesky::ready() const
{
  return Factor != nullptr;
}

void SparseCholesky::solve(const Eigen::MatrixXd& B, Eigen::MatrixXd& X) const
{
  X = Factor->llt.solve(B);
}

} // namespace pointmorph
