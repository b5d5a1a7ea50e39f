// PointMorph Core, registration stage 1a: the intrinsic placement. The principal axes and the rigid
// residual cannot tell a horse's head from its tail, nor place a rearing pose (its axes turn with it).
// What can is the surface's own geometry, the same in every pose: the wave kernel signature (Aubry,
// Schlickewei, Cremers 2011) from the Laplace-Beltrami eigenfunctions of each side (Spectral.h), made
// independent of scale by the area. Each source sample is matched to the target sample of the nearest
// signature, and a similarity of the areas' scale is fitted to those matches by RANSAC: the torso and
// the head, which keep their shape, agree on one placement; the limbs and the mismatches do not. The
// signature does not see a mirror (left and right legs match alike), but a mirror is not a rotation, so
// only the matches on one side or on the midline agree on a proper placement. Measured on 2000 samples
// of horse_ref against 3000 of horse-01, -03, -08: 40%, 29%, 37% of the matches within 5% of the
// diagonal of their true place with the wave signature, 23%, 12%, 25% with the heat kernel signature
// (Sun, Ovsjanikov, Guibas 2009); a functional map fitted to either signature and refined by ZoomOut
// did worse (2-8%). docs/Correspondence.md says what the placement gives.
#include "Registration/RegistrationImpl.h"

#include "Geometry/Spectral.h"

#include <Eigen/Dense>
#include <Eigen/Geometry>

#include <algorithm>
#include <cmath>
#include <limits>
#include <random>
#include <string>

namespace pointmorph
{

namespace
{
// Samples of the source (1.5 x as many of the target) that carry the signatures.
constexpr std::size_t IntrinsicSamples = 2000;
// Eigenpairs per side; the signature's energies and its kernels' width in energy spacings.
constexpr int IntrinsicBands = 30;
constexpr int WaveEnergies = 100;
constexpr double WaveWidth = 7.0;
// RANSAC: trials, and the distance (over the target's diagonal) within which a match agrees.
constexpr int RansacTrials = 4000;
constexpr double InlierReach = 0.05;
// Fewer points than this on either side: no spectrum worth matching (the placement is not tried).
constexpr std::size_t MinimumPoints = 64;

/// The wave kernel signature (Aubry, Schlickewei, Cremers 2011) at log-energies `energies` (of the
/// eigenvalues in units of the area): per point and energy, sum_k phi_k^2 A g_k / sum_k g_k with
/// g_k = exp(-(e - log(lambda_k A))^2 / (2 sigma^2)), the constant eigenfunction left out.
Eigen::MatrixXd waveSignature(const Eigen::VectorXd& values, const Eigen::MatrixXd& phi, double area,
  const std::vector<double>& energies, double sigma)
{
  Eigen::MatrixXd out(phi.rows(), Eigen::Index(energies.size()));
  const Eigen::MatrixXd squared = phi.array().square().matrix() * area;
  for (std::size_t j = 0; j < energies.size(); ++j)
  {
    Eigen::VectorXd w = Eigen::VectorXd::Zero(values.size());
    for (Eigen::Index k = 1; k < values.size(); ++k)
    {
      const double e = energies[j] - std::log(std::max(values[k] * area, 1e-300));
      w[k] = std::exp(-e * e / (2.0 * sigma * sigma));
    }
    out.col(Eigen::Index(j)) = (squared * w) / std::max(w.sum(), 1e-300);
  }
  return out;
}

/// Laplace-Beltrami eigenpairs of a point set, and its area (the sum of the cells).
Status eigenpairs(const Points& points, const Points& normals, Eigen::VectorXd& values, Eigen::MatrixXd& phi,
  double& area, const ProgressCallback& progress)
{
  LaplaceBeltrami lb;
  if (Status s = pointCloudLaplacian(points, normals, LaplacianNeighbours, lb); !s)
  {
    return s;
  }
  area = lb.mass.sum();
  return laplaceEigenbasis(lb, std::min<int>(IntrinsicBands, int(points.size()) - 1), values, phi, progress);
}

Points pick(const Points& all, const std::vector<std::size_t>& ids)
{
  Points out(ids.size());
  for (std::size_t i = 0; i < ids.size(); ++i)
  {
    out[i] = all[ids[i]];
  }
  return out;
}

/// The similarity y = scale R x + t of the given scale fitted to the pairs (a[i], b[i]), i in `use`
/// (Umeyama, rotation and translation). A free scale would let a few matches that crowd together win
/// with the shape shrunk onto them.
Similarity fitSimilarity(const Points& a, const Points& b, const std::vector<std::size_t>& use, double scale)
{
  Eigen::Matrix3Xd A(3, Eigen::Index(use.size())), B(3, Eigen::Index(use.size()));
  for (std::size_t k = 0; k < use.size(); ++k)
  {
    A.col(Eigen::Index(k)) = scale * a[use[k]];
    B.col(Eigen::Index(k)) = b[use[k]];
  }
  const Eigen::Matrix4d T = Eigen::umeyama(A, B, false);
  Similarity s;
  s.rotation = T.block<3, 3>(0, 0);
  s.translation = T.block<3, 1>(0, 3);
  s.scale = T.allFinite() ? scale : 0.0;
  return s;
}
} // namespace

Status intrinsicPlacement(const Points& source, const Points& sourceNormals, const TargetSurface& target,
  Similarity& placement, double& agreement, const ProgressCallback& progress)
{
  auto share = [&](double lo, double hi) { return progressShare(progress, lo, hi); };
  if (source.size() < MinimumPoints || target.points.size() < MinimumPoints)
  {
    return Status::invalid(
      "the intrinsic placement needs at least " + std::to_string(MinimumPoints) + " points on each side");
  }
  const std::vector<std::size_t> sIds = farthestPointSamples(source, IntrinsicSamples);
  const std::vector<std::size_t> tIds =
    farthestPointSamples(target.points, std::size_t(1.5 * double(IntrinsicSamples)));
  const Points sPoints = pick(source, sIds), tPoints = pick(target.points, tIds);
  // Oriented normals let the operator tell the two sides of a thin part apart; unoriented ones would
  // cut it wrongly, so the target's estimated normals are not passed (the operator fits its own planes).
  const Points sNormals = sourceNormals.empty() ? Points() : pick(sourceNormals, sIds);
  const Points tNormals = target.oriented ? pick(target.normals, tIds) : Points();
  Eigen::VectorXd sValues, tValues;
  Eigen::MatrixXd sPhi, tPhi;
  double sArea = 0.0, tArea = 0.0;
  if (Status s = eigenpairs(sPoints, sNormals, sValues, sPhi, sArea, share(0.0, 0.4)); !s)
  {
    return s;
  }
  if (Status s = eigenpairs(tPoints, tNormals, tValues, tPhi, tArea, share(0.4, 0.8)); !s)
  {
    return s;
  }
  if (sValues.size() < 3 || tValues.size() < 3 || !sValues.allFinite() || !tValues.allFinite() ||
    !(sArea > 0.0) || !(tArea > 0.0))
  {
    return Status::numerical("the intrinsic placement found no spectrum on one of the surfaces");
  }
  // Log-energies evenly spaced over the source's band (in units of the area, so both sides share
  // them), each kernel 7 spacings wide (Aubry et al.).
  const double e0 = std::log(std::max(sValues[1], 1e-300) * sArea);
  const double e1 = std::log(std::max(sValues[sValues.size() - 1], 1e-300) * sArea);
  std::vector<double> energies(WaveEnergies);
  for (int j = 0; j < WaveEnergies; ++j)
  {
    energies[std::size_t(j)] = e0 + (e1 - e0) * double(j) / double(WaveEnergies - 1);
  }
  const double sigma = WaveWidth * (e1 - e0) / double(WaveEnergies - 1);
  Eigen::MatrixXd sSig = waveSignature(sValues, sPhi, sArea, energies, sigma);
  Eigen::MatrixXd tSig = waveSignature(tValues, tPhi, tArea, energies, sigma);
  // Each scale weighs alike: standardised by the source's spread at that scale.
  for (Eigen::Index j = 0; j < sSig.cols(); ++j)
  {
    const double mean = sSig.col(j).mean();
    const double sd = std::sqrt((sSig.col(j).array() - mean).square().mean()) + 1e-12;
    sSig.col(j) = (sSig.col(j).array() - mean) / sd;
    tSig.col(j) = (tSig.col(j).array() - mean) / sd;
  }
  // Each source sample's match: the target sample of the nearest signature.
  std::vector<std::size_t> match;
  nearestRows(sSig, tSig, match);
  Points matched(sIds.size());
  for (std::size_t i = 0; i < sIds.size(); ++i)
  {
    matched[i] = tPoints[match[i]];
  }
  if (!report(progress, 0.85, "intrinsic placement"))
  {
    return Status::cancelled();
  }
  // RANSAC over triples of matches (deterministic: a fixed seed), the placement most matches agree on.
  const double reach = InlierReach * target.diagonal;
  // The scale: the ratio of the areas (the cells' sums), as for poses of one shape; ICP refines it.
  const double scale = std::sqrt(tArea / std::max(sArea, 1e-300));
  const double spread = 0.1 * boundingDiagonal(sPoints);
  auto inliers = [&](const Similarity& s) {
    std::vector<std::size_t> in;
    for (std::size_t i = 0; i < sPoints.size(); ++i)
    {
      if ((s.apply(sPoints[i]) - matched[i]).squaredNorm() < reach * reach)
      {
        in.push_back(i);
      }
    }
    return in;
  };
  std::mt19937 random(20050101u);
  std::uniform_int_distribution<std::size_t> any(0, sPoints.size() - 1);
  Similarity best;
  std::size_t bestCount = 0;
  for (int trial = 0; trial < RansacTrials; ++trial)
  {
    std::vector<std::size_t> triple = { any(random), any(random), any(random) };
    // A triple spread over the shape (not three points of one limb) fixes a placement well.
    if ((sPoints[triple[0]] - sPoints[triple[1]]).norm() < spread ||
      (sPoints[triple[0]] - sPoints[triple[2]]).norm() < spread ||
      (sPoints[triple[1]] - sPoints[triple[2]]).norm() < spread)
    {
      continue;
    }
    const Similarity s = fitSimilarity(sPoints, matched, triple, scale);
    if (s.scale <= 0.0)
    {
      continue;
    }
    const std::size_t count = inliers(s).size();
    if (count > bestCount)
    {
      bestCount = count;
      best = s;
    }
  }
  if (bestCount < 3)
  {
    agreement = 0.0;
    return Status::numerical("the intrinsic placement found no placement its matches agree on");
  }
  // Refitted to its agreeing matches, twice.
  for (int k = 0; k < 2; ++k)
  {
    const std::vector<std::size_t> in = inliers(best);
    if (in.size() < 3)
    {
      break;
    }
    const Similarity s = fitSimilarity(sPoints, matched, in, scale);
    if (s.scale > 0.0)
    {
      best = s;
      bestCount = in.size();
    }
  }
  placement = best;
  agreement = double(bestCount) / double(sPoints.size());
  return report(progress, 1.0, "intrinsic placement") ? Status::success() : Status::cancelled();
}

} // namespace pointmorph
