// PointMorph Core, private: the pieces registerSurfaces is made of (Registration.h lists the files).
// Not installed; included by the Registration*.cpp files only.
#pragma once

#include "Shell/ShellModel.h"
#include "Geometry/Neighborhoods.h"
#include "Registration.h"
#include "Geometry/Validation.h"

#include <Eigen/Core>

#include <cstddef>
#include <memory>
#include <vector>

namespace pointmorph
{

/**
 * @class TargetSurface
 * @brief The target as a point-sampled surface: kd-tree, unit normals (given, or PCA of 10 neighbours
 * and then unoriented), the local sample spacing, and the distance of a point to the surface.
 */
struct TargetSurface
{
  Points points;
  Points normals;              // unit
  bool oriented = false;       // the normals were given (their sign means something)
  std::vector<double> spacing; // per point: half the distance to its 6th neighbour
  double diagonal = 0.0;
  std::unique_ptr<PointIndex> index;

  /// Nearest target point to p and its squared distance.
  std::size_t nearest(const Eigen::Vector3d& p, double& squaredDistance) const;
  /// Distance of p to the surface near target point j: the normal offset, plus whatever tangential
  /// offset exceeds the local spacing (a point beyond a sample's footprint is not on the surface).
  double distance(const Eigen::Vector3d& p, std::size_t j) const;
};

/// Build the target surface; normals may be empty (estimated) or 3m values.
Status makeTargetSurface(const Points& points, const std::vector<double>& normals, TargetSurface& out);

/// Unit normals of a point set by PCA of its k nearest neighbours (unoriented).
Points estimateNormals(const Points& points, const PointIndex& index, int k);

/// The share [lo, hi] of a stage's progress: a callback that reports fraction f of it as lo + (hi - lo) f
/// of the whole (progress is held by reference: it outlives the stage).
inline ProgressCallback progressShare(const ProgressCallback& progress, double lo, double hi)
{
  return
    [&progress, lo, hi](double f, const char* stage) { return report(progress, lo + (hi - lo) * f, stage); };
}

/// x -> scale R (x - centre) + translation.
struct Similarity
{
  Eigen::Matrix3d rotation = Eigen::Matrix3d::Identity();
  double scale = 1.0;
  Eigen::Vector3d centre = Eigen::Vector3d::Zero();
  Eigen::Vector3d translation = Eigen::Vector3d::Zero();
  Eigen::Vector3d apply(const Eigen::Vector3d& x) const
  {
    return scale * (rotation * (x - centre)) + translation;
  }
};

/// Landmarks resolved to indices (source point, target point).
struct LandmarkPair
{
  std::size_t source = 0;
  std::size_t target = 0;
};

/// A soft pull of a source point toward a place (the non-rigid stage's guides).
struct Guide
{
  std::size_t source = 0;
  Eigen::Vector3d place = Eigen::Vector3d::Zero();
};

/// A number proportional to the area of a point-sampled surface, whatever its sampling (the same
/// constant for any two sets: their ratio is the ratio of the areas). RegistrationRigid.cpp.
double sampledArea(const Points& points);

/// The rigid start (RegistrationRigid.cpp): candidates from the principal axes (sign flips with det +1,
/// permutations where eigenvalues are close), the landmarks' Kabsch fit (three or more), scale from the
/// second moments, each refined by rigid point-to-plane ICP; the lowest symmetric trimmed residual wins.
/// ranked: the best candidates, at most options.globalCandidates placements that differ by more than
/// DistinctPlacement, by their residual (the lowest first); residual: the first one's.
/// first: placements from elsewhere (the intrinsic placement) refined alike and ranked before the rest.
Status rigidStart(const Points& source, const TargetSurface& target,
  const std::vector<LandmarkPair>& landmarks, const RegistrationOptions& options,
  const std::vector<Similarity>& first, std::vector<Similarity>& ranked, double& residual, int& candidates,
  const ProgressCallback& progress);

/// Neighbours of each point for its local Voronoi cell in the point-cloud Laplacian (the spectral start,
/// the intrinsic placement).
constexpr int LaplacianNeighbours = 16;

/// The intrinsic placement (RegistrationIntrinsic.cpp): wave kernel signatures of both sides matched,
/// a similarity fitted to the matches by RANSAC. agreement: the share of the source samples whose match
/// agrees with it. sourceNormals: oriented, or empty.
Status intrinsicPlacement(const Points& source, const Points& sourceNormals, const TargetSurface& target,
  Similarity& placement, double& agreement, const ProgressCallback& progress);
/// Rigid candidates closer than this (radians) are one placement (rigidStart).
constexpr double DistinctPlacement = 0.5;

/// The spectral start (RegistrationSpectral.cpp): Laplace-Beltrami eigenfunctions of both sides, ZoomOut
/// from the closest-point map of the placed source, and its pointwise map on spectralSamples source
/// points as guides (source point, target point) for the non-rigid stage.
Status spectralStart(const Points& placed, const Points& placedNormals, const Points& initial,
  const TargetSurface& target, const RegistrationOptions& options, std::vector<Guide>& guides,
  std::vector<std::pair<std::size_t, std::size_t>>& pairs, const ProgressCallback& progress);

/// How a non-rigid pass treats its rest shape and its symmetric pulls (the reach pass's differ).
struct PassKind
{
  /// The rest forms follow the shape: before every stage they become the current ones, so that the
  /// shell resists that stage's change alone, and a protrusion can grow past what one rest shape allows.
  bool restFollows = false;
  /// Only target samples farther from the output than this multiple of their median distance pull it
  /// (0: every sample), so that the covered surface is left where it is.
  double farPull = 0.0;
};

/// The non-rigid stage (RegistrationNonrigid.cpp): moves `placed` (the rigidly placed source, also the
/// shell's rest shape) onto the target; out gets every source point's registered position, outNormals its
/// normal there oriented as placedNormals (zero without them). Guides (may be empty) pull their source
/// point toward their target point with the weight guideWeight .. guideWeightEnd.
Status nonrigidRegistration(const Points& placed, const Points& placedNormals, const TargetSurface& target,
  const std::vector<LandmarkPair>& landmarks, const std::vector<Guide>& guides,
  const RegistrationOptions& options, Points& out, Points& outNormals, std::size_t& nodes,
  int& factorizations, const ProgressCallback& progress, const PassKind& kind = {});

/// Folds of the output smoothed out (RegistrationFolds.cpp): the points whose oriented normal faces
/// against the target's, and two rings of the source's neighbours around them, are moved to their
/// neighbours' mean and back onto the target, `iterations` times. folded: the points found facing against.
/// Does nothing without oriented normals (outNormals zero, or the target's estimated).
Status untangleFolds(const Points& rest, const Points& outNormals, const TargetSurface& target,
  const RegistrationOptions& options, Points& out, std::size_t& folded, const ProgressCallback& progress);

/// Bounding-box diagonal.
double boundingDiagonal(const Points& points);

/// The map's local stretch (Registration.cpp): result.mapStretch and mapStretchMedian from the source
/// points and where they landed.
void measureMapStretch(const Points& source, const Points& output, RegistrationResult& result);
/// Every measure of a map (Registration.cpp): distances and nearest ids to the target, coverage and its
/// far tail, the stretch; copies the output positions into result.
void measureMap(const Points& source, const Points& registered, const TargetSurface& target,
  const RegistrationOptions& options, RegistrationResult& result);
/// A source that its placement's rotation maps onto itself (a sphere: its rotation is not a property
/// of its shape, and ICP turns it freely, by which sample lands where) gets the map composed with the
/// inverse turn: output point i becomes the map's value where the turn takes source point i, read by
/// inverse-distance weights from the nearest source points. The image is the same surface; the morph
/// then has no turn to interpolate that the shapes did not ask for. Measured on a 96 x 96 sphere ->
/// spot: the body turned 117 degrees over the path. A source the turn does not map onto itself (its
/// turned points farther than UntwistFit of its point spacing from it, on average) keeps its map.
/// Returns whether it composed.
/// RegistrationOptions::mirrorMap (Registration.cpp): the map composed with the source's mirror
/// symmetry; false (the map unchanged) where the source has none. fit: the mean distance of the best
/// mirror image from the source, in point spacings.
bool mirrorSource(const Points& source, const TargetSurface& target, const RegistrationOptions& options,
  RegistrationResult& result, double& fit);
/// The map read at points on the source surface (Registration.cpp, readMapAt says how).
Points readMapAt(const Points& source, const PointIndex& index, const std::vector<double>& positions,
  const Points& at, const TargetSurface& target);
bool untwistSymmetricSource(const Points& source, const TargetSurface& target,
  const RegistrationOptions& options, RegistrationResult& result);
constexpr double UntwistFit = 1.0;
/// Turns below this (radians) are left alone.
constexpr double UntwistAngle = 0.05;

} // namespace pointmorph
