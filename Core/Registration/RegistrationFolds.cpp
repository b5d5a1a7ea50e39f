// PointMorph Core, registration stage 3: folds of the output smoothed out on the target surface.
//
// Where the source must grow into a thin part of a different shape (a sphere into the bunny's ears) the
// non-rigid stage can leave the output folded over itself: three layers, the middle one facing against
// the target. A stiffer shell there does not unfold it (sphere -> bunny: bending 100x on the folded
// surfels for three more soft stages, normals agreeing at 97.3% against 98.1%; the stages alone 98.0%),
// since its rest shape is the sphere, not the flat sheet the fold should become. What does is local
// smoothing on the target:
//   - found: the points whose oriented normal (the non-rigid stage's) faces against the normals of all
//     of their 8 nearest target points;
//   - moved: those and two rings of the source's neighbours (its 8 nearest points) around them, each to
//     the mean of its neighbours' positions and then onto the tangent plane of the target point nearest
//     that; 10 Jacobi sweeps (untangleIterations) a round;
//   - kept: a round only if it leaves fewer points facing against (by the normal of the least-squares
//     map from the source's neighbourhood, the only normal the moved points have) and uncovers at most
//     1.5% of the target (smoothing pulls a thin tip in); else it is undone and the removal stops. Up
//     to 4 rounds, each looking for folds within 4 rings of the first ones.
// Points outside the moved set do not move, so a registration without folds is unchanged (human_man ->
// human_woman: 8 points facing against, the first round does not lower the count, nothing is kept).
#include "Registration/RegistrationImpl.h"

#include "Numerics/Parallel.h"

#include <Eigen/Dense>

#include <algorithm>

namespace pointmorph
{

namespace
{
constexpr int FoldNeighbours = 8;          // the source's nearest points that a point is smoothed over
constexpr int FoldRings = 2;               // rings of neighbours around a folded point that move with it
constexpr int FoldTargetNeighbours = 8;    // target points a folded point faces against, all of them
constexpr int FoldRounds = 4;              // rounds of finding the folds and smoothing them
constexpr int FoldReach = 4;               // rings around the first folds within which later rounds look
constexpr double FoldCoverageLoss = 0.015; // share of the target a round may uncover
} // namespace

namespace
{
// Unit normal of the output at point i from its neighbours' offsets: the least-squares linear map from
// the source's tangent plane (the rest neighbourhood's PCA frame) to the output, applied to its two axes.
Eigen::Vector3d fanNormal(const Points& rest, const Points& out, const std::size_t* nb, std::size_t i)
{
  Eigen::Matrix3d C = Eigen::Matrix3d::Zero();
  for (int k = 0; k < FoldNeighbours; ++k)
  {
    const Eigen::Vector3d d = rest[nb[k]] - rest[i];
    C += d * d.transpose();
  }
  const Eigen::SelfAdjointEigenSolver<Eigen::Matrix3d> eig(C);
  const Eigen::Vector3d t1 = eig.eigenvectors().col(2), t2 = eig.eigenvectors().col(1);
  Eigen::Matrix2d G = Eigen::Matrix2d::Zero();
  Eigen::Matrix<double, 2, 3> R = Eigen::Matrix<double, 2, 3>::Zero();
  for (int k = 0; k < FoldNeighbours; ++k)
  {
    const Eigen::Vector3d d = rest[nb[k]] - rest[i];
    const Eigen::Vector2d uv(d.dot(t1), d.dot(t2));
    G += uv * uv.transpose();
    R += uv * (out[nb[k]] - out[i]).transpose();
  }
  if (std::abs(G.determinant()) <= 1e-300)
  {
    return Eigen::Vector3d::Zero();
  }
  const Eigen::Matrix<double, 2, 3> B = G.inverse() * R; // rows: the images of t1 and t2
  const Eigen::Vector3d nrm = Eigen::Vector3d(B.row(0)).cross(Eigen::Vector3d(B.row(1)));
  const double len = nrm.norm();
  return len > 0.0 ? Eigen::Vector3d(nrm / len) : Eigen::Vector3d::Zero();
}

// Target points within radius of an output point.
std::size_t coveredCount(const Points& out, const TargetSurface& target, double radius)
{
  const PointIndex index(out);
  std::vector<char> covered(target.points.size(), 0);
  parallelFor(target.points.size(), 256, [&](std::size_t begin, std::size_t end) {
    std::vector<std::size_t> idx;
    std::vector<double> d2;
    for (std::size_t j = begin; j < end; ++j)
    {
      index.nearest(target.points[j], 1, idx, d2);
      covered[j] = d2[0] <= radius * radius ? 1 : 0;
    }
  });
  std::size_t count = 0;
  for (char c : covered)
  {
    count += c ? 1 : 0;
  }
  return count;
}
} // namespace

Status untangleFolds(const Points& rest, const Points& outNormals, const TargetSurface& target,
  const RegistrationOptions& options, Points& out, std::size_t& folded, const ProgressCallback& progress)
{
  const int iterations = options.untangleIterations;
  folded = 0;
  const std::size_t n = rest.size();
  if (!target.oriented || iterations <= 0 || outNormals.size() != n || n < std::size_t(FoldNeighbours + 1))
  {
    // Without oriented normals on both sides a fold cannot be told.
    return report(progress, 1.0, "folds") ? Status::success() : Status::cancelled();
  }
  // The source's neighbourhoods (the output's connectivity is the source's).
  std::vector<std::size_t> neighbours;
  {
    std::vector<double> d2;
    nearestOthers(rest, int(FoldNeighbours), neighbours, d2);
  }
  // The fan normals' orientation: that of the non-rigid stage's normals on the output as it came.
  std::vector<double> orientation(n, 0.0);
  for (std::size_t i = 0; i < n; ++i)
  {
    const double c = fanNormal(rest, out, &neighbours[i * FoldNeighbours], i).dot(outNormals[i]);
    orientation[i] = c > 0.0 ? 1.0 : (c < 0.0 ? -1.0 : 0.0);
  }
  // Marks the points within ringCount rings of neighbours of a marked one.
  auto grow = [&](std::vector<char>& marks, int ringCount) {
    for (int ring = 0; ring < ringCount; ++ring)
    {
      std::vector<char> grown = marks;
      for (std::size_t i = 0; i < n; ++i)
      {
        for (int k = 0; k < FoldNeighbours && !grown[i]; ++k)
        {
          grown[i] = marks[neighbours[i * FoldNeighbours + std::size_t(k)]];
        }
      }
      marks.swap(grown);
    }
  };
  std::vector<char> allowed(n, 1);
  // The points facing against every one of their nearest target points: the target has one layer there,
  // the output three. (Against only the nearest would also take a finger whose nearest sample lies on
  // the next finger: human_man -> human_woman, 508 points against 8.)
  auto facingAgainst = [&](std::vector<char>& marks, bool fan) {
    marks.assign(n, 0);
    parallelFor(n, 256, [&](std::size_t begin, std::size_t end) {
      std::vector<std::size_t> idx;
      std::vector<double> d2;
      for (std::size_t i = begin; i < end; ++i)
      {
        if (fan && !allowed[i])
        {
          continue;
        }
        const Eigen::Vector3d nrm = fan
          ? Eigen::Vector3d(orientation[i] * fanNormal(rest, out, &neighbours[i * FoldNeighbours], i))
          : outNormals[i];
        if (nrm.squaredNorm() == 0.0)
        {
          continue;
        }
        target.index->nearest(out[i], FoldTargetNeighbours, idx, d2);
        bool against = true;
        for (std::size_t j : idx)
        {
          against = against && nrm.dot(target.normals[j]) < 0.0;
        }
        marks[i] = against ? 1 : 0;
      }
    });
    return std::size_t(std::count(marks.begin(), marks.end(), char(1)));
  };
  // The first folds by the non-rigid stage's own normals (the fan normals, from 8 neighbours, are
  // rougher: on the human pair they find 67 points against 8); from there on by the fan normals, within
  // a few rings of the first folds.
  std::vector<char> moves, fanMarks;
  folded = facingAgainst(moves, false);
  allowed = moves;
  grow(allowed, FoldReach);
  std::size_t found = folded > 0 ? facingAgainst(fanMarks, true) : 0;
  const double radius = options.coverageRadius * target.diagonal;
  const std::size_t covered0 = coveredCount(out, target, radius);
  Points next, before;
  for (int round = 0; round < FoldRounds && folded > 0; ++round)
  {
    before = out;
    grow(moves, FoldRings);
    std::vector<std::size_t> moving;
    for (std::size_t i = 0; i < n; ++i)
    {
      if (moves[i] && allowed[i])
      {
        moving.push_back(i);
      }
    }
    next.resize(moving.size());
    for (int it = 0; it < iterations; ++it)
    {
      if (!report(progress, double(round * iterations + it) / double(FoldRounds * iterations), "folds"))
      {
        return Status::cancelled();
      }
      parallelFor(moving.size(), 256, [&](std::size_t begin, std::size_t end) {
        for (std::size_t m = begin; m < end; ++m)
        {
          const std::size_t i = moving[m];
          Eigen::Vector3d mean = Eigen::Vector3d::Zero();
          for (int k = 0; k < FoldNeighbours; ++k)
          {
            mean += out[neighbours[i * FoldNeighbours + std::size_t(k)]];
          }
          mean /= double(FoldNeighbours);
          double d2;
          const std::size_t j = target.nearest(mean, d2);
          const Eigen::Vector3d& nt = target.normals[j];
          next[m] = mean - nt * nt.dot(mean - target.points[j]);
        }
      });
      for (std::size_t m = 0; m < moving.size(); ++m)
      {
        out[moving[m]] = next[m];
      }
    }
    // A round is kept if it leaves fewer points facing against and does not uncover the target (smoothing
    // pulls a thin tip in); otherwise it is undone and the removal stops.
    const std::size_t after = facingAgainst(fanMarks, true);
    if (after >= found ||
      double(coveredCount(out, target, radius)) <
        double(covered0) - FoldCoverageLoss * double(target.points.size()))
    {
      out.swap(before);
      break;
    }
    found = after;
    moves = fanMarks;
  }
  return report(progress, 1.0, "folds") ? Status::success() : Status::cancelled();
}

} // namespace pointmorph
