// PointMorph Core: the spectral start of the correspondence (issue 11). A Laplace-Beltrami operator on a
// point-sampled surface, its lowest eigenfunctions, and ZoomOut (Melzer, Ren, Ovsjanikov, Wonka 2019,
// "ZOOMOUT: Spectral Upsampling for Efficient Shape Correspondence"), written from the paper: a
// functional map between the two eigenbases grown one band at a time, each from the pointwise map of the
// band before. docs/Correspondence.md says why and what it measured.
#pragma once

#include "Status.h"
#include "Geometry/Validation.h" // Points

#include <Eigen/Core>
#include <Eigen/SparseCore>

#include <cstddef>
#include <vector>

namespace pointmorph
{

/// L phi = lambda M phi: L symmetric positive semi-definite with zero row sums, M the lumped areas.
struct LaplaceBeltrami
{
  Eigen::SparseMatrix<double> stiffness;
  Eigen::VectorXd mass;
  std::size_t openCells = 0; ///< points whose local Voronoi cell was not closed by their neighbours
};

/**
 * The Laplace-Beltrami operator of a point-sampled surface (no mesh needed, so the same operator serves a
 * mesh's vertices and a resampled point cloud): each point's k nearest neighbours are projected onto its
 * tangent plane (normal given, or PCA of the neighbours when normals is empty), the point's Voronoi cell
 * among them is cut out by half-planes, its area is the mass, and each neighbour sharing a cell edge of
 * length l at distance d gets the weight l / d - the cotangent weight (cot a + cot b) / 2 of the local
 * Delaunay triangulation. The weights are symmetrised. Errors: fewer than neighbours + 1 points.
 */
Status pointCloudLaplacian(const Points& points, const Points& normals, int neighbours, LaplaceBeltrami& out);

/// The lowest `count` eigenpairs of L phi = lambda M phi (Spectra, shift-invert with an LDLT of
/// L - sigma M), ascending, phi M-orthonormal (vectors is n x count). Honours progress and its abort.
Status laplaceEigenbasis(const LaplaceBeltrami& lb, int count, Eigen::VectorXd& values,
  Eigen::MatrixXd& vectors, const ProgressCallback& progress = {});

/// ZoomOut's bands: from startSize eigenfunctions to endSize, step at a time.
struct ZoomOutOptions
{
  int startSize = 6;
  int endSize = 60;
  int step = 2;
};

/**
 * ZoomOut. sourceBasis (ns x K) and targetBasis (mt x K) hold the eigenfunctions at the points that take
 * part (all points, or samples), K >= endSize. map (ns entries, rows of targetBasis) is the initial
 * pointwise map on entry, the refined one on exit. For k = startSize, startSize + step, .., endSize:
 * C_k = argmin |A_k C - B_k[map]|^2 (A_k, B_k the first k columns), then map(i) = the row of B_k nearest
 * row i of A_k C_k. Also returns the last C. Honours progress and its abort.
 */
Status zoomOut(const Eigen::MatrixXd& sourceBasis, const Eigen::MatrixXd& targetBasis,
  const ZoomOutOptions& options, std::vector<std::size_t>& map, Eigen::MatrixXd* functionalMap = nullptr,
  const ProgressCallback& progress = {});

/// For each row of `rows`, the index of the nearest row of `candidates` (Euclidean; same column count),
/// by blocked products. ZoomOut's pointwise map, and the intrinsic placement's signature matches.
void nearestRows(
  const Eigen::MatrixXd& rows, const Eigen::MatrixXd& candidates, std::vector<std::size_t>& nearest);

/// count points of a set by farthest-point sampling from point 0 (deterministic); all when count >= size.
std::vector<std::size_t> farthestPointSamples(const Points& points, std::size_t count);

} // namespace pointmorph
