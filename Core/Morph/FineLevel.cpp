// PointMorph Core, stage 5b: the mesh-scale level of a frame (FineLevel.h says what it solves).
//
// The graph and weights (with the rotation fits about each point, before the centroid), measured against
// ARAP-c (bend: the mean dihedral-angle error over t = 0.25, 0.5, 0.75, as a ratio to ARAP-c's;
// Benchmarks/FIDELITY.md). On an emulation of the level in numpy with the plain blend (1 - t) e0 + t R^T e1,
// fed the filter's own frames of horse_ref -> horse-01: 12 edge neighbours 1.51x against 1.55x with 8
// and 1.50x with 16 (each neighbour more costs a frame's solve); the mesh's own edges instead of the point
// graph 1.51x (the level needs no triangles); rotations fitted over 16 neighbours 1.51x against 1.57x over 8
// and 1.53x over 32; weights 1 / |e0|^2 1.55x against 1.59x with weight 1; rotations refitted on the refined
// frame (a local-global loop) 2% less per round, not done. The anchor weight, on horse-01 / cat-05 / the SMPL
// arm raised 150 degrees with the metric's lengths: 1e-2 1.55x / 1.62x / 1.82x, 1e-1 1.55x / 1.63x / 1.84x,
// 1 1.57x / 1.70x / 1.91x; in the emulation 1e-3 and 1e-4 let the large scale drift from the shell's
// (edge 1.01x and 1.06x ARAP-c's against 0.96x). In the filter, with the lengths linear in t, the weak
// pull wins instead (Benchmarks/FIDELITY.md, "Before: a weak pull"): 1e-4 against 1e-2, edge / area on
// the SMPL arm raised 150 degrees 0.88 / 0.85 of ARAP-c's against 1.25 / 1.31, on cat-05 0.73 / 1.06
// against 0.79 / 1.15, the bend unchanged; below 1e-4 nothing changes. With that pull the rotation fit
// wants a wider neighbourhood than the emulation found (the shell's frame is noisy at the node spacing):
// 96 points against 16, bend 1.45 / 1.30 / 1.61x ARAP-c's on horse-01 / cat-05 / arm-150 against 1.53 /
// 1.48 / 1.86x, edge and area still below ARAP-c's; 160 points turn edge and area up again. Capped by
// FineFitRadius, so that along a strip two or three points wide the fit does not span a long bend
// (TestHardCases' narrow strips: 0.029 of the diagonal off in edge length without the cap).
#include "Morph/FineLevel.h"

#include "Geometry/Neighborhoods.h"
#include "Numerics/Parallel.h"

#include <Eigen/Dense>
#include <Eigen/Geometry>

#include <algorithm>
#include <array>
#include <cmath>
#include <limits>
#include <map>
#include <numeric>
#include <tuple>

namespace pointmorph
{

namespace
{
constexpr double Pi = 3.14159265358979323846;

// The mean of three nearby rotations: their quaternions, signs aligned with the first, summed and
// normalised (exact to round-off for equal rotations, where the closed-form polar decomposition of their
// sum would lose 1e-9).
Eigen::Matrix3d meanRotation(const Eigen::Matrix3d& a, const Eigen::Matrix3d& b, const Eigen::Matrix3d& c)
{
  const Eigen::Quaterniond qa(a);
  Eigen::Vector4d sum = qa.coeffs();
  for (const Eigen::Matrix3d* m : { &b, &c })
  {
    const Eigen::Vector4d q = Eigen::Quaterniond(*m).coeffs();
    sum += q.dot(qa.coeffs()) < 0.0 ? Eigen::Vector4d(-q) : q;
  }
  return Eigen::Quaterniond(sum.normalized()).toRotationMatrix();
}

// The median of the per-point stiffness (1 where it is empty or not positive): edges and triangles weigh
// the material relative to it, so that the pull keeps its weight.
double typicalStiffness(const std::vector<double>& stiffness)
{
  if (stiffness.empty())
  {
    return 1.0;
  }
  std::vector<double> k = stiffness;
  const auto middle = k.begin() + std::ptrdiff_t(k.size() / 2);
  std::nth_element(k.begin(), middle, k.end());
  return *middle > 0.0 ? *middle : 1.0;
}
} // namespace

Eigen::Matrix3d nearestRotation(const Eigen::Matrix3d& M)
{
  // The right singular vectors from the eigenvectors of M^T M (Eigen's closed form for 3 x 3, some 5x
  // cheaper than a Jacobi SVD: the fits were 80% of a frame's fine level), the left ones from M v / sigma
  // for the two largest singular values, and the third of each as the cross product of the first two,
  // which gives det R = +1 without a sign test and needs no third singular value (a neighbourhood on a
  // plane has none). Where the second is lost in round-off (a collinear or empty neighbourhood) the
  // Jacobi SVD decides.
  Eigen::SelfAdjointEigenSolver<Eigen::Matrix3d> eig;
  eig.computeDirect(M.transpose() * M);
  const Eigen::Vector3d l = eig.eigenvalues(); // ascending
  if (l[2] > 0.0 && l[1] > 1e-12 * l[2])
  {
    const Eigen::Vector3d v2 = eig.eigenvectors().col(2), v1 = eig.eigenvectors().col(1);
    const Eigen::Vector3d u2 = (M * v2).normalized();
    Eigen::Vector3d u1 = M * v1;
    u1 = (u1 - u2.dot(u1) * u2).normalized();
    const Eigen::Vector3d w1 = (v1 - v2.dot(v1) * v2).normalized();
    Eigen::Matrix3d U, V;
    U << u2, u1, u2.cross(u1);
    V << v2, w1, v2.cross(w1);
    if (U.allFinite() && V.allFinite())
    {
      return U * V.transpose();
    }
  }
  return polarRotation(M);
}

Eigen::Matrix3d polarRotation(const Eigen::Matrix3d& M)
{
  const Eigen::JacobiSVD<Eigen::Matrix3d> svd(M, Eigen::ComputeFullU | Eigen::ComputeFullV);
  Eigen::Matrix3d U = svd.matrixU();
  if ((U * svd.matrixV().transpose()).determinant() < 0.0)
  {
    U.col(2) = -U.col(2);
  }
  return U * svd.matrixV().transpose();
}

void FineLevel::clear()
{
  *this = FineLevel();
}

Status FineLevel::build(const Points& source, const Points& target, const std::vector<double>& stiffness,
  const std::vector<std::uint32_t>& triangles)
{
  clear();
  const std::size_t n = source.size();
  if (n < 3 || target.size() != n || n > std::numeric_limits<std::uint32_t>::max())
  {
    return Status::invalid("the fine level needs at least 3 source points and as many target points");
  }
  if (!stiffness.empty() && stiffness.size() != n)
  {
    return Status::invalid("the fine level needs one stiffness per source point, or none");
  }
  if (triangles.size() % 3 != 0 ||
    std::any_of(triangles.begin(), triangles.end(), [n](std::uint32_t v) { return v >= n; }))
  {
    return Status::invalid(
      "the fine level's triangles must be 3 point ids each, every id below the number of source points");
  }
  Source = source;
  const int KR = int(std::min<std::size_t>(FineRotationNeighbours, n - 1));
  const int KE = std::min(FineEdgeNeighbours, KR);
  std::vector<std::size_t> nearest;
  std::vector<double> d2;
  nearestOthers(source, KR, nearest, d2);
  Neighbours.assign(nearest.begin(), nearest.end());
  const int core = std::min(FineFitCore, KR);
  FitCount.assign(n, std::uint8_t(KR));
  for (std::size_t i = 0; i < n; ++i)
  {
    const double limit = FineFitRadius * FineFitRadius * d2[i * std::size_t(KR) + std::size_t(core - 1)];
    int count = core;
    while (count < KR && d2[i * std::size_t(KR) + std::size_t(count)] <= limit)
    {
      ++count;
    }
    FitCount[i] = std::uint8_t(count);
  }
  keepNeighbours(target, d2, KR);
  std::vector<std::vector<std::uint32_t>> edgesOf(n);
  Twin.resize(n);
  parallelFor(n, 1024, [&](std::size_t b, std::size_t e) {
    for (std::size_t i = b; i < e; ++i)
    {
      Twin[i] = std::uint32_t(i);
      for (std::size_t m = 0; m < std::size_t(KR) && d2[i * std::size_t(KR) + m] == 0.0; ++m)
      {
        Twin[i] = std::min(Twin[i], Neighbours[i * std::size_t(KR) + m]);
      }
      for (int m = 0; m < KE; ++m)
      {
        const std::uint32_t j = Neighbours[i * std::size_t(KR) + std::size_t(m)];
        if ((source[j] - source[i]).squaredNorm() > 0.0) // a duplicate point has no edge direction
        {
          edgesOf[i].push_back(j);
        }
      }
    }
  });
  linkComponents(d2, KR, edgesOf);
  // Undirected edges i < j, each once.
  for (std::size_t i = 0; i < n; ++i)
  {
    for (const std::uint32_t j : edgesOf[i])
    {
      const bool mutual =
        std::find(edgesOf[j].begin(), edgesOf[j].end(), std::uint32_t(i)) != edgesOf[j].end();
      if (i < j || !mutual)
      {
        EdgeI.push_back(std::uint32_t(std::min<std::size_t>(i, j)));
        EdgeJ.push_back(std::uint32_t(std::max<std::size_t>(i, j)));
      }
    }
  }
  // R1 = L_i, the local turn; W(1) the wide one, to which the shell's wide fits are referred.
  std::vector<Eigen::Matrix3d> R1, W1;
  // Once per path: by the Jacobi SVD, which keeps a rigid motion to round-off where the closed form
  // loses 1e-9 on a neighbourhood with near-equal extents (and the kinematic turn carries it to t).
  FitCentre.assign(n, Eigen::Vector3d::Zero());
  for (std::size_t i = 0; i < n; ++i)
  {
    Eigen::Vector3d c = source[i];
    for (std::size_t k = 0; k < FitCount[i]; ++k)
    {
      c += source[Neighbours[i * std::size_t(KR) + k]];
    }
    FitCentre[i] = c / double(FitCount[i] + 1);
  }
  rotations(target, W1, FineRotationNeighbours, true);
  rotations(target, R1, FineFitCore, true);
  LocalTurn.resize(n);
  Turn.resize(n);
  for (std::size_t i = 0; i < n; ++i)
  {
    const Eigen::AngleAxisd local(Eigen::Matrix3d(W1[i].transpose() * R1[i])), turn(R1[i]);
    LocalTurn[i] = local.angle() * local.axis();
    Turn[i] = turn.angle() * turn.axis();
  }
  // Per point the stretch S of its neighbourhood (the symmetric part of the best linear map from the
  // source's edges to the target's taken back by R1, in the tangent plane, 1 along the normal) and the
  // eigen-decomposition of S^2, from which U(t) = sqrt((1 - t) I + t S^2) has U^T U = the linearly
  // interpolated metric.
  const std::size_t KRs = std::size_t(KR);
  StretchAxes.resize(n);
  StretchSquared.resize(n);
  std::vector<Eigen::Matrix3d> S(n);
  parallelFor(n, 256, [&](std::size_t b, std::size_t e) {
    for (std::size_t i = b; i < e; ++i)
    {
      Eigen::Matrix3d cov = Eigen::Matrix3d::Zero(), cross = Eigen::Matrix3d::Zero();
      for (std::size_t k = 0; k < FitCount[i]; ++k)
      {
        const std::size_t j = Neighbours[i * KRs + k];
        const Eigen::Vector3d e0 = source[j] - source[i], e1 = R1[i].transpose() * (target[j] - target[i]);
        cov += e0 * e0.transpose();
        cross += e1 * e0.transpose();
      }
      Eigen::SelfAdjointEigenSolver<Eigen::Matrix3d> pca;
      pca.computeDirect(cov);
      const Eigen::Vector3d n0 = pca.eigenvectors().col(0);
      const double scale = pca.eigenvalues()[2];
      Eigen::Matrix3d Si = Eigen::Matrix3d::Identity();
      if (scale > 0.0 && pca.eigenvalues()[1] > 1e-6 * scale)
      {
        const Eigen::Matrix3d P = Eigen::Matrix3d::Identity() - n0 * n0.transpose();
        const Eigen::Matrix3d A = cross * (cov + scale * n0 * n0.transpose()).inverse();
        Si = P * (0.5 * (A + A.transpose())) * P + n0 * n0.transpose();
      }
      if (!Si.allFinite())
      {
        Si.setIdentity();
      }
      S[i] = Si;
      Eigen::SelfAdjointEigenSolver<Eigen::Matrix3d> eig;
      eig.computeDirect(Si * Si);
      StretchAxes[i] = eig.eigenvectors();
      StretchSquared[i] = eig.eigenvalues().cwiseMax(0.0);
    }
  });
  const std::size_t m = EdgeI.size();
  Weight.resize(m);
  E0.resize(m);
  QI.resize(m);
  QJ.resize(m);
  Length0.resize(m);
  Length1.resize(m);
  for (std::size_t k = 0; k < m; ++k)
  {
    const std::size_t i = EdgeI[k], j = EdgeJ[k];
    const Eigen::Vector3d e0 = source[j] - source[i], e1 = target[j] - target[i];
    Length0[k] = e0.norm();
    Length1[k] = e1.norm();
    E0[k] = e0;
    // What the neighbourhood's stretch does not explain (its bending, mostly), blended linearly.
    QI[k] = R1[i].transpose() * e1 - S[i] * e0;
    QJ[k] = R1[j].transpose() * e1 - S[j] * e0;
    // 1 / (|e0| |e1|): the relative change of the edge, measured alike from both inputs. 1 / |e0|^2 weighs
    // the path by the source's lengths alone, and an edge that the pose stretches then counts for more
    // the nearer the frame is to the target (FineLevel.h: the measured difference).
    Weight[k] = Length1[k] > 0.0 ? 1.0 / (Length0[k] * Length1[k]) : 1.0 / e0.squaredNorm();
  }
  std::vector<double> sorted = Weight;
  double median = 1.0;
  if (!sorted.empty())
  {
    std::nth_element(sorted.begin(), sorted.begin() + std::ptrdiff_t(m / 2), sorted.end());
    median = sorted[m / 2];
  }
  // A near-duplicate pair's edge would outweigh everything around it by (spacing / distance)^2 and
  // leave the matrix ill-conditioned: held at FineWeightCap x the median (still tying the two points).
  for (double& w : Weight)
  {
    w = std::min(w, FineWeightCap * median);
  }
  if (!stiffness.empty())
  {
    // The material's stiffness on top (relative to its median, so that the pull keeps its weight).
    const double typical = typicalStiffness(stiffness);
    for (std::size_t e = 0; e < m; ++e)
    {
      Weight[e] *= 0.5 * (stiffness[EdgeI[e]] + stiffness[EdgeJ[e]]) / typical;
    }
  }
  Lambda = FineAnchorWeight * median;
  buildTriangles(target, triangles, stiffness, R1, std::accumulate(Weight.begin(), Weight.end(), 0.0));
  KinematicShare = TriangleTurn.empty() ? FineKinematicShare : FineKinematicShareWithTriangles;
  std::vector<Eigen::Triplet<double>> entries;
  entries.reserve(n + 3 * m + 3 * TriangleWeight.size());
  for (std::size_t k = 0; k < TriangleWeight.size(); ++k)
  {
    const std::size_t f = k / 3, corner = k % 3;
    const int a = int(TriangleCorner[3 * f + (corner + 1) % 3]),
              b = int(TriangleCorner[3 * f + (corner + 2) % 3]);
    entries.emplace_back(a, a, TriangleWeight[k]);
    entries.emplace_back(b, b, TriangleWeight[k]);
    entries.emplace_back(std::min(a, b), std::max(a, b), -TriangleWeight[k]);
  }
  for (std::size_t i = 0; i < n; ++i)
  {
    entries.emplace_back(int(i), int(i), Lambda);
  }
  for (std::size_t k = 0; k < m; ++k)
  {
    const int i = int(EdgeI[k]), j = int(EdgeJ[k]);
    entries.emplace_back(i, i, Weight[k]);
    entries.emplace_back(j, j, Weight[k]);
    entries.emplace_back(i, j, -Weight[k]);
  }
  if (Status s = Factor.factorize(n, entries); !s)
  {
    clear();
    return s;
  }
  return Status::success();
}

// The triangle term. Where the source's triangles are given, each triangle T adds the as-rigid-as-possible
// (Poisson) interpolation of its own shape, written on its three edges: the affine map A = Q P^-1 of its
// corners (P, Q: two edges and the normal over the square root of its length, in the source and the
// target, as ARAP-c builds it), its polar decomposition A = R_T S_T, and at t the edge targets
//   M_T(t) exp(t log(M_T(1)^T R_T)) ((1 - t) I + t S_T) e0,   M_T(t) = the mean of its corners' R_i(t),
// weighted by 1/2 the cotangent of the opposite corner (that is the triangle's area times its squared
// gradient misfit, exactly, for a target constant on the triangle). The point turns R_i are fitted over
// 16 neighbours, so at a fold they blend its two sides, and the point graph's edges carry the rest of the
// fold linearly; a triangle carries its own turn, relative to its corners' (a tenth of a radian to half a
// fold), and takes the branch and the shell's steering from them. Measured with Core's level alone on
// the shell's frames (Benchmarks/FIDELITY.md, "The triangle term"), bend against ARAP-c: horse-01
// 1.29 -> 0.99, cat-05 1.07 -> 0.95, cat-01 1.11 -> 1.01, the SMPL arm raised 150 degrees 1.15 -> 1.05
// with the point turns half way to the kinematic ones, 0.98 / 0.92 / 0.99 / 0.98 with them 0.7 of the way
// (FineKinematicShareWithTriangles: turnsAt says why), edge and area still below ARAP-c's. Tried and left:
// ARAP-c's own triangle turns exp(t log R_T) mixed in, unsteered (the arm 1.36-1.51: the shell's path turns
// the arm another way, and the two terms then disagree), steered by the corners' shell part but with their
// branch chosen by the nearest turn at t (horse-01 1.19: six near-half-turn triangles of a fold-over took the
// other branch), or with those left out (1.07-1.18); the steering halved or made 1.5x (the arm 1.34, 1.55); a
// share of 1 or 4 instead of 2 (within 0.03 either way). Triangles with no area in either input or a corner
// angle below about 0.006 degrees (|cot| above 1e4) are left out. Each triangle's cotangent form is positive
// semi-definite (cot a cot b + cot b cot c + cot c cot a = 1), so the matrix stays positive definite.
void FineLevel::buildTriangles(const Points& target, const std::vector<std::uint32_t>& triangles,
  const std::vector<double>& stiffness, const std::vector<Eigen::Matrix3d>& local, double graphTrace)
{
  const std::size_t count = triangles.size() / 3;
  if (count == 0 || !(graphTrace > 0.0))
  {
    return;
  }
  const double typical = typicalStiffness(stiffness);
  std::vector<std::uint8_t> keep(count, 0);
  std::vector<Eigen::Vector3d> turn(count);
  std::vector<Eigen::Matrix3d> stretch(count);
  std::vector<double> weight(3 * count);
  parallelFor(count, 512, [&](std::size_t b, std::size_t e) {
    for (std::size_t f = b; f < e; ++f)
    {
      const std::uint32_t* c = triangles.data() + 3 * f;
      if (c[0] == c[1] || c[1] == c[2] || c[2] == c[0])
      {
        continue;
      }
      const auto frameOf = [&](const Points& X, Eigen::Matrix3d& F) {
        const Eigen::Vector3d e1 = X[c[1]] - X[c[0]], e2 = X[c[2]] - X[c[0]], normal = e1.cross(e2);
        const double twice = normal.norm();
        F << e1, e2, normal / std::sqrt(twice);
        return twice > 0.0 && F.allFinite() ? twice : 0.0;
      };
      Eigen::Matrix3d P, Q;
      const double twice = frameOf(Source, P);
      if (!(twice > 0.0) || !(frameOf(target, Q) > 0.0))
      {
        continue;
      }
      const double k =
        stiffness.empty() ? 1.0 : (stiffness[c[0]] + stiffness[c[1]] + stiffness[c[2]]) / (3.0 * typical);
      bool usable = true;
      for (std::size_t corner = 0; corner < 3 && usable; ++corner)
      {
        const Eigen::Vector3d p = Source[c[corner]], u = Source[c[(corner + 1) % 3]] - p,
                              v = Source[c[(corner + 2) % 3]] - p;
        const double cot = u.dot(v) / twice;
        usable = std::isfinite(cot) && std::abs(cot) <= 1e4;
        weight[3 * f + corner] = 0.5 * cot * k; // of the edge from corner + 1 to corner + 2
      }
      const Eigen::Matrix3d A = Q * P.inverse();
      if (!usable || !A.allFinite())
      {
        continue;
      }
      const Eigen::Matrix3d R = polarRotation(A);
      stretch[f] = R.transpose() * A;
      const Eigen::AngleAxisd own(
        Eigen::Matrix3d(meanRotation(local[c[0]], local[c[1]], local[c[2]]).transpose() * R));
      turn[f] = own.angle() * own.axis();
      keep[f] = turn[f].allFinite() && stretch[f].allFinite() ? 1 : 0;
    }
  });
  double trace = 0.0;
  for (std::size_t f = 0; f < count; ++f)
  {
    if (keep[f])
    {
      trace +=
        weight[3 * f] + weight[3 * f + 1] + weight[3 * f + 2]; // > 0: the cotangents sum to sum l^2 / 4 area
    }
  }
  if (!(trace > 0.0))
  {
    return;
  }
  const double scale = FineTriangleWeight * graphTrace / trace;
  for (std::size_t f = 0; f < count; ++f)
  {
    if (!keep[f])
    {
      continue;
    }
    TriangleCorner.insert(TriangleCorner.end(), triangles.begin() + std::ptrdiff_t(3 * f),
      triangles.begin() + std::ptrdiff_t(3 * f + 3));
    TriangleTurn.push_back(turn[f]);
    const Eigen::Matrix3d& S = stretch[f]; // symmetric: its upper triangle
    TriangleStretch.push_back({ S(0, 0), S(0, 1), S(0, 2), S(1, 1), S(1, 2), S(2, 2) });
    for (std::size_t k = 0; k < 3; ++k)
    {
      TriangleWeight.push_back(scale * weight[3 * f + k]);
    }
  }
}

void FineLevel::addTriangleTargets(
  double t, const std::vector<Eigen::Matrix3d>& R, std::vector<Eigen::Vector3d>& rhs) const
{
  const std::size_t count = TriangleTurn.size();
  std::vector<Eigen::Vector3d> d(3 * count);
  parallelFor(count, 2048, [&](std::size_t b, std::size_t e) {
    for (std::size_t f = b; f < e; ++f)
    {
      const std::uint32_t* c = TriangleCorner.data() + 3 * f;
      Eigen::Matrix3d turn = meanRotation(R[c[0]], R[c[1]], R[c[2]]);
      const double angle = TriangleTurn[f].norm();
      if (angle > 0.0)
      {
        turn = turn * Eigen::AngleAxisd(t * angle, TriangleTurn[f] / angle).toRotationMatrix();
      }
      const std::array<double, 6>& s = TriangleStretch[f];
      Eigen::Matrix3d S;
      S << s[0], s[1], s[2], s[1], s[3], s[4], s[2], s[4], s[5];
      const Eigen::Matrix3d A = turn * ((1.0 - t) * Eigen::Matrix3d::Identity() + t * S);
      for (std::size_t k = 0; k < 3; ++k)
      {
        const Eigen::Vector3d e0 = Source[c[(k + 2) % 3]] - Source[c[(k + 1) % 3]];
        d[3 * f + k] = TriangleWeight[3 * f + k] * (A * e0);
      }
    }
  });
  for (std::size_t k = 0; k < d.size(); ++k)
  {
    const std::size_t f = k / 3, corner = k % 3;
    rhs[TriangleCorner[3 * f + (corner + 1) % 3]] -= d[k];
    rhs[TriangleCorner[3 * f + (corner + 2) % 3]] += d[k];
  }
}

// Reorder each point's neighbours: those that are neighbours in the target as well first (a distance
// within FineKeepRatio of the source's), then the rest beyond the fit, then the dropped ones, which
// leave the fit and the edges. On the poses (ratios to ARAP-c, edge / edge' / bend / area,
// Benchmarks/FIDELITY.md): cat-05 0.69 / 0.74 / 1.31 / 0.96 -> 0.61 / 0.64 / 1.24 / 0.95 and horse-01
// 0.66 / 0.71 / 1.46 / 0.97 -> 0.63 / 0.66 / 1.43 / 0.99 with the shell's rotations alone; a ratio of
// 1.5 bent less still but raised the arm's area to 1.13, and a test against the neighbourhood's median
// ratio (a stretch relative to the local one) gained nothing: it is the pairs that separate or close
// that do harm, whatever the stretch around them. A point that would lose more than FineKeepShare of
// its fit (a region stretched or squeezed by more than the ratio as a whole) keeps them all.
void FineLevel::keepNeighbours(const Points& target, std::vector<double>& d2, int KR)
{
  const std::size_t n = Source.size(), K = std::size_t(KR);
  parallelFor(n, 512, [&](std::size_t b, std::size_t e) {
    std::vector<std::pair<std::uint32_t, double>> keep, drop;
    for (std::size_t i = b; i < e; ++i)
    {
      keep.clear();
      drop.clear();
      const std::size_t base = i * K;
      for (std::size_t k = 0; k < K; ++k)
      {
        const std::uint32_t j = Neighbours[base + k];
        const double l0 = std::sqrt(d2[base + k]), l1 = (target[j] - target[i]).norm();
        const bool near = l1 <= FineKeepRatio * l0 && l0 <= FineKeepRatio * l1; // true for a twin too
        (near || k >= FitCount[i] ? keep : drop).emplace_back(j, d2[base + k]);
      }
      const double kept = double(FitCount[i]) - double(drop.size());
      if (drop.empty() || kept < std::max(double(FineFitCore) / 2.0, FineKeepShare * FitCount[i]))
      {
        continue;
      }
      FitCount[i] = std::uint8_t(kept);
      keep.insert(keep.end(), drop.begin(), drop.end());
      for (std::size_t k = 0; k < K; ++k)
      {
        Neighbours[base + k] = keep[k].first;
        d2[base + k] = keep[k].second;
      }
    }
  });
}

// A cluster of points denser than its surroundings (an eye, a nostril, a small separate part) can have
// all its nearest neighbours inside: a component of the edge graph that only the weak pull places, and
// whose rim tears wherever the edges turn the surface away from the shell's frame (horse_ref has one of
// 366 points: with the as-rigid-as-possible rotations alone it folded there, 0.2% of the edges holding
// 72% of the excess bend). Each such component is tied to the rest by its FineEdgeNeighbours shortest
// links to points outside it (from the fit neighbourhoods), until the graph is connected or no
// neighbourhood reaches out of a component.
void FineLevel::linkComponents(
  const std::vector<double>& d2, int KR, std::vector<std::vector<std::uint32_t>>& edgesOf) const
{
  const std::size_t n = edgesOf.size(), K = std::size_t(KR);
  std::vector<std::uint32_t> parent(n);
  std::iota(parent.begin(), parent.end(), std::uint32_t(0));
  const auto find = [&](std::uint32_t a) {
    while (parent[a] != a)
    {
      a = parent[a] = parent[parent[a]];
    }
    return a;
  };
  const auto unite = [&](std::uint32_t a, std::uint32_t b) {
    a = find(a);
    b = find(b);
    if (a != b)
    {
      parent[std::max(a, b)] = std::min(a, b);
    }
  };
  for (std::size_t i = 0; i < n; ++i)
  {
    for (const std::uint32_t j : edgesOf[i])
    {
      unite(std::uint32_t(i), j);
    }
  }
  using Link = std::tuple<double, std::uint32_t, std::uint32_t>; // squared distance, i, j
  for (;;)
  {
    std::size_t components = 0;
    for (std::size_t i = 0; i < n; ++i)
    {
      components += find(std::uint32_t(i)) == i ? 1 : 0;
    }
    if (components <= 1)
    {
      return; // connected (the common case: no neighbourhood scanned)
    }
    // Per component (by its root), every point's nearest neighbour outside it.
    std::map<std::uint32_t, std::vector<Link>> out;
    for (std::size_t i = 0; i < n; ++i)
    {
      const std::uint32_t root = find(std::uint32_t(i));
      for (std::size_t k = 0; k < K; ++k)
      {
        const std::uint32_t j = Neighbours[i * K + k];
        if (find(j) != root)
        {
          out[root].emplace_back(d2[i * K + k], std::uint32_t(i), j);
          break;
        }
      }
    }
    if (out.empty())
    {
      return; // no neighbourhood reaches out of any component
    }
    std::vector<Link> chosen;
    for (auto& [root, links] : out)
    {
      std::sort(links.begin(), links.end());
      links.resize(std::min<std::size_t>(links.size(), FineEdgeNeighbours));
      chosen.insert(chosen.end(), links.begin(), links.end());
    }
    for (const auto& [dd, i, j] : chosen)
    {
      edgesOf[i].push_back(j);
      unite(i, j);
    }
  }
}

void FineLevel::rotations(const Points& y, std::vector<Eigen::Matrix3d>& R, int most, bool precise) const
{
  const std::size_t n = Source.size(), KR = n ? Neighbours.size() / n : 0;
  R.resize(n);
  parallelFor(n, 512, [&](std::size_t b, std::size_t e) {
    for (std::size_t i = b; i < e; ++i)
    {
      // Kabsch about the neighbourhood's centroid, the point itself included (about the point alone,
      // its own offset from the surface tilted the fit: bend 1.55x / 1.57x ARAP-c's on horse-01 /
      // cat-05 against 1.53x / 1.48x about the centroid).
      // The source side's centroid is the same for every frame (kept, for the frames' fits); the offsets
      // s_k - cs sum to zero, so y's own centroid drops out: sum (y_k - y_i)(s_k - cs)^T is the same
      // cross-covariance in one pass over the neighbours instead of two (the fits were a sixth of the
      // strip's whole automatic-model run).
      const std::size_t count = std::min<std::size_t>(FitCount[i], std::size_t(most));
      const std::uint32_t* nb = Neighbours.data() + i * KR;
      Eigen::Vector3d cs = Source[i];
      if (count == FitCount[i] && !FitCentre.empty())
      {
        cs = FitCentre[i];
      }
      else
      {
        for (std::size_t k = 0; k < count; ++k)
        {
          cs += Source[nb[k]];
        }
        cs /= double(count + 1);
      }
      Eigen::Matrix3d M = Eigen::Matrix3d::Zero(); // point i's own term, (y_i - y_i)(s_i - cs)^T, is zero
      for (std::size_t k = 0; k < count; ++k)
      {
        const std::size_t j = nb[k];
        M.noalias() += (y[j] - y[i]) * (Source[j] - cs).transpose();
      }
      R[i] = precise ? polarRotation(M) : nearestRotation(M);
    }
  });
}

// R_i(t) from the shell's wide fits W_i(t): the shell's local turn W_i(t) exp(t log(W_i(1)^T L_i)) and the
// as-rigid-as-possible turn exp(t (theta + 2 pi k) a) of L_i = exp(theta a), with the k whose turn is
// nearest the shell's, and a point between them (FineKinematicShare). Measured on the poses (ratios
// to ARAP-c, edge / edge' / bend / area, with FineKeepRatio and the components linked;
// Benchmarks/FIDELITY.md):
//   the shell's wide turn W_i(t) alone          horse-01 0.63 / 0.66 / 1.43 / 0.99, cat-05 0.61 / 0.64 /
//                                               1.24 / 0.95, arm-150 0.83 / 0.60 / 1.58 / 1.00;
//   as rigid as possible alone                  horse-01 0.75 / 0.77 / 1.37 / 1.00, cat-05 0.71 / 0.72 /
//                                               1.13 / 0.98, arm-150 1.14 / 1.05 / 1.39 / 1.23;
//   their mean, wide fits                       horse-01 0.60 / 0.67 / 1.35 / 0.93, cat-05 0.58 / 0.63 /
//                                               1.11 / 0.90, arm-150 0.77 / 0.73 / 1.32 / 0.91;
//   their mean, local fits L (the default)      horse-01 0.62 / 0.69 / 1.30 / 0.96, cat-05 0.68 / 0.69 /
//                                               1.09 / 0.98, arm-150 0.79 / 0.76 / 1.27 / 0.94.
// The shell's turn keeps lengths and areas (its frame is a surface), the kinematic one follows each
// point's own turn where the shell's frame lags at a joint. Weights 0.3 / 0.7 instead of the mean: bend
// geometric means 1.27 / 1.23 against 1.19 over the four poses, edge 0.64 / 0.72 against 0.69. With the
// triangle term the balance moves: the triangles keep the lengths and areas that the shell's turn held,
// and 0.7 of the way to the kinematic turn (FineKinematicShareWithTriangles) bends horse-01 / cat-05 /
// cat-01 / arm-150 0.98 / 0.92 / 0.99 / 0.98x ARAP-c's on the level alone against 0.99 / 0.95 / 1.01 /
// 1.05 half way (0.6: 0.98 / 0.93 / 1.00 / 1.01; 0.8: 0.98 / 0.92 / 0.99 / 0.97, edge and area higher,
// cat-05's area 0.96); for a point cloud 0.7 bent 1.29 / 1.06 / 1.10 / 1.14 against 1.29 / 1.07 / 1.11 /
// 1.15, with 5-10% more edge and area distortion, so it keeps half way.
// Refitting the turns on the refined frame (a local-global loop) gained 1% in bend and lost 8% in edge.
// The kinematic turn is the placed frame's, taken back by the placement's turn (`unplace`): taken in the
// unplaced frame instead, a shell path that drifts about another axis tilted it (the bar of density
// 1 : 10 drifts 2.6 degrees about its long axis: its half bend 1.1e-3 of the diagonal from the arc against
// 3.1e-5), and taken with the target's global turn it bent horse-01 1.65x ARAP-c's against 1.37x.
void FineLevel::turnsAt(double t, const Eigen::Matrix3d& unplace, std::vector<Eigen::Matrix3d>& W) const
{
  parallelFor(W.size(), 1024, [&](std::size_t b, std::size_t e) {
    for (std::size_t i = b; i < e; ++i)
    {
      const double local = LocalTurn[i].norm();
      if (local > 0.0)
      {
        W[i] = W[i] * Eigen::AngleAxisd(t * local, LocalTurn[i] / local).toRotationMatrix();
      }
      Eigen::Matrix3d best = unplace;
      const double theta = Turn[i].norm();
      if (theta > 0.0)
      {
        const Eigen::Vector3d axis = Turn[i] / theta;
        // The branch by the angle between the turns (a trace would not tell them apart near t = 0, where
        // they differ by t 2 pi), in the order of the whole turn |theta + 2 pi k| (theta is in [0, pi]:
        // the turn, one turn back, one turn on), a longer one only where it is nearer by BranchMargin.
        // Branches k turns apart meet at t = m / k, and there a branch chosen at each t on its own
        // alternates from one t to the next: with two turns back and on among the candidates, the strip's
        // tip (a turn of about pi) took t (theta - 4 pi) at t = 0.498 and 0.502, 0.03 rad from t theta,
        // and those frames were 2.0e-3 of the diagonal from the exact arcs against 2.0e-4 at t = 0.5
        // (TestFineLevel). One turn back and one on meet at t = 1/2 as well: the margin keeps the shorter.
        constexpr double BranchMargin = 0.025; // of the half angle (radians): a turn 0.05 rad nearer
        double nearest = std::numeric_limits<double>::infinity();
        for (const int k : { 0, -1, 1 })
        {
          const Eigen::Matrix3d turn =
            unplace * Eigen::AngleAxisd(t * (theta + 2.0 * Pi * k), axis).toRotationMatrix();
          const Eigen::Quaterniond q(Eigen::Matrix3d(turn.transpose() * W[i]));
          const double angle = std::atan2(q.vec().norm(), std::abs(q.w()));
          if (angle < nearest - (k == 0 ? 0.0 : BranchMargin))
          {
            nearest = angle;
            best = turn;
          }
        }
      }
      // On the geodesic between them (exact for equal turns, where a projection of their weighted sum
      // would lose 1e-9 in the polar decomposition of a multiple of a rotation).
      const Eigen::AngleAxisd between(Eigen::Matrix3d(W[i].transpose() * best));
      W[i] = W[i] * Eigen::AngleAxisd(KinematicShare * between.angle(), between.axis()).toRotationMatrix();
    }
  });
}

void FineLevel::refine(double t, Points& y, const Eigen::Matrix3d& placed) const
{
  const std::size_t n = Source.size();
  if (!ready() || y.size() != n)
  {
    return;
  }
  std::vector<Eigen::Matrix3d> R;
  rotations(y, R);
  turnsAt(t, placed.transpose(), R);

  // The edge at t in the source's orientation: U(t) e0 (the interpolated metric's) plus t times the
  // rest, so that q(1) = R1^T e1 exactly; turned by the rotations of both ends, and given the length
  // (1 - t) l0 + t l1. The length is set, not left to the sum: the two ends' rotations differ by the
  // surface's bend over the edge, and their plain mean is a chord (a bar bent isometrically came out
  // 6.6e-4 short at t = 0.5, 2.8e-4 with the length set). Why lengths linear in t, and not the metric's
  // sqrt((1 - t) l0^2 + t l1^2): FineLevel.h.
  std::vector<Eigen::Matrix3d> RU(n); // R_i U_i(t)
  parallelFor(n, 2048, [&](std::size_t b, std::size_t e) {
    for (std::size_t i = b; i < e; ++i)
    {
      const Eigen::Vector3d root = ((1.0 - t) + t * StretchSquared[i].array()).sqrt().matrix();
      RU[i] = R[i] * (StretchAxes[i] * root.asDiagonal() * StretchAxes[i].transpose());
    }
  });
  const std::size_t m = EdgeI.size();
  std::vector<Eigen::Vector3d> d(m);
  parallelFor(m, 8192, [&](std::size_t b, std::size_t e) {
    for (std::size_t k = b; k < e; ++k)
    {
      const std::size_t i = EdgeI[k], j = EdgeJ[k];
      const double l = (1.0 - t) * Length0[k] + t * Length1[k];
      const Eigen::Vector3d sum = RU[i] * E0[k] + RU[j] * E0[k] + R[i] * (t * QI[k]) + R[j] * (t * QJ[k]);
      const double norm = sum.norm();
      d[k] = Weight[k] * (norm > 1e-12 * l ? Eigen::Vector3d(sum * (l / norm)) : Eigen::Vector3d(0.5 * sum));
    }
  });
  std::vector<Eigen::Vector3d> rhs(n);
  for (std::size_t i = 0; i < n; ++i)
  {
    rhs[i] = Lambda * y[i];
  }
  for (std::size_t k = 0; k < m; ++k)
  {
    rhs[EdgeI[k]] -= d[k];
    rhs[EdgeJ[k]] += d[k];
  }
  addTriangleTargets(t, R, rhs);
  Eigen::MatrixXd B(Eigen::Index(n), 3);
  for (std::size_t i = 0; i < n; ++i)
  {
    B.row(Eigen::Index(i)) = rhs[i].transpose();
  }
  Eigen::MatrixXd X;
  Factor.solve(B, X);
  for (std::size_t i = 0; i < n; ++i)
  {
    y[i] = X.row(Eigen::Index(Twin[i])).transpose(); // a duplicate moves with its first
  }
}

} // namespace pointmorph
