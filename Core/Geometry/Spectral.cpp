// PointMorph Core: Laplace-Beltrami operator of a point cloud, its eigenbasis, ZoomOut (Spectral.h).
#include "Geometry/Spectral.h"

#include "Geometry/Neighborhoods.h"
#include "Numerics/Parallel.h"

#include <Eigen/Dense>
#include <Eigen/SparseCholesky>
#include <Spectra/SymEigsShiftSolver.h>

#include <algorithm>
#include <cmath>
#include <limits>
#include <numeric>
#include <string>

namespace pointmorph
{

namespace
{
// Oriented normals more than 60 degrees apart: not neighbours on the surface.
constexpr double NeighbourCosine = 0.0;
// An open cell reaches this share of the mean distance to its 6 nearest neighbours.
constexpr double OpenCellReach = 0.6;
// Neighbours more than atan(PlaneSlope) out of the tangent plane: not neighbours on the surface either.
constexpr double PlaneSlope = 0.5;

struct Vertex2
{
  Eigen::Vector2d p;
  int label; // the cut that made the edge from this vertex to the next (-1: the starting box)
};

// Cuts the convex polygon by a.x <= c; the new edge gets label `label`.
void cut(
  std::vector<Vertex2>& poly, const Eigen::Vector2d& a, double c, int label, std::vector<Vertex2>& scratch)
{
  scratch.clear();
  const std::size_t n = poly.size();
  for (std::size_t i = 0; i < n; ++i)
  {
    const Vertex2& P = poly[i];
    const Vertex2& Q = poly[(i + 1) % n];
    const double fp = a.dot(P.p) - c, fq = a.dot(Q.p) - c;
    const bool pin = fp <= 0.0, qin = fq <= 0.0;
    if (pin)
    {
      scratch.push_back(P);
    }
    if (pin != qin)
    {
      const Eigen::Vector2d I = P.p + (fp / (fp - fq)) * (Q.p - P.p);
      scratch.push_back({ I, pin ? label : P.label });
    }
  }
  poly.swap(scratch);
}

// Point i's Voronoi cell among its neighbours idx (idx[0] = i) in its tangent plane: q gets the
// neighbours' plane coordinates, poly the cell, length the cell edge each neighbour shares, area its area.
// False when the cell is not closed by the neighbours (an edge of the starting box is left).
bool voronoiCell(const Points& points, const Points& normals, std::size_t i,
  const std::vector<std::size_t>& idx, std::vector<Eigen::Vector2d>& q, std::vector<Vertex2>& poly,
  std::vector<Vertex2>& scratch, std::vector<double>& length, double& area, double cap)
{
  Eigen::Vector3d nrm;
  if (!normals.empty() && normals[i].squaredNorm() > 0.0)
  {
    nrm = normals[i].normalized();
  }
  else
  {
    Eigen::Vector3d mean = Eigen::Vector3d::Zero();
    for (std::size_t j : idx)
    {
      mean += points[j];
    }
    mean /= double(idx.size());
    Eigen::Matrix3d cov = Eigen::Matrix3d::Zero();
    for (std::size_t j : idx)
    {
      cov += (points[j] - mean) * (points[j] - mean).transpose();
    }
    nrm = Eigen::SelfAdjointEigenSolver<Eigen::Matrix3d>(cov).eigenvectors().col(0);
  }
  const Eigen::Vector3d u = nrm.unitOrthogonal(), v = nrm.cross(u);
  q.clear();
  double reach = 0.0;
  for (std::size_t k = 1; k < idx.size(); ++k)
  {
    const Eigen::Vector3d d = points[idx[k]] - points[i];
    q.emplace_back(d.dot(u), d.dot(v));
    reach = std::max(reach, q.back().norm());
    // With oriented normals, a neighbour facing away is the other side of a thin part or a limb that
    // touches: it is not a neighbour on the surface (a zero vector never cuts the cell).
    // Likewise a neighbour far out of the tangent plane (a limb lying along the body at a slant).
    const bool facesAway =
      !normals.empty() && normals[idx[k]].dot(nrm) < NeighbourCosine * normals[idx[k]].norm();
    if (facesAway || std::abs(d.dot(nrm)) > PlaneSlope * q.back().norm())
    {
      q.back().setZero();
    }
  }
  if (cap > 0.0)
  {
    // An octagon about the point instead of the box: a cell the neighbours leave open (a rim, where the
    // surface turns away from the tangent plane) reaches about as far as its closed side.
    const std::vector<double> kept = [&] {
      std::vector<double> r;
      for (const Eigen::Vector2d& x : q)
      {
        if (x.squaredNorm() > 0.0)
        {
          r.push_back(x.norm());
        }
      }
      std::sort(r.begin(), r.end());
      return r;
    }();
    const std::size_t few = std::min<std::size_t>(kept.size(), 6);
    double rho = 0.0;
    for (std::size_t k = 0; k < few; ++k)
    {
      rho += kept[k] / double(few);
    }
    rho = few > 0 ? cap * rho : reach;
    poly.clear();
    for (int k = 0; k < 8; ++k)
    {
      const double a = 2.0 * 3.14159265358979323846 * (k + 0.5) / 8.0;
      poly.push_back(
        { rho / std::cos(3.14159265358979323846 / 8.0) * Eigen::Vector2d(std::cos(a), std::sin(a)), -1 });
    }
  }
  else
  {
    poly = { { { -reach, -reach }, -1 }, { { reach, -reach }, -1 }, { { reach, reach }, -1 },
      { { -reach, reach }, -1 } };
  }
  for (std::size_t k = 0; k < q.size() && poly.size() >= 3; ++k)
  {
    const double qq = q[k].squaredNorm();
    if (qq > 0.0)
    {
      cut(poly, q[k], 0.5 * qq, int(k), scratch);
    }
  }
  length.assign(q.size(), 0.0);
  area = 0.0;
  bool closed = true;
  for (std::size_t k = 0; k < poly.size(); ++k)
  {
    const Eigen::Vector2d& a = poly[k].p;
    const Eigen::Vector2d& b = poly[(k + 1) % poly.size()].p;
    area += 0.5 * (a.x() * b.y() - a.y() * b.x());
    if (poly[k].label >= 0)
    {
      length[std::size_t(poly[k].label)] += (b - a).norm();
    }
    else
    {
      closed = false;
    }
  }
  return closed;
}

// Spectra's operator for shift-invert of A = M^-1/2 L M^-1/2: (A - sigma)^-1 x = M^1/2 (L - sigma M)^-1 M^1/2
// x.
class ShiftInvert
{
public:
  using Scalar = double;
  struct Aborted
  {
  };
  ShiftInvert(const LaplaceBeltrami& lb, const ProgressCallback& progress)
    : Lb(lb)
    , Progress(progress)
    , SqrtMass(lb.mass.cwiseSqrt())
  {
  }
  Eigen::Index rows() const { return Lb.mass.size(); }
  Eigen::Index cols() const { return Lb.mass.size(); }
  void set_shift(const double& sigma)
  {
    Eigen::SparseMatrix<double> A = Lb.stiffness;
    for (Eigen::Index i = 0; i < A.rows(); ++i)
    {
      A.coeffRef(i, i) -= sigma * Lb.mass[i];
    }
    Solver.compute(A);
    Ok = Solver.info() == Eigen::Success;
  }
  void perform_op(const double* in, double* out) const
  {
    // Abort is checked every 16 products (a product is one pair of triangular solves).
    if ((++Products & 15) == 0 &&
      !report(Progress, std::min(0.99, double(Products) / 2000.0), "eigenfunctions"))
    {
      throw Aborted();
    }
    const Eigen::Map<const Eigen::VectorXd> x(in, rows());
    Eigen::Map<Eigen::VectorXd> y(out, rows());
    y = SqrtMass.cwiseProduct(Solver.solve(SqrtMass.cwiseProduct(x)));
  }
  bool Ok = false;

private:
  const LaplaceBeltrami& Lb;
  const ProgressCallback& Progress;
  Eigen::VectorXd SqrtMass;
  Eigen::SimplicialLDLT<Eigen::SparseMatrix<double>> Solver;
  mutable long Products = 0;
};
} // namespace

Status pointCloudLaplacian(const Points& points, const Points& normals, int neighbours, LaplaceBeltrami& out)
{
  const std::size_t n = points.size();
  if (neighbours < 3 || n < std::size_t(neighbours) + 1)
  {
    return Status::invalid("the Laplace-Beltrami operator needs more than " + std::to_string(neighbours) +
      " points (has " + std::to_string(n) + ")");
  }
  if (!normals.empty() && normals.size() != n)
  {
    return Status::invalid("the Laplace-Beltrami operator got " + std::to_string(normals.size()) +
      " normals for " + std::to_string(n) + " points");
  }
  const PointIndex index(points);
  std::vector<std::vector<std::pair<std::size_t, double>>> rowsOf(n);
  Eigen::VectorXd mass(n);
  std::vector<char> open(n, 0);
  parallelFor(n, 128, [&](std::size_t begin, std::size_t end) {
    std::vector<std::size_t> idx;
    std::vector<double> d2;
    std::vector<Vertex2> poly, scratch;
    std::vector<Eigen::Vector2d> q;
    std::vector<double> length;
    for (std::size_t i = begin; i < end; ++i)
    {
      // A cell not closed by k neighbours (a gap on one side of an irregular sample) is cut again from
      // 2 k and then 4 k of them.
      for (int k = neighbours; k <= 4 * neighbours; k *= 2)
      {
        index.nearest(points[i], k + 1, idx, d2);
        if (voronoiCell(points, normals, i, idx, q, poly, scratch, length, mass[Eigen::Index(i)], 0.0))
        {
          break;
        }
        if (k * 2 > 4 * neighbours)
        {
          open[i] = 1;
          voronoiCell(
            points, normals, i, idx, q, poly, scratch, length, mass[Eigen::Index(i)], OpenCellReach);
          break;
        }
      }
      rowsOf[i].clear();
      for (std::size_t k = 0; k < q.size(); ++k)
      {
        if (length[k] > 0.0)
        {
          rowsOf[i].emplace_back(idx[k + 1], length[k] / q[k].norm());
        }
      }
    }
  });
  std::vector<Eigen::Triplet<double>> triplets;
  for (std::size_t i = 0; i < n; ++i)
  {
    for (const auto& [j, w] : rowsOf[i])
    {
      // Half from each side: W = (W + W^T) / 2, L = D - W.
      triplets.emplace_back(int(i), int(j), -0.5 * w);
      triplets.emplace_back(int(j), int(i), -0.5 * w);
      triplets.emplace_back(int(i), int(i), 0.5 * w);
      triplets.emplace_back(int(j), int(j), 0.5 * w);
    }
  }
  out.stiffness.resize(Eigen::Index(n), Eigen::Index(n));
  out.stiffness.setFromTriplets(triplets.begin(), triplets.end());
  out.mass = mass;
  out.openCells = std::size_t(std::count(open.begin(), open.end(), 1));
  if (!(mass.minCoeff() > 0.0) || !mass.allFinite())
  {
    return Status::numerical("the Laplace-Beltrami operator has a point with no area: repeated points?");
  }
  return Status::success();
}

Status laplaceEigenbasis(const LaplaceBeltrami& lb, int count, Eigen::VectorXd& values,
  Eigen::MatrixXd& vectors, const ProgressCallback& progress)
{
  const Eigen::Index n = lb.mass.size();
  if (count < 1 || count + 2 > n)
  {
    return Status::invalid("asked for " + std::to_string(count) + " eigenfunctions of an operator on " +
      std::to_string(n) + " points: ask for 1 to " + std::to_string(std::max<Eigen::Index>(n - 2, 1)) +
      " (spectralSize), or give more points");
  }
  // Shift just below zero, so that L - sigma M is positive definite: a small share of the lowest
  // non-zero eigenvalue (about 8 pi / area for a sphere-like shape).
  const double sigma = -1.0 / lb.mass.sum();
  ShiftInvert op(lb, progress);
  const Eigen::Index ncv = std::min<Eigen::Index>(n, std::max<Eigen::Index>(2 * count + 1, 20));
  try
  {
    Spectra::SymEigsShiftSolver<ShiftInvert> eigs(op, count, ncv, sigma);
    if (!op.Ok)
    {
      return Status::numerical("the Laplace-Beltrami operator could not be factorised");
    }
    eigs.init();
    eigs.compute(Spectra::SortRule::LargestMagn, 1000, 1e-9, Spectra::SortRule::SmallestAlge);
    if (eigs.info() != Spectra::CompInfo::Successful)
    {
      return Status::numerical("the Laplace-Beltrami eigenfunctions did not converge");
    }
    values = eigs.eigenvalues();
    const Eigen::MatrixXd psi = eigs.eigenvectors();
    // Ascending, and back from A's eigenvectors to L's: phi = M^-1/2 psi (M-orthonormal).
    std::vector<Eigen::Index> order(std::size_t(values.size()));
    std::iota(order.begin(), order.end(), 0);
    std::sort(
      order.begin(), order.end(), [&](Eigen::Index a, Eigen::Index b) { return values[a] < values[b]; });
    const Eigen::VectorXd inv = lb.mass.cwiseSqrt().cwiseInverse();
    Eigen::VectorXd sorted(values.size());
    vectors.resize(n, values.size());
    for (std::size_t k = 0; k < order.size(); ++k)
    {
      sorted[Eigen::Index(k)] = values[order[k]];
      vectors.col(Eigen::Index(k)) = inv.cwiseProduct(psi.col(order[k]));
    }
    values = sorted;
  }
  catch (const ShiftInvert::Aborted&)
  {
    return Status::cancelled();
  }
  return report(progress, 1.0, "eigenfunctions") ? Status::success() : Status::cancelled();
}

Status zoomOut(const Eigen::MatrixXd& sourceBasis, const Eigen::MatrixXd& targetBasis,
  const ZoomOutOptions& options, std::vector<std::size_t>& map, Eigen::MatrixXd* functionalMap,
  const ProgressCallback& progress)
{
  const Eigen::Index ns = sourceBasis.rows(), mt = targetBasis.rows();
  const int K = int(std::min(sourceBasis.cols(), targetBasis.cols()));
  if (options.startSize < 1 || options.step < 1 || options.endSize < options.startSize || options.endSize > K)
  {
    return Status::invalid(
      "ZoomOut needs 1 <= startSize <= endSize <= " + std::to_string(K) + " and step >= 1");
  }
  if (map.size() != std::size_t(ns) || mt < 1)
  {
    return Status::invalid("ZoomOut's initial map has " + std::to_string(map.size()) + " entries for " +
      std::to_string(ns) + " source points");
  }
  for (std::size_t t : map)
  {
    if (t >= std::size_t(mt))
    {
      return Status::invalid("ZoomOut's initial map names a target row that does not exist");
    }
  }
  std::vector<int> sizes;
  for (int k = options.startSize; k < options.endSize; k += options.step)
  {
    sizes.push_back(k);
  }
  sizes.push_back(options.endSize);
  Eigen::MatrixXd C;
  for (std::size_t s = 0; s < sizes.size(); ++s)
  {
    if (!report(progress, double(s) / double(sizes.size()), "ZoomOut"))
    {
      return Status::cancelled();
    }
    const Eigen::Index k = sizes[s];
    const auto A = sourceBasis.leftCols(k);
    Eigen::MatrixXd B(ns, k);
    for (Eigen::Index i = 0; i < ns; ++i)
    {
      B.row(i) = targetBasis.row(Eigen::Index(map[std::size_t(i)])).head(k);
    }
    C = A.colPivHouseholderQr().solve(B); // k x k: A C ~ B
    // Each source point's image in the target's basis, and the target row nearest it.
    nearestRows(A * C, targetBasis.leftCols(k), map);
  }
  if (functionalMap)
  {
    *functionalMap = C;
  }
  return report(progress, 1.0, "ZoomOut") ? Status::success() : Status::cancelled();
}

void nearestRows(
  const Eigen::MatrixXd& rows, const Eigen::MatrixXd& candidates, std::vector<std::size_t>& nearest)
{
  const Eigen::VectorXd cc = candidates.rowwise().squaredNorm();
  nearest.resize(std::size_t(rows.rows()));
  // |c|^2 - 2 r.c, in blocks of rows (one product each).
  parallelFor(std::size_t(rows.rows()), 64, [&](std::size_t begin, std::size_t end) {
    const Eigen::Index b = Eigen::Index(begin), len = Eigen::Index(end - begin);
    const Eigen::MatrixXd D = (-2.0 * rows.middleRows(b, len)) * candidates.transpose();
    for (Eigen::Index i = 0; i < len; ++i)
    {
      Eigen::Index best = 0;
      (D.row(i).transpose() + cc).minCoeff(&best);
      nearest[std::size_t(b + i)] = std::size_t(best);
    }
  });
}

std::vector<std::size_t> farthestPointSamples(const Points& points, std::size_t count)
{
  const std::size_t n = points.size();
  std::vector<std::size_t> out;
  if (count >= n)
  {
    out.resize(n);
    std::iota(out.begin(), out.end(), std::size_t(0));
    return out;
  }
  std::vector<double> d(n, std::numeric_limits<double>::infinity());
  std::size_t next = 0;
  for (std::size_t s = 0; s < count; ++s)
  {
    out.push_back(next);
    const Eigen::Vector3d p = points[next];
    std::size_t far = 0;
    double farD = -1.0;
    for (std::size_t i = 0; i < n; ++i)
    {
      d[i] = std::min(d[i], (points[i] - p).squaredNorm());
      if (d[i] > farD)
      {
        farD = d[i];
        far = i;
      }
    }
    next = far;
  }
  return out;
}

} // namespace pointmorph
