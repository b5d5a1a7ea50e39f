// PointMorph Core, Numerics: the sparse solvers SparseSystem offers. Its own header so that the numerics
// need none of the morph's options (MorphOptions.h includes it).
#pragma once

namespace pointmorph
{

/// Sparse solver for the Gauss-Newton systems.
enum class LinearSolver
{
  CholmodSupernodal, ///< CHOLMOD supernodal Cholesky, symbolic analysis reused: the default
  CholmodSimplicial, ///< CHOLMOD simplicial LL^T
  ConjugateGradient  ///< Eigen's Jacobi-preconditioned CG (for comparison)
};

} // namespace pointmorph
