// PointMorph Core, registration: validation of the inputs, the order of the stages (rigid start,
// non-rigid registration) and the measures of the result (distance to the target, coverage).
#include "Registration/RegistrationImpl.h"

#include "Geometry/RigidPlacement.h"

#include "Numerics/Parallel.h"

#include <Eigen/Dense>

#include <algorithm>
#include <cmath>
#include <exception>
#include <limits>
#include <sstream>
#include <new>
#include <set>
#include <string>

namespace pointmorph
{

namespace
{
// Fewest target points the registration works with (normals from 10 neighbours need a few more).
constexpr std::size_t MinimumTargetPoints = 16;

Status checkOptions(const RegistrationOptions& o)
{
  auto bad = [](const std::string& what) { return Status::invalid("registration option " + what); };
  if (!(o.stiffnessStart > 0.0) || !(o.stiffnessEnd > 0.0) || !std::isfinite(o.stiffnessStart) ||
    !std::isfinite(o.stiffnessEnd))
  {
    return bad("stiffnessStart and stiffnessEnd must be positive and finite");
  }
  if (o.globalCandidates < 1 || o.globalCandidates > 24)
  {
    return bad("globalCandidates must be in [1, 24] (4 is the default)");
  }
  if (o.stiffnessStages < 1 || o.poseStiffnessStages < 1 || o.iterationsPerStage < 1 ||
    o.rigidIterations < 0 || o.untangleIterations < 0 || o.settleStages < 0 || o.reachStages < 0)
  {
    return bad(
      "stiffnessStages, poseStiffnessStages and iterationsPerStage must be at least 1, rigidIterations, "
      "settleStages, untangleIterations and reachStages at least 0");
  }
  if (!(o.thickness > 0.0) || !(o.pointToPoint >= 0.0) || !(o.symmetricWeight >= 0.0) ||
    !(o.symmetricWeightEnd >= 0.0) || !(o.landmarkWeight >= 0.0) || !(o.rejectDistance > 0.0) ||
    !(o.coverageRadius > 0.0))
  {
    return bad("thickness, rejectDistance and coverageRadius must be positive, the weights non-negative");
  }
  if (o.spectralSize < 2 || o.spectralStartSize < 1 || o.spectralStep < 1 || o.spectralSamples < 16 ||
    !(o.guideWeight >= 0.0) || !(o.guideWeightEnd >= 0.0) || !std::isfinite(o.guideWeight) ||
    !std::isfinite(o.guideWeightEnd))
  {
    return bad("spectralSize must be at least 2, spectralStartSize and spectralStep at least 1, "
               "spectralSamples at least 16, the guide weights non-negative and finite");
  }
  if (!(o.rejectAngle > 0.0 && o.rejectAngle <= 180.0))
  {
    return bad("rejectAngle must be in (0, 180] degrees");
  }
  return Status::success();
}

Status checkNormals(const std::vector<double>& normals, std::size_t count, const char* what)
{
  if (!normals.empty() && normals.size() != 3 * count)
  {
    return Status::invalid(std::string(what) + " normals have " + std::to_string(normals.size()) +
      " values for " + std::to_string(count) + " points: give 3 per point, or none");
  }
  for (double v : normals)
  {
    if (!std::isfinite(v))
    {
      return Status::invalid(std::string(what) + " normals are not finite: give finite normals, or none");
    }
  }
  return Status::success();
}

Status resolveLandmarks(
  const RegistrationOptions& o, std::size_t n, std::size_t m, std::vector<LandmarkPair>& out)
{
  std::set<long long> seenSource, seenTarget;
  for (std::size_t k = 0; k < o.landmarks.size(); ++k)
  {
    const auto [i, j] = o.landmarks[k];
    const std::string pair =
      "landmark pair " + std::to_string(k) + " (" + std::to_string(i) + ", " + std::to_string(j) + ")";
    if (i < 0 || i >= (long long)n)
    {
      return Status::invalid(pair + ": the source id is not a point of the Input (0 .. " +
        std::to_string(n - 1) + "): take the ids from the spreadsheet view of the Input");
    }
    if (j < 0 || j >= (long long)m)
    {
      return Status::invalid(pair + ": the target id is not a point of the Target (0 .. " +
        std::to_string(m - 1) + "): take the ids from the spreadsheet view of the Target");
    }
    if (!seenSource.insert(i).second)
    {
      return Status::invalid(pair + ": source id " + std::to_string(i) +
        " is used by an earlier pair: give each point one partner");
    }
    if (!seenTarget.insert(j).second)
    {
      return Status::invalid(pair + ": target id " + std::to_string(j) +
        " is used by an earlier pair: give each point one partner");
    }
    out.push_back({ std::size_t(i), std::size_t(j) });
  }
  return Status::success();
}

/// One candidate of the global choice: its first non-rigid pass from its rigid placement, kept for the
/// second pass (poses of one shape, the spectral start) that only the winner gets.
struct Trial
{
  RegistrationResult result; // the first pass's map, its folds removed, measured
  Points placed, placedNormals, first, firstNormals;
};

Status registerFrom(const Similarity& start, const Points& source, const Points& sourceNormals,
  const TargetSurface& target, const std::vector<LandmarkPair>& landmarks, const RegistrationOptions& options,
  Trial& trial, const ProgressCallback& progress);
Status secondPass(const Trial& trial, const Points& source, const TargetSurface& target,
  const std::vector<LandmarkPair>& landmarks, const RegistrationOptions& options, RegistrationResult& result,
  Points& outNormals, const ProgressCallback& progress);
Status reachPass(const Points& source, const Points& restNormals, const TargetSurface& target,
  const std::vector<LandmarkPair>& landmarks, const RegistrationOptions& options, RegistrationResult& result,
  const ProgressCallback& progress);

Status registerGuarded(const std::vector<double>& sourceXyz, const std::vector<double>& sourceNormals,
  const std::vector<double>& targetXyz, const std::vector<double>& targetNormals,
  const RegistrationOptions& options, RegistrationResult& result, const ProgressCallback& progress)
{
  Points source, targetPoints;
  if (Status s = readPoints(sourceXyz, "source", source); !s)
  {
    return s;
  }
  if (Status s = readPoints(targetXyz, "target", targetPoints); !s)
  {
    return s;
  }
  if (targetPoints.size() < MinimumTargetPoints)
  {
    return Status::invalid("the target has " + std::to_string(targetPoints.size()) +
      " points; registration needs at least " + std::to_string(MinimumTargetPoints) +
      ": give a denser target surface");
  }
  if (Status s = checkSpansSurface(targetPoints, "target"); !s)
  {
    return s;
  }
  if (Status s = checkNormals(sourceNormals, source.size(), "source"); !s)
  {
    return s;
  }
  Points normals; // the source's, as vectors (none: empty)
  if (!sourceNormals.empty())
  {
    if (Status s = readPoints(sourceNormals, "source normals", normals); !s)
    {
      return s;
    }
  }
  if (Status s = checkNormals(targetNormals, targetPoints.size(), "target"); !s)
  {
    return s;
  }
  if (Status s = checkOptions(options); !s)
  {
    return s;
  }
  std::vector<LandmarkPair> landmarks;
  if (Status s = resolveLandmarks(options, source.size(), targetPoints.size(), landmarks); !s)
  {
    return s;
  }
  TargetSurface target;
  if (Status s = makeTargetSurface(targetPoints, targetNormals, target); !s)
  {
    return s;
  }
  auto share = [&](double lo, double hi) { return progressShare(progress, lo, hi); };

  // The global choice: the intrinsic placement, then the best rigid candidates (distinct placements, by
  // their rigid residual), each carried through the first non-rigid pass; the map that folds and
  // stretches the surface least wins (the share of its points found facing against the target plus its
  // median stretch). Measured on the pose pairs of ../shared/data (docs/Correspondence.md): the rigid
  // residual sent horse_ref's head onto horse-03's tail (45.8% of the diagonal off), its second candidate
  // is right (3.9%) and folds 318 points against 456; none of the principal-axis candidates places the
  // rearing horse-01 (47.9% at best), the intrinsic placement does (2.5%); the far tail is no selector
  // (on cat-05 the wrong candidate's is the smaller). With landmarks their own fit decides: one candidate.
  std::vector<Similarity> starts(1), intrinsic;
  if (!options.skipRigidStart && options.intrinsicStart && landmarks.empty())
  {
    Similarity placement;
    if (Status s =
          intrinsicPlacement(source, normals, target, placement, result.intrinsicAgreement, share(0.0, 0.05));
        s)
    {
      intrinsic.push_back(placement);
    }
    else if (s.code == Status::Code::Cancelled)
    {
      return s;
    }
  }
  if (!options.skipRigidStart)
  {
    if (Status s = rigidStart(source, target, landmarks, options, intrinsic, starts, result.rigidResidual,
          result.rigidCandidates, share(0.05, 0.15));
        !s)
    {
      return s;
    }
  }
  const std::size_t tries = landmarks.empty() ? starts.size() : 1;
  // Each candidate's first pass is judged; the winner alone gets the second pass (poses of one shape,
  // the spectral start), which refines a map and does not choose one: 2 of the 8 non-rigid passes of a
  // four-candidate registration, not 8 of 8.
  const bool twoPasses = options.isometric || options.spectralStart;
  // Poses of one shape have every part of the target in the source, with its own area: a far tail there
  // is a part misplaced, not one unreached, and the reach pass only lets the points slide (cat-01 with
  // PosesOfOneShape: 2.39% -> 2.48% of the diagonal from the true places, stretch 0.197 -> 0.241).
  const bool reach = options.reachStages > 0 && !options.isometric;
  const double reachStart = reach ? 0.9 : 1.0;
  const double choiceEnd = twoPasses ? 0.6 * reachStart : reachStart;
  Trial best;
  double bestScore = std::numeric_limits<double>::infinity();
  for (std::size_t k = 0; k < tries; ++k)
  {
    Trial trial;
    trial.result = result;
    const double lo = 0.15 + (choiceEnd - 0.15) * double(k) / double(tries),
                 hi = 0.15 + (choiceEnd - 0.15) * double(k + 1) / double(tries);
    if (Status s = registerFrom(starts[k], source, normals, target, landmarks, options, trial, share(lo, hi));
        !s)
    {
      return s;
    }
    const double score = double(trial.result.foldedPoints) / double(std::max<std::size_t>(source.size(), 1)) +
      trial.result.mapStretchMedian;
    if (score < bestScore)
    {
      bestScore = score;
      best = std::move(trial);
      best.result.globalChoice = int(k);
    }
  }
  best.result.globalCandidates = int(tries);
  result = best.result;
  Points lastNormals = best.firstNormals;
  if (twoPasses)
  {
    if (Status s = secondPass(
          best, source, target, landmarks, options, result, lastNormals, share(choiceEnd, reachStart));
        !s)
    {
      return s;
    }
  }
  result.targetToOutput99BeforeReach = result.targetToOutput99;
  result.mapStretchMedianBeforeReach = result.mapStretchMedian;
  if (reach)
  {
    // Without the source's normals the passes' normals are zero, not oriented: the reach pass gets none.
    if (Status s = reachPass(source, normals.empty() ? Points() : lastNormals, target, landmarks, options,
          result, share(reachStart, 1.0));
        !s)
    {
      return s;
    }
  }
  if (landmarks.empty())
  {
    untwistSymmetricSource(source, target, options, result);
  }
  if (options.mirrorMap)
  {
    double fit = 0.0;
    if (!mirrorSource(source, target, options, result, fit))
    {
      std::ostringstream message;
      message << "Symmetric Flip (mirrorMap) needs a source whose left and right are mirror images: its best "
                 "mirror image (across a plane through its centroid, normal to a principal axis) lies "
              << fit << " point spacings from it on average (at most " << MirrorFit
              << "); turn it off, or give LandmarkPairs that pair the sides as wanted";
      return Status::invalid(message.str());
    }
  }
  return report(progress, 1.0, "registration") ? Status::success() : Status::cancelled();
}

Status registerFrom(const Similarity& start, const Points& source, const Points& sourceNormals,
  const TargetSurface& target, const std::vector<LandmarkPair>& landmarks, const RegistrationOptions& options,
  Trial& trial, const ProgressCallback& progress)
{
  auto share = [&](double lo, double hi) { return progressShare(progress, lo, hi); };
  RegistrationResult& result = trial.result;
  result.scale = start.scale;
  trial.placed.resize(source.size());
  for (std::size_t i = 0; i < source.size(); ++i)
  {
    trial.placed[i] = start.apply(source[i]);
  }
  trial.placedNormals.clear();
  if (!sourceNormals.empty())
  {
    trial.placedNormals.resize(source.size());
    for (std::size_t i = 0; i < source.size(); ++i)
    {
      trial.placedNormals[i] = start.rotation * sourceNormals[i];
    }
  }
  if (Status s = nonrigidRegistration(trial.placed, trial.placedNormals, target, landmarks, {}, options,
        trial.first, trial.firstNormals, result.nodes, result.factorizations, share(0, 0.975));
      !s)
  {
    return s;
  }
  Points registered = trial.first;
  if (Status s = untangleFolds(trial.placed, trial.firstNormals, target, options, registered,
        result.foldedPoints, share(0.975, 1.0));
      !s)
  {
    return s;
  }
  measureMap(source, registered, target, options, result);
  result.rotation = start.rotation;
  result.sourceCentre = start.centre;
  result.translation = start.translation;
  return Status::success();
}

Status secondPass(const Trial& trial, const Points& source, const TargetSurface& target,
  const std::vector<LandmarkPair>& landmarks, const RegistrationOptions& options, RegistrationResult& result,
  Points& outNormals, const ProgressCallback& progress)
{
  auto share = [&](double lo, double hi) { return progressShare(progress, lo, hi); };
  const Points& placed = trial.placed;
  const Points& first = trial.first;
  // A second pass guided by the first (or by ZoomOut from it), whose rest shape is, for poses of one
  // shape, the source at the scale of the areas placed onto the first pass.
  Points rest = placed, restNormals = trial.placedNormals;
  if (options.isometric)
  {
    // Poses of one shape keep their area (ICP's scale shrank cat-reference into cat-01 to 0.63).
    const double k = std::sqrt(sampledArea(target.points) / std::max(sampledArea(placed), 1e-300));
    const RigidMotion fit = kabsch(placed, first); // the first pass's turn of the placed source
    const Eigen::Matrix3d& R = fit.rotation;
    for (std::size_t i = 0; i < placed.size(); ++i)
    {
      rest[i] = k * (R * (placed[i] - fit.from)) + fit.to;
    }
    for (Eigen::Vector3d& nrm : restNormals)
    {
      nrm = R * nrm;
    }
  }
  std::vector<Guide> guides;
  if (options.spectralStart)
  {
    if (Status s = spectralStart(
          placed, trial.placedNormals, first, target, options, guides, result.spectralMap, share(0.0, 0.2));
        !s)
    {
      return s;
    }
  }
  else
  {
    for (std::size_t i = 0; i < first.size(); ++i)
    {
      guides.push_back({ i, first[i] });
    }
  }
  result.guides = guides.size();
  int more = 0;
  Points registered, registeredNormals;
  if (Status s = nonrigidRegistration(rest, restNormals, target, landmarks, guides, options, registered,
        registeredNormals, result.nodes, more, share(0.2, 0.95));
      !s)
  {
    return s;
  }
  result.factorizations += more;
  if (Status s = untangleFolds(
        rest, registeredNormals, target, options, registered, result.foldedPoints, share(0.95, 1.0));
      !s)
  {
    return s;
  }
  measureMap(source, registered, target, options, result);
  outNormals = std::move(registeredNormals);
  return Status::success();
}

// The reach pass (RegistrationOptions::reachStages): a map whose far tail stays above what its sampling
// gives has left horns, ears or legs uncovered, because the first rest shape (a sphere's, say) resists
// the stretch into them at any stiffness the rest of the map survives. Here the rest shape is the map
// itself and follows it stage by stage, and only the target samples left far from the output pull, so the
// covered surface stays (with every sample pulling, the SMPL pair's map slid: stretch 0.073 -> 0.143, mean
// error 0.24% -> 0.35% of the diagonal). Kept only where it reaches: on a map that covers its target (the
// SMPL pair, horse-08) it lowers the far tail by less than ReachGain asks, and the map stays.
Status reachPass(const Points& source, const Points& restNormals, const TargetSurface& target,
  const std::vector<LandmarkPair>& landmarks, const RegistrationOptions& options, RegistrationResult& result,
  const ProgressCallback& progress)
{
  auto share = [&](double lo, double hi) { return progressShare(progress, lo, hi); };
  const std::size_t n = source.size();
  Points rest(n);
  for (std::size_t i = 0; i < n; ++i)
  {
    rest[i] = Eigen::Vector3d(&result.positions[3 * i]);
  }
  RegistrationOptions reach = options;
  reach.stiffnessStages = options.reachStages;
  reach.stiffnessStart = options.stiffnessEnd;
  reach.symmetricWeight = options.symmetricWeightEnd;
  PassKind kind;
  kind.restFollows = true;
  kind.farPull = ReachFarPull;
  Points reached, reachedNormals;
  std::size_t nodes = 0;
  int more = 0;
  // The map so far is a registration already: where the pass cannot run on it (a map collapsed onto a
  // plane or a line spans no surface for the shell), that map stays, and only an abort is passed on.
  if (Status s = nonrigidRegistration(rest, restNormals, target, landmarks, {}, reach, reached,
        reachedNormals, nodes, more, share(0.0, 0.95), kind);
      !s)
  {
    return s.code == Status::Code::Cancelled ? s : Status::success();
  }
  std::size_t folded = 0;
  if (Status s = untangleFolds(source, reachedNormals, target, options, reached, folded, share(0.95, 1.0));
      !s)
  {
    return s.code == Status::Code::Cancelled ? s : Status::success();
  }
  RegistrationResult candidate = result;
  measureMap(source, reached, target, options, candidate);
  candidate.factorizations += more;
  candidate.reached = candidate.targetToOutput99 <= ReachGain * result.targetToOutput99;
  if (candidate.reached)
  {
    candidate.foldedPoints = folded;
    result = std::move(candidate);
  }
  else
  {
    result.factorizations = candidate.factorizations;
  }
  return Status::success();
}
} // namespace

void measureMapStretch(const Points& source, const Points& output, RegistrationResult& result)
{
  // Per point: the mean |ln(l_out / l_source) - ln s| over the edges to its MapStretchNeighbours nearest
  // source points, s the median ratio over all those edges (the map's overall scale).
  const std::size_t n = source.size();
  const int k = int(std::min<std::size_t>(MapStretchNeighbours, n > 0 ? n - 1 : 0));
  result.mapStretch.assign(n, 0.0);
  if (k < 1)
  {
    return;
  }
  std::vector<std::size_t> nearest;
  std::vector<double> d2;
  nearestOthers(source, k, nearest, d2);
  std::vector<double> logs(n * std::size_t(k), 0.0);
  for (std::size_t e = 0; e < logs.size(); ++e)
  {
    const std::size_t i = e / std::size_t(k);
    const double l0 = std::sqrt(d2[e]), l1 = (output[nearest[e]] - output[i]).norm();
    logs[e] = l0 > 0.0 && l1 > 0.0 ? std::log(l1 / l0) : 0.0;
  }
  std::vector<double> sorted = logs;
  std::nth_element(sorted.begin(), sorted.begin() + std::ptrdiff_t(sorted.size() / 2), sorted.end());
  const double scale = sorted[sorted.size() / 2];
  for (std::size_t i = 0; i < n; ++i)
  {
    double sum = 0.0;
    for (int e = 0; e < k; ++e)
    {
      sum += std::abs(logs[i * std::size_t(k) + std::size_t(e)] - scale);
    }
    result.mapStretch[i] = sum / double(k);
  }
  sorted = result.mapStretch;
  std::nth_element(sorted.begin(), sorted.begin() + std::ptrdiff_t(n / 2), sorted.end());
  result.mapStretchMedian = sorted[n / 2];
}

/// The map's measures (RegistrationResult): each output point's distance to the target and nearest
/// target id, coverage and its far tail, the map's stretch. The output positions are copied in.
void measureMap(const Points& source, const Points& registered, const TargetSurface& target,
  const RegistrationOptions& options, RegistrationResult& result)
{
  const std::size_t n = source.size(), m = target.points.size();
  result.positions.resize(3 * n);
  result.targetDistance.resize(n);
  result.nearestTargetId.resize(n);
  double sum = 0.0;
  for (std::size_t i = 0; i < n; ++i)
  {
    double d2;
    const std::size_t j = target.nearest(registered[i], d2);
    result.nearestTargetId[i] = (long long)j;
    result.targetDistance[i] = target.distance(registered[i], j);
    sum += result.targetDistance[i];
    for (int c = 0; c < 3; ++c)
    {
      result.positions[3 * i + std::size_t(c)] = registered[i][c];
    }
  }
  result.meanResidual = sum / double(n) / target.diagonal;
  const PointIndex outputIndex(registered);
  std::vector<double> back(m);
  parallelFor(m, 256, [&](std::size_t begin, std::size_t end) {
    std::vector<std::size_t> idx;
    std::vector<double> d2;
    for (std::size_t j = begin; j < end; ++j)
    {
      outputIndex.nearest(target.points[j], 1, idx, d2);
      back[j] = std::sqrt(d2[0]);
    }
  });
  std::size_t covered = 0;
  double backSum = 0.0;
  for (double d : back)
  {
    covered += d <= options.coverageRadius * target.diagonal ? 1 : 0;
    backSum += d;
  }
  result.targetCoverage = double(covered) / double(m);
  result.meanTargetToOutput = backSum / double(m) / target.diagonal;
  // The far tail: a missing horn or tail is a few percent of the target's points, invisible in the mean.
  std::vector<double> sortedBack = back;
  const std::size_t p99 = std::min(m - 1, std::size_t(std::ceil(0.99 * double(m))) - 1);
  std::nth_element(sortedBack.begin(), sortedBack.begin() + std::ptrdiff_t(p99), sortedBack.end());
  result.targetToOutput99 = sortedBack[p99] / target.diagonal;
  result.targetToOutputMax = *std::max_element(back.begin(), back.end()) / target.diagonal;
  measureMapStretch(source, registered, result);
}

/// The map (positions: 3n, the output of each source point) read at points `at` on the source surface
/// by a weighted linear fit over the 8 nearest source points, in their tangent plane (a weighted mean
/// alone flattens the map between samples: on the sphere -> spot the median stretch rose from 0.24 to
/// 0.32), then put back on the target's tangent plane.
Points readMapAt(const Points& source, const PointIndex& index, const std::vector<double>& positions,
  const Points& at, const TargetSurface& target)
{
  const std::size_t n = at.size();
  std::vector<std::size_t> idx;
  std::vector<double> d2;
  Points composed(n);
  for (std::size_t i = 0; i < n; ++i)
  {
    index.nearest(at[i], 8, idx, d2);
    const std::size_t k = idx.size();
    Eigen::Vector3d mean = Eigen::Vector3d::Zero();
    for (const std::size_t j : idx)
    {
      mean += source[j];
    }
    mean /= double(k);
    Eigen::Matrix3d scatter = Eigen::Matrix3d::Zero();
    for (const std::size_t j : idx)
    {
      scatter += (source[j] - mean) * (source[j] - mean).transpose();
    }
    const Eigen::SelfAdjointEigenSolver<Eigen::Matrix3d> tangent(scatter);
    const Eigen::Vector3d e1 = tangent.eigenvectors().col(2), e2 = tangent.eigenvectors().col(1);
    const double h2 = std::max(d2.back(), 1e-300);
    Eigen::Matrix3d A = Eigen::Matrix3d::Zero();
    Eigen::Matrix3d B = Eigen::Matrix3d::Zero(); // rows: 1, u, v; columns: x, y, z of the map
    for (std::size_t m = 0; m < k; ++m)
    {
      const Eigen::Vector3d d = source[idx[m]] - at[i];
      const Eigen::Vector3d basis(1.0, d.dot(e1), d.dot(e2));
      const double w = std::exp(-d2[m] / h2);
      A += w * basis * basis.transpose();
      B += w * basis * Eigen::Vector3d(&positions[3 * idx[m]]).transpose();
    }
    A.diagonal().tail<2>().array() += 1e-9 * h2 * (A(0, 0) + 1e-300);
    Eigen::Vector3d y = A.ldlt().solve(B).row(0).transpose(); // the fit at u = v = 0: at[i] itself
    if (!y.allFinite())
    {
      y = Eigen::Vector3d(&positions[3 * idx[0]]);
    }
    double dd;
    const std::size_t j = target.nearest(y, dd);
    const Eigen::Vector3d nt = target.normals[j];
    composed[i] = y - (y - target.points[j]).dot(nt) * nt;
  }
  return composed;
}

bool mirrorSource(const Points& source, const TargetSurface& target, const RegistrationOptions& options,
  RegistrationResult& result, double& fit)
{
  const std::size_t n = source.size();
  fit = std::numeric_limits<double>::infinity();
  if (n < 16 || result.positions.size() != 3 * n)
  {
    return false;
  }
  Eigen::Vector3d c = Eigen::Vector3d::Zero();
  for (const auto& p : source)
  {
    c += p / double(n);
  }
  Eigen::Matrix3d cov = Eigen::Matrix3d::Zero();
  for (const auto& p : source)
  {
    cov += (p - c) * (p - c).transpose();
  }
  const Eigen::SelfAdjointEigenSolver<Eigen::Matrix3d> axes(cov);
  const PointIndex index(source);
  std::vector<std::size_t> idx;
  std::vector<double> d2;
  double spacing = 0.0;
  for (const auto& p : source)
  {
    index.nearest(p, 2, idx, d2);
    spacing += std::sqrt(d2.back()) / double(n);
  }
  // Each principal plane through the centroid, refined as a symmetry plane: the plane that bisects
  // every point and its mirror image's nearest source point (its normal the mean of their differences,
  // its centre the mean of their midpoints); the best refined plane is the source's mirror.
  Points best;
  for (int k = 0; k < 3; ++k)
  {
    Eigen::Vector3d normal = axes.eigenvectors().col(k), centre = c;
    Points mirrored(n);
    double off = 0.0;
    for (int iteration = 0; iteration <= MirrorIterations; ++iteration)
    {
      Eigen::Vector3d direction = Eigen::Vector3d::Zero(), middle = Eigen::Vector3d::Zero();
      off = 0.0;
      for (std::size_t i = 0; i < n; ++i)
      {
        mirrored[i] = source[i] - 2.0 * (source[i] - centre).dot(normal) * normal;
        index.nearest(mirrored[i], 1, idx, d2);
        off += std::sqrt(d2[0]) / double(n);
        const Eigen::Vector3d d = source[i] - source[idx[0]];
        direction += d.dot(normal) >= 0.0 ? d : Eigen::Vector3d(-d);
        middle += 0.5 * (source[i] + source[idx[0]]) / double(n);
      }
      if (iteration == MirrorIterations || !(direction.norm() > 0.0))
      {
        break;
      }
      normal = direction.normalized();
      centre = middle;
    }
    if (off / std::max(spacing, 1e-300) < fit)
    {
      fit = off / std::max(spacing, 1e-300);
      best = std::move(mirrored);
    }
  }
  if (!(fit <= MirrorFit))
  {
    return false;
  }
  measureMap(source, readMapAt(source, index, result.positions, best, target), target, options, result);
  return true;
}

bool untwistSymmetricSource(const Points& source, const TargetSurface& target,
  const RegistrationOptions& options, RegistrationResult& result)
{
  const Eigen::Matrix3d& R = result.rotation;
  const double angle = std::acos(std::max(-1.0, std::min(1.0, 0.5 * (R.trace() - 1.0))));
  const std::size_t n = source.size();
  if (!(angle > UntwistAngle) || n < 16 || result.positions.size() != 3 * n)
  {
    return false;
  }
  const PointIndex index(source);
  // The turn about the placement's centre, inverted: where source point i must be read for the map
  // to carry no turn.
  Points at(n);
  double spacing = 0.0, off = 0.0;
  std::vector<std::size_t> idx;
  std::vector<double> d2;
  for (std::size_t i = 0; i < n; ++i)
  {
    at[i] = result.sourceCentre + R.transpose() * (source[i] - result.sourceCentre);
    index.nearest(source[i], 2, idx, d2);
    spacing += std::sqrt(d2.back());
    index.nearest(at[i], 1, idx, d2);
    off += std::sqrt(d2[0]);
  }
  if (!(off <= UntwistFit * spacing))
  {
    return false; // the turned source is not the source: its orientation is a property of its shape
  }
  measureMap(source, readMapAt(source, index, result.positions, at, target), target, options, result);
  result.rotation.setIdentity();
  return true;
}

Status registerSurfaces(const std::vector<double>& source, const std::vector<double>& sourceNormals,
  const std::vector<double>& target, const std::vector<double>& targetNormals,
  const RegistrationOptions& options, RegistrationResult& result, const ProgressCallback& progress)
{
  result = RegistrationResult();
  Status status;
  try
  {
    // Poses of one shape take their own, gentler anneal (RegistrationOptions::poseStiffnessStages).
    RegistrationOptions o = options;
    if (o.isometric)
    {
      o.stiffnessStages = o.poseStiffnessStages;
    }
    status = registerGuarded(source, sourceNormals, target, targetNormals, o, result, progress);
  }
  catch (const std::bad_alloc&)
  {
    status = Status::numerical("out of memory while registering: lower the number of nodes or decimate");
  }
  catch (const std::exception& e)
  {
    status = Status::numerical(std::string("internal error while registering: ") + e.what());
  }
  if (!status)
  {
    result = RegistrationResult();
  }
  return status;
}

} // namespace pointmorph
