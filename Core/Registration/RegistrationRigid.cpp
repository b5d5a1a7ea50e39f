// PointMorph Core, registration stage 1: the rigid start. It must survive any rotation of the target,
// so no candidate depends on the target's pose: the principal axes of both sets (area-weighted second
// moments, so that a denser sampling somewhere does not tilt them) give 4 proper orientations from the
// sign flips, and 24 where eigenvalues are close enough that their order is not reliable; the scale is
// the ratio of the moments. Each candidate is refined by a few point-to-plane ICP iterations (rotation,
// translation and scale), and the one with the lowest symmetric trimmed residual wins (one-sided ICP
// residuals prefer a candidate that sits inside a part of the target).
#include "Registration/RegistrationImpl.h"

#include "Numerics/Parallel.h"

#include <Eigen/Dense>
#include <Eigen/Geometry>

#include <algorithm>
#include <array>
#include <numeric>
#include <cmath>
#include <limits>

namespace pointmorph
{

namespace
{
constexpr std::size_t RigidSamples = 1500;
// Principal axes whose moments differ by less than this ratio may come out in either order.
constexpr double CloseEigenvalues = 0.75;
// Fraction of the distances the trimmed residual keeps (the rest is outliers, partial overlap).
constexpr double TrimFraction = 0.9;

Points subsample(const Points& p, std::size_t count)
{
  if (p.size() <= count)
  {
    return p;
  }
  Points out;
  out.reserve(count);
  for (std::size_t i = 0; i < count; ++i)
  {
    out.push_back(p[i * p.size() / count]);
  }
  return out;
}

/// Area-weighted centroid and covariance (weights pi r^2 from the 8th neighbour's radius); returns the
/// sum of the weights, proportional to the surface's area whatever its sampling.
double moments(const Points& p, Eigen::Vector3d& centroid, Eigen::Matrix3d& covariance)
{
  const PointIndex index(p);
  std::vector<double> w(p.size());
  parallelFor(p.size(), 256, [&](std::size_t begin, std::size_t end) {
    std::vector<std::size_t> idx;
    std::vector<double> d2;
    for (std::size_t i = begin; i < end; ++i)
    {
      index.nearest(p[i], 8, idx, d2);
      w[i] = std::max(d2.back(), 1e-300);
    }
  });
  double total = 0.0;
  centroid.setZero();
  for (std::size_t i = 0; i < p.size(); ++i)
  {
    centroid += w[i] * p[i];
    total += w[i];
  }
  centroid /= total;
  covariance.setZero();
  for (std::size_t i = 0; i < p.size(); ++i)
  {
    covariance += w[i] * (p[i] - centroid) * (p[i] - centroid).transpose();
  }
  covariance /= total;
  return total;
}
} // namespace

double sampledArea(const Points& points)
{
  Eigen::Vector3d c;
  Eigen::Matrix3d C;
  return moments(points, c, C);
}

namespace
{

double trimmedMean(std::vector<double> d)
{
  if (d.empty())
  {
    return std::numeric_limits<double>::infinity();
  }
  const std::size_t keep = std::max<std::size_t>(1, std::size_t(TrimFraction * double(d.size())));
  std::nth_element(d.begin(), d.begin() + std::ptrdiff_t(keep - 1), d.end());
  double s = 0.0;
  for (std::size_t i = 0; i < keep; ++i)
  {
    s += d[i];
  }
  return s / double(keep);
}

/// Symmetric trimmed residual of the placed samples against the target (over the target diagonal).
double symmetricResidual(const Points& placed, const TargetSurface& target, const Points& targetSamples)
{
  std::vector<double> forward(placed.size()), backward(targetSamples.size());
  for (std::size_t i = 0; i < placed.size(); ++i)
  {
    double d2;
    const std::size_t j = target.nearest(placed[i], d2);
    forward[i] = target.distance(placed[i], j);
  }
  const PointIndex index(placed);
  std::vector<std::size_t> idx;
  std::vector<double> d2;
  for (std::size_t i = 0; i < targetSamples.size(); ++i)
  {
    index.nearest(targetSamples[i], 1, idx, d2);
    backward[i] = d2.empty() ? std::numeric_limits<double>::infinity() : std::sqrt(d2[0]); // none: NaN placed
  }
  return 0.5 * (trimmedMean(forward) + trimmedMean(backward)) / target.diagonal;
}

/// Point-to-plane ICP on a similarity (rotation, translation, scale), robust rejection by distance.
void refine(Similarity& s, const Points& samples, const TargetSurface& target, int iterations,
  double pointToPoint, bool freeScale)
{
  Points placed(samples.size());
  std::vector<std::size_t> match(samples.size());
  std::vector<double> dist(samples.size());
  for (int it = 0; it < iterations; ++it)
  {
    for (std::size_t i = 0; i < samples.size(); ++i)
    {
      placed[i] = s.apply(samples[i]);
      double d2;
      match[i] = target.nearest(placed[i], d2);
      dist[i] = std::sqrt(d2);
    }
    std::vector<double> sorted = dist;
    std::nth_element(sorted.begin(), sorted.begin() + std::ptrdiff_t(sorted.size() / 2), sorted.end());
    const double limit = std::max(3.0 * sorted[sorted.size() / 2], 1e-3 * target.diagonal);
    Eigen::Vector3d c = Eigen::Vector3d::Zero();
    for (const auto& p : placed)
    {
      c += p;
    }
    c /= double(placed.size());
    // Unknowns: rotation w (small angle), translation tau, relative scale sigma:
    // q' = q + w x (q - c) + tau + sigma (q - c).
    Eigen::Matrix<double, 7, 7> A = Eigen::Matrix<double, 7, 7>::Zero();
    Eigen::Matrix<double, 7, 1> b = Eigen::Matrix<double, 7, 1>::Zero();
    for (std::size_t i = 0; i < samples.size(); ++i)
    {
      if (dist[i] > limit)
      {
        continue;
      }
      const Eigen::Vector3d q = placed[i] - c, r = placed[i] - target.points[match[i]];
      const Eigen::Vector3d n = target.normals[match[i]];
      // d(q')/d(w, tau, sigma) = [ -[q]x, I, q ].
      Eigen::Matrix<double, 3, 7> J;
      J.block<3, 3>(0, 0) << 0, q.z(), -q.y(), -q.z(), 0, q.x(), q.y(), -q.x(), 0;
      J.block<3, 3>(0, 3).setIdentity();
      J.col(6) = freeScale ? q : Eigen::Vector3d::Zero(); // fixed scale: the column drops out
      const Eigen::Matrix3d H = n * n.transpose() + pointToPoint * Eigen::Matrix3d::Identity();
      A += J.transpose() * H * J;
      b -= J.transpose() * H * r;
    }
    A.diagonal().array() += 1e-12 * (A.trace() + 1e-300);
    const Eigen::Matrix<double, 7, 1> u = A.ldlt().solve(b);
    if (!u.allFinite())
    {
      return;
    }
    const Eigen::Vector3d w = u.head<3>();
    const Eigen::Matrix3d dR = w.norm() > 0 ? Eigen::AngleAxisd(w.norm(), w.normalized()).toRotationMatrix()
                                            : Eigen::Matrix3d::Identity();
    const double ds = freeScale ? std::max(0.5, std::min(2.0, 1.0 + u(6))) : 1.0;
    // q' = ds dR (q - c) + c + tau with q = s R (x - centre) + t.
    s.rotation = dR * s.rotation;
    s.scale *= ds;
    s.translation = ds * (dR * (s.translation - c)) + c + u.segment<3>(3);
  }
}
} // namespace

Status rigidStart(const Points& source, const TargetSurface& target,
  const std::vector<LandmarkPair>& landmarks, const RegistrationOptions& options,
  const std::vector<Similarity>& first, std::vector<Similarity>& ranked, double& residual, int& candidates,
  const ProgressCallback& progress)
{
  Eigen::Vector3d cs, ct;
  Eigen::Matrix3d Cs, Ct;
  const double sourceArea = moments(source, cs, Cs);
  const double targetArea = moments(target.points, ct, Ct);
  const Eigen::SelfAdjointEigenSolver<Eigen::Matrix3d> es(Cs), et(Ct);
  const Eigen::Matrix3d Es = es.eigenvectors(), Et = et.eigenvectors();
  const Eigen::Vector3d ls = es.eigenvalues(), lt = et.eigenvalues(); // ascending
  // The candidates start from the second moments' scale and ICP refines it; with scaleFromArea the
  // winner then takes the ratio of the areas instead (see below).
  const double areaScale = std::sqrt(targetArea / std::max(sourceArea, 1e-300));
  const double scale = std::sqrt(std::max(Ct.trace(), 1e-300) / std::max(Cs.trace(), 1e-300));
  auto close = [&](int i, int j) {
    auto ratio = [](double a, double b) { return std::min(a, b) / std::max(std::max(a, b), 1e-300); };
    return ratio(ls[i], ls[j]) > CloseEigenvalues || ratio(lt[i], lt[j]) > CloseEigenvalues;
  };

  // A placement from the surfaces' intrinsic geometry presumes two poses of one shape, so it takes the
  // ratio of the areas as its scale, held in ICP (measured on horse_ref -> horse-01: 3.2% of the diagonal
  // with ICP's scale, 2.5% held); the principal-axis candidates keep ICP's scale, and the global choice
  // picks (cat-01, whose legs fold under it: 3.8% from ICP's scale, 7.3% from the areas').
  std::vector<Similarity> starts = first;
  for (Similarity& s : starts)
  {
    s.translation = s.apply(cs);
    s.centre = cs;
    s.scale = areaScale;
  }
  std::array<int, 3> perm = { 0, 1, 2 };
  do
  {
    bool allowed = true;
    for (int i = 0; i < 3; ++i)
    {
      allowed = allowed && (perm[std::size_t(i)] == i || close(i, perm[std::size_t(i)]));
    }
    if (!allowed)
    {
      continue;
    }
    for (int signs = 0; signs < 8; ++signs)
    {
      Eigen::Matrix3d M = Eigen::Matrix3d::Zero();
      for (int i = 0; i < 3; ++i)
      {
        M(perm[std::size_t(i)], i) = (signs >> i) & 1 ? -1.0 : 1.0;
      }
      const Eigen::Matrix3d R = Et * M * Es.transpose();
      if (R.determinant() < 0.0)
      {
        continue;
      }
      Similarity s;
      s.rotation = R;
      s.scale = scale;
      s.centre = cs;
      s.translation = ct;
      starts.push_back(s);
    }
  } while (std::next_permutation(perm.begin(), perm.end()));
  if (landmarks.size() >= 3)
  {
    Eigen::Matrix3Xd a(3, Eigen::Index(landmarks.size())), b(3, Eigen::Index(landmarks.size()));
    for (std::size_t k = 0; k < landmarks.size(); ++k)
    {
      a.col(Eigen::Index(k)) = source[landmarks[k].source];
      b.col(Eigen::Index(k)) = target.points[landmarks[k].target];
    }
    const Eigen::Matrix4d T = Eigen::umeyama(a, b, true);
    Similarity s;
    s.scale = T.block<3, 1>(0, 0).norm();
    if (s.scale > 0.0 && std::isfinite(s.scale))
    {
      s.rotation = T.block<3, 3>(0, 0) / s.scale;
      s.translation = T.block<3, 1>(0, 3);
      starts.push_back(s);
    }
  }

  const Points samples = subsample(source, RigidSamples);
  const Points targetSamples = subsample(target.points, RigidSamples);
  residual = std::numeric_limits<double>::infinity();
  candidates = int(starts.size());
  // Candidates are independent: refined in parallel, a batch of one per thread at a time so that progress
  // and abort are polled on the calling thread between batches; the winner is chosen in candidate order
  // (the lowest residual, the first on a tie), so the result does not depend on the thread count.
  std::vector<double> residuals(starts.size());
  const std::size_t batch = std::size_t(std::max(1, threadCount()));
  for (std::size_t k0 = 0; k0 < starts.size(); k0 += batch)
  {
    if (!report(progress, double(k0) / double(starts.size() + 1), "rigid start"))
    {
      return Status::cancelled();
    }
    parallelFor(std::min(batch, starts.size() - k0), 1, [&](std::size_t begin, std::size_t end) {
      for (std::size_t k = k0 + begin; k < k0 + end; ++k)
      {
        Similarity& s = starts[k];
        refine(s, samples, target, options.rigidIterations, options.pointToPoint, k >= first.size());
        Points placed(samples.size());
        for (std::size_t i = 0; i < samples.size(); ++i)
        {
          placed[i] = s.apply(samples[i]);
        }
        double r = symmetricResidual(placed, target, targetSamples);
        // With landmarks, a candidate must also agree with them: their mean misfit joins the residual.
        if (!landmarks.empty())
        {
          double misfit = 0.0;
          for (const auto& l : landmarks)
          {
            misfit += (s.apply(source[l.source]) - target.points[l.target]).norm();
          }
          r += misfit / double(landmarks.size()) / target.diagonal;
        }
        residuals[k] = r;
      }
    });
  }
  // The candidates by residual (the first on a tie), keeping only placements that differ from every one
  // kept by more than DistinctPlacement: a candidate and its near copy would carry the same map twice.
  std::vector<std::size_t> order(starts.size());
  std::iota(order.begin(), order.end(), std::size_t(0));
  std::stable_sort(order.begin() + std::ptrdiff_t(first.size()), order.end(),
    [&](std::size_t a, std::size_t b) { return residuals[a] < residuals[b]; });
  // The placements from elsewhere come first, all of them, and the best distinct principal-axis ones
  // fill up to globalCandidates. A principal-axis candidate near one of the first is not dropped: it
  // starts from its own scale and may land elsewhere (on cat-01 the intrinsic placement lands 10% off,
  // the principal axes' best, 0.5 rad from it, 3.8%).
  ranked.clear();
  std::vector<std::size_t> rankedIds;
  for (std::size_t k = 0; k < first.size(); ++k)
  {
    if (std::isfinite(residuals[k]))
    {
      ranked.push_back(starts[k]);
      rankedIds.push_back(k);
    }
  }
  const std::size_t heldScales = ranked.size();
  const std::size_t wanted =
    std::max<std::size_t>(ranked.size(), std::size_t(std::max(1, options.globalCandidates)));
  for (const std::size_t k : order)
  {
    if (k < first.size())
    {
      continue;
    }
    if (!std::isfinite(residuals[k]) || ranked.size() >= wanted)
    {
      break;
    }
    bool distinct = true;
    for (std::size_t r = first.size(); r < ranked.size(); ++r)
    {
      const Similarity& kept = ranked[r];
      const double c = 0.5 * ((kept.rotation.transpose() * starts[k].rotation).trace() - 1.0);
      distinct = distinct && std::acos(std::max(-1.0, std::min(1.0, c))) > DistinctPlacement;
    }
    if (distinct)
    {
      ranked.push_back(starts[k]);
      rankedIds.push_back(k);
    }
  }
  if (ranked.empty())
  {
    return Status::numerical("the rigid start found no finite alignment: check the inputs for "
                             "degenerate (flat or collinear) point sets");
  }
  residual = residuals[rankedIds.front()];
  for (std::size_t r = 0; r < ranked.size(); ++r)
  {
    Similarity& best = ranked[r];
    const bool held = options.scaleFromArea || r < heldScales;
    if (options.scaleFromArea)
    {
      // Poses of one shape keep their area, not their spread: the candidate is scaled by the ratio of
      // the areas about where its centre landed, and refined with that scale held (ICP's own scale
      // shrank cat-reference into cat-01 to 0.63; the area ratio gives 0.97).
      best.translation = best.apply(best.centre);
      best.scale = areaScale;
    }
    refine(best, samples, target, 2 * options.rigidIterations, options.pointToPoint, !held);
  }
  return report(progress, 1.0, "rigid start") ? Status::success() : Status::cancelled();
}

} // namespace pointmorph
