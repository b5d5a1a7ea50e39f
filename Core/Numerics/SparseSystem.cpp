#include "Numerics/SparseSystem.h"

#if defined(__GLIBC__)
#include <malloc.h>
#endif

#include <Eigen/IterativeLinearSolvers>
#include <Eigen/SparseCore>

#include <cholmod.h>
#include <dlfcn.h>

#include <algorithm>
#include <cstdint>
#include <limits>

namespace pointmorph
{

struct CholmodContext
{
  cholmod_common common;
  cholmod_factor* symbolic = nullptr;
  double flops = 0.0; // of one numeric factorisation, from the analysis
  CholmodContext()
  {
    cholmod_start(&common);
    common.print = 0; // errors come back as a Status; nothing printed into the ParaView terminal
  }
  ~CholmodContext()
  {
    if (symbolic)
    {
      cholmod_free_factor(&symbolic, &common);
    }
    cholmod_finish(&common);
  }
};

struct Factorization
{
  std::shared_ptr<CholmodContext> context;
  cholmod_factor* factor = nullptr;
  std::vector<double> values; // the matrix K it factors (without rho), for refinement
  LinearSolver solver = LinearSolver::CholmodSupernodal;
  std::shared_ptr<Eigen::SparseMatrix<double>> matrix; // for CG
  double rho = 0.0;
  ~Factorization()
  {
    if (factor)
    {
      cholmod_free_factor(&factor, &context->common);
    }
  }
};

namespace
{
// Threads inside the libraries CHOLMOD calls, set for the duration of one CHOLMOD call.
//
// OpenBLAS (Debian's libopenblas0-pthread behind libblas.so.3) keeps its worker threads yielding between
// calls; on the small dense blocks of a small factor they cost more than they give (measured on the
// 4000-surfel bar: 14% of the time in sched_yield).
//
// CHOLMOD 5.12's supernodal factorisation scatters each descendant's update with
// `#pragma omp parallel for num_threads(4)` (CHOLMOD_OMP_NUM_THREADS is a compile-time 4, no run-time
// setting): four OpenMP threads per supernode update on this 2-core machine, each region a futex
// wake-up. Measured on 2 cores (medians of 5 runs for the bar, 3 for torus and sphere, alternating): with
// OpenMP limited to one thread the continuation took 0.168 s instead of 0.254 s on the bar 4000/512, 0.90
// instead of 1.03 s on the torus 12000/1024 and 2.36 instead of 2.62 s on the sphere 10088/2048; limiting it
// to two threads was 5x slower. So every CHOLMOD call runs with max-active-levels 0 (OpenMP 5: regions become
// inactive, one thread) and the previous value is restored afterwards; it is a per-task ICV, so only
// this thread's CHOLMOD calls are affected. The BLAS underneath still uses its own threads for
// large factors.
//
// Both are looked up at run time: with the reference BLAS, another BLAS, or a CHOLMOD built without
// OpenMP these symbols are absent and nothing changes.
struct LibraryThreads
{
  using Set = void (*)(int);
  using Get = int (*)();
  Set setBlas = reinterpret_cast<Set>(dlsym(RTLD_DEFAULT, "openblas_set_num_threads"));
  Get getBlas = reinterpret_cast<Get>(dlsym(RTLD_DEFAULT, "openblas_get_num_threads"));
  Set setLevels = reinterpret_cast<Set>(dlsym(RTLD_DEFAULT, "omp_set_max_active_levels"));
  Get getLevels = reinterpret_cast<Get>(dlsym(RTLD_DEFAULT, "omp_get_max_active_levels"));
  int savedBlas = 0;
  int savedLevels = -1;
  explicit LibraryThreads(bool singleBlas)
  {
    if (singleBlas && setBlas && getBlas)
    {
      savedBlas = getBlas();
      setBlas(1);
    }
    if (setLevels && getLevels)
    {
      savedLevels = getLevels();
      setLevels(0);
    }
  }
  ~LibraryThreads()
  {
    if (savedBlas > 0)
    {
      setBlas(savedBlas);
    }
    if (savedLevels >= 0)
    {
      setLevels(savedLevels);
    }
  }
  LibraryThreads(const LibraryThreads&) = delete;
  LibraryThreads& operator=(const LibraryThreads&) = delete;
};

// Below this many flops a factorisation runs BLAS on one thread. Measured on 2 cores (medians of 5, one
// BLAS thread against two): torus 12000/1024 (1.5e9 flops) continuation 1.01 s against 1.16 s, cat
// (6.6e8) 1.19 s against 1.38 s; sphere 10088/2048 (5.1e9) 2.81 s against 2.15 s.
constexpr double SingleThreadBlasFlops = 3e9;

// A CHOLMOD view (no copy) of an upper-triangular CSC matrix.
cholmod_sparse upperView(
  std::size_t dim, std::vector<int>& colStart, std::vector<int>& rows, std::vector<double>& values)
{
  cholmod_sparse A;
  A.nrow = A.ncol = dim;
  A.nzmax = values.size();
  A.p = colStart.data();
  A.i = rows.data();
  A.nz = nullptr;
  A.x = values.data();
  A.z = nullptr;
  A.stype = 1;
  A.itype = CHOLMOD_INT;
  A.xtype = CHOLMOD_REAL;
  A.dtype = CHOLMOD_DOUBLE;
  A.sorted = 1;
  A.packed = 1;
  return A;
}
} // namespace

SparseSystem::SparseSystem() = default;
SparseSystem::~SparseSystem() = default;

Status SparseSystem::setPattern(
  std::size_t nodes, const std::vector<std::vector<std::size_t>>& lists, LinearSolver solver)
{
  Solver = solver;
  Dim = 3 * nodes;
  // Rows above the diagonal of node column J: the nodes below J in every list that holds J, each taken
  // once with a marker. (A std::set per column cost 7% of the bar's whole morph.)
  std::vector<std::vector<std::uint32_t>> holding(nodes);
  for (std::size_t l = 0; l < lists.size(); ++l)
  {
    for (std::size_t J : lists[l])
    {
      holding[J].push_back(std::uint32_t(l));
    }
  }
  RowNodes.assign(nodes, {});
  std::vector<std::size_t> mark(nodes, std::numeric_limits<std::size_t>::max());
  for (std::size_t J = 0; J < nodes; ++J)
  {
    auto& r = RowNodes[J];
    for (std::uint32_t l : holding[J])
    {
      for (std::size_t I : lists[l])
      {
        if (I < J && mark[I] != J)
        {
          mark[I] = J;
          r.push_back(I);
        }
      }
    }
    std::sort(r.begin(), r.end());
  }
  ColumnStart.assign(Dim + 1, 0);
  RowIndex.clear();
  for (std::size_t J = 0; J < nodes; ++J)
  {
    for (int c = 0; c < 3; ++c)
    {
      for (std::size_t I : RowNodes[J])
      {
        for (int r = 0; r < 3; ++r)
        {
          RowIndex.push_back(int(3 * I + r));
        }
      }
      for (int r = 0; r <= c; ++r)
      {
        RowIndex.push_back(int(3 * J + r));
      }
      ColumnStart[3 * J + c + 1] = int(RowIndex.size());
    }
  }
  Values.assign(RowIndex.size(), 0.0);

  Context = std::make_shared<CholmodContext>();
  if (Solver == LinearSolver::ConjugateGradient)
  {
    return Status::success();
  }
  cholmod_common& c = Context->common;
  c.supernodal = Solver == LinearSolver::CholmodSupernodal ? CHOLMOD_SUPERNODAL : CHOLMOD_SIMPLICIAL;
  c.final_ll = 1;
  cholmod_sparse A = upperView(Dim, ColumnStart, RowIndex, Values);
  Context->symbolic = cholmod_analyze(&A, &c);
  Context->flops = c.fl;
  if (!Context->symbolic || c.status < CHOLMOD_OK)
  {
    return Status::numerical("CHOLMOD symbolic analysis failed (out of memory?): reduce NumberOfNodes");
  }
  return Status::success();
}

double SparseSystem::factorFlops() const
{
  return Context ? Context->flops : 0.0;
}

void SparseSystem::setZero()
{
  std::fill(Values.begin(), Values.end(), 0.0);
}

void SparseSystem::setZeroColumns(std::size_t J0, std::size_t J1)
{
  if (J0 < J1)
  {
    std::fill(Values.begin() + ColumnStart[3 * J0], Values.begin() + ColumnStart[3 * J1], 0.0);
  }
}

std::size_t SparseSystem::blockOffset(std::size_t I, std::size_t J) const
{
  const int base = ColumnStart[3 * J];
  if (I == J)
  {
    return std::size_t(base) + 3 * RowNodes[J].size();
  }
  const auto& r = RowNodes[J];
  const std::size_t rank = std::size_t(std::lower_bound(r.begin(), r.end(), I) - r.begin());
  return std::size_t(base) + 3 * rank;
}

void SparseSystem::addBlockAt(std::size_t offset, std::size_t I, std::size_t J, const Eigen::Matrix3d& blk)
{
  // Within node column J the three scalar columns start at ColumnStart[3J + c]; the block's rows sit at
  // the same relative offset in each.
  const std::size_t rel = offset - std::size_t(ColumnStart[3 * J]);
  for (int c = 0; c < 3; ++c)
  {
    double* col = Values.data() + ColumnStart[3 * J + c] + rel;
    const int rmax = I == J ? c : 2;
    for (int r = 0; r <= rmax; ++r)
    {
      col[r] += blk(r, c);
    }
  }
}

void SparseSystem::addBlock(std::size_t I, std::size_t J, const Eigen::Matrix3d& block)
{
  addBlockAt(blockOffset(I, J), I, J, block);
}

Status SparseSystem::factorize(std::shared_ptr<const Factorization>& out)
{
  // Refactor in place when the caller hands back a factor nobody else holds (same pattern and solver):
  // no reallocation, no page faults for the factor's storage.
  std::shared_ptr<Factorization> f;
  if (out && out.use_count() == 1 && out->context == Context && out->solver == Solver)
  {
    f = std::const_pointer_cast<Factorization>(out);
  }
  else
  {
    f = std::make_shared<Factorization>();
    f->context = Context;
  }
  out.reset();
  f->values = Values;
  f->solver = Solver;
  double trace = 0.0;
  for (std::size_t j = 0; j < Dim; ++j)
  {
    trace += Values[ColumnStart[j + 1] - 1]; // the diagonal is the last entry of each column
  }
  if (!(trace > 0.0))
  {
    return Status::numerical("the stiffness matrix has no positive diagonal: check the material parameters");
  }
  f->rho = 1e-10 * trace / double(Dim);
  if (Solver == LinearSolver::ConjugateGradient)
  {
    auto M = std::make_shared<Eigen::SparseMatrix<double>>(int(Dim), int(Dim));
    std::vector<Eigen::Triplet<double>> trip;
    trip.reserve(Values.size());
    for (std::size_t j = 0; j < Dim; ++j)
    {
      for (int p = ColumnStart[j]; p < ColumnStart[j + 1]; ++p)
      {
        trip.emplace_back(RowIndex[p], int(j), Values[p] + (std::size_t(RowIndex[p]) == j ? f->rho : 0.0));
      }
    }
    M->setFromTriplets(trip.begin(), trip.end());
    f->matrix = M;
    out = f;
    return Status::success();
  }
  cholmod_common& c = Context->common;
  if (!f->factor)
  {
#if defined(__GLIBC__)
    // The factor is the largest allocation of a morph (0.3 GB at 8192 nodes) and goes to fresh pages
    // (mmap): heap memory that set-up freed cannot serve it. Hand that memory back first, so that the
    // peak is the live data plus the factor, not plus set-up's freed scratch.
    malloc_trim(0);
#endif
    f->factor = cholmod_copy_factor(Context->symbolic, &c);
  }
  cholmod_sparse A = upperView(Dim, ColumnStart, RowIndex, f->values);
  double beta[2] = { f->rho, 0.0 };
  {
    const LibraryThreads threads(Context->flops < SingleThreadBlasFlops);
    cholmod_factorize_p(&A, beta, nullptr, 0, f->factor, &c);
  }
  if (c.status != CHOLMOD_OK)
  {
    return Status::numerical("CHOLMOD factorisation failed (matrix not positive definite after "
                             "regularisation): the shell is too thin for double precision; raise Thickness");
  }
  out = f;
  return Status::success();
}

void SparseSystem::multiply(
  const std::vector<double>& values, const Eigen::VectorXd& x, Eigen::VectorXd& y) const
{
  y.setZero(Eigen::Index(Dim));
  for (std::size_t j = 0; j < Dim; ++j)
  {
    for (int p = ColumnStart[j]; p < ColumnStart[j + 1]; ++p)
    {
      const std::size_t i = std::size_t(RowIndex[p]);
      y(Eigen::Index(i)) += values[p] * x(Eigen::Index(j));
      if (i != j)
      {
        y(Eigen::Index(j)) += values[p] * x(Eigen::Index(i));
      }
    }
  }
}

Status SparseSystem::solve(const Factorization& f, const Eigen::VectorXd& b, Eigen::VectorXd& x) const
{
  auto rawSolve = [&](const Eigen::VectorXd& rhs, Eigen::VectorXd& sol) -> bool {
    if (f.solver == LinearSolver::ConjugateGradient)
    {
      Eigen::ConjugateGradient<Eigen::SparseMatrix<double>, Eigen::Upper> cg;
      // K + rho I is very ill-conditioned (alpha / beta ~ 1e5): a tight tolerance is never reached and
      // every solve would run to the cap. CG is a comparison option, not the default.
      cg.setTolerance(1e-8);
      cg.setMaxIterations(int(std::min<std::size_t>(5 * Dim, 5000)));
      cg.compute(*f.matrix);
      sol = cg.solve(rhs);
      return cg.info() == Eigen::Success || cg.info() == Eigen::NoConvergence;
    }
    cholmod_common& c = f.context->common;
    cholmod_dense B;
    B.nrow = Dim;
    B.ncol = 1;
    B.nzmax = Dim;
    B.d = Dim;
    B.x = const_cast<double*>(rhs.data());
    B.z = nullptr;
    B.xtype = CHOLMOD_REAL;
    B.dtype = CHOLMOD_DOUBLE;
    const LibraryThreads threads(true); // triangular solves are memory bound: one BLAS thread
    cholmod_dense* X = cholmod_solve(CHOLMOD_A, f.factor, &B, &c);
    if (!X)
    {
      return false;
    }
    sol = Eigen::Map<Eigen::VectorXd>(static_cast<double*>(X->x), Eigen::Index(Dim));
    cholmod_free_dense(&X, &c);
    return true;
  };
  if (!rawSolve(b, x))
  {
    return Status::numerical("the sparse solve failed");
  }
  // One step of iterative refinement against K itself (not K + rho I).
  Eigen::VectorXd Kx, dx;
  multiply(f.values, x, Kx);
  if (!rawSolve(b - Kx, dx))
  {
    return Status::numerical("the sparse solve failed");
  }
  x += dx;
  return Status::success();
}

std::size_t SparseSystem::factorNonZeros(const Factorization& f) const
{
  if (!f.factor)
  {
    return Values.size();
  }
  if (f.factor->is_super)
  {
    return f.factor->xsize;
  }
  return f.factor->nzmax;
}

Eigen::MatrixXd SparseSystem::dense() const
{
  Eigen::MatrixXd K = Eigen::MatrixXd::Zero(Eigen::Index(Dim), Eigen::Index(Dim));
  for (std::size_t j = 0; j < Dim; ++j)
  {
    for (int p = ColumnStart[j]; p < ColumnStart[j + 1]; ++p)
    {
      K(RowIndex[p], Eigen::Index(j)) = Values[p];
      K(Eigen::Index(j), RowIndex[p]) = Values[p];
    }
  }
  return K;
}

} // namespace pointmorph
