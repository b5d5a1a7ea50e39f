// PointMorph Core: registration of a source surface onto a target sampled independently (issue 11), so
// that the morph can run between two surfaces that share no vertex order.
//
// Stages, one file each:
//   Registration.cpp          validation, the orchestration, the result's measures (distance, coverage)
//   RegistrationRigid.cpp     the rigid start: principal-axis candidates + similarity scale + rigid ICP
//   RegistrationNonrigid.cpp  thin-shell regularised non-rigid ICP (stiffness annealed, Gauss-Newton)
//   RegistrationFolds.cpp     folds of the output smoothed out on the target
//   RegistrationTarget.h/.cpp the target surface: kd-tree, normals, closest points
#pragma once

#include "Status.h"

#include <Eigen/Core>

#include <algorithm>
#include <cmath>
#include <cstddef>
#include <utility>
#include <vector>

namespace pointmorph
{

/// Parameters of registerSurfaces. The defaults are the ones the tests and the benchmark measure.
struct RegistrationOptions
{
  /// Pairs (source point id, target point id) that must land on each other: strong point-to-point
  /// terms, and (three or more) a rigid-start candidate of their own. Ids unique on each side.
  std::vector<std::pair<long long, long long>> landmarks;
  /// Simulation nodes of the shell regulariser (0 = all points up to 1024, else 1024 clustered).
  std::size_t numberOfNodes = 0;
  /// Stiffness annealing (Amberg et al. 2007): the shell's weight goes geometrically from
  /// stiffnessStart to stiffnessEnd over stiffnessStages stages (membrane alpha = stiffness x diagonal^2
  /// against a data term of area x distance^2), each with iterationsPerStage Gauss-Newton iterations.
  double stiffnessStart = 1.0;
  double stiffnessEnd = 1e-4;
  int stiffnessStages = 7;
  int iterationsPerStage = 3;
  /// stiffnessStages for poses of one shape (isometric), in place of stiffnessStages: a gentler anneal.
  /// Measured with PosesOfOneShape and ScaleFromArea (docs/Correspondence.md): 10 stages against 7,
  /// horse-01 over four frames 1.0-2.6% against 1.3-4.2% of the diagonal, cat-01 4.8% against 15.2%
  /// where 7 lose a leg, cat-05 5.3% against 7.3%, the SMPL pair alike; on different shapes (a sphere onto
  /// the bunny) more stages left more folds (normals agree 98.8% against 99.2%), so the default keeps 7.
  int poseStiffnessStages = 10;
  /// Shell thickness over the diagonal: sets bending against membrane (beta = alpha h^2 / 12).
  double thickness = 0.05;
  /// Weight of the point-to-point part of the data term against its point-to-plane part.
  double pointToPoint = 0.1;
  /// Weight of the symmetric term (each target point pulls its nearest output point) against the data term.
  double symmetricWeight = 2.0;
  /// Its weight at the last stage (geometric in between, as the stiffness).
  double symmetricWeightEnd = 0.5;
  /// Weight of each landmark pair (in units of the source's total area).
  double landmarkWeight = 0.05;
  /// Matches whose normals differ by more than this angle (degrees) are rejected.
  double rejectAngle = 60.0;
  /// Matches farther than this many times the median match distance are rejected (and at least
  /// 1% of the diagonal is always kept).
  double rejectDistance = 3.0;
  /// Rigid point-to-plane ICP iterations per rigid-start candidate.
  int rigidIterations = 8;
  /// The two surfaces are poses of one shape (near-isometric): the rigid start's scale is the ratio of
  /// the areas, held fixed, instead of ICP's (which shrinks an articulated source into the target:
  /// cat-reference -> cat-01 0.63 against 0.97). For different shapes (a sphere onto a cow) leave it off:
  /// there the spread-matching scale of the moments and ICP is the better start.
  bool scaleFromArea = false;
  /// The two surfaces are poses of one shape (near-isometric): after the first non-rigid pass, a second
  /// one whose rest shape is the source at the ratio of the areas (not ICP's scale, which shrinks an
  /// articulated source), placed onto the first pass by Kabsch, with the first pass's points as guides.
  bool isometric = false;
  /// The spectral start (docs/Correspondence.md): Laplace-Beltrami eigenfunctions of both surfaces and a
  /// ZoomOut functional map (Melzer et al. 2019) from the rigid start's closest-point map; its pointwise map
  /// on spectralSamples source points guides the non-rigid stage. For poses of one shape (near-isometric).
  bool spectralStart = false;
  int spectralSize = 60;              ///< eigenfunctions per side (ZoomOut's last band)
  int spectralStartSize = 20;         ///< ZoomOut's first band
  int spectralStep = 2;               ///< ZoomOut's step between bands
  std::size_t spectralSamples = 2000; ///< source points ZoomOut maps (1.5 x as many target points)
  /// Weight of the spectral guides in all (units of the source's area), annealed to guideWeightEnd.
  double guideWeight = 1.0;
  double guideWeightEnd = 0.01;
  /// Stages at stiffnessEnd without the guides after a guided pass (the second pass for poses of one
  /// shape): its error still falls at the last stage (cat-01: 2.76% -> 2.62% with 3).
  int settleStages = 3;
  /// Sweeps of the fold removal after the non-rigid stage (docs/Correspondence.md): points whose normal
  /// faces against the target's, with two rings of neighbours, smoothed on the target surface. 0: off.
  /// Needs oriented normals on both sides.
  int untangleIterations = 10;
  /// The global choice: this many placements are each carried through the registration's first pass, and the
  /// map that folds and stretches the surface least wins (foldedPoints / n + mapStretchMedian): first
  /// the intrinsic placement (intrinsicStart), then the best rigid-start candidates (distinct placements,
  /// by their rigid residual). The rigid residual alone cannot tell a horse's head from its tail. With
  /// landmarks their own fit decides and one is carried. 1: the intrinsic placement alone (the rigid
  /// residual's choice without it). Each candidate costs a non-rigid pass.
  int globalCandidates = 4;
  /// The intrinsic placement (docs/Correspondence.md): wave kernel signatures of both surfaces matched
  /// and a similarity fitted to the matches by RANSAC, refined by ICP at the areas' scale, and carried
  /// first among the globalCandidates. Without landmarks only. Measured: horse-01, which no
  /// principal-axis placement brings to the right map (47.9% of the diagonal off), 2.5%.
  bool intrinsicStart = true;
  /// The reach pass (docs/Correspondence.md, "Protrusions"): after the global choice, this many stages at
  /// stiffnessEnd whose rest shape follows the output (set to it before every stage), pulled only by the
  /// target samples farther from the output than ReachFarPull times their median distance: horns, ears
  /// and legs that the first rest shape could not stretch into. Its map is kept where it lowers the far
  /// tail (targetToOutput99) to at most ReachGain of what it was, and otherwise dropped. Not for poses of
  /// one shape (isometric), whose target has no part the source lacks. 0: off.
  int reachStages = 4;
  /// Skip the rigid start (the source is already placed roughly on the target).
  bool skipRigidStart = false;
  /// The map composed with the source's mirror symmetry (the filter's Symmetric Flip): for a source whose
  /// left and right are mirror images, a map that came out with them swapped (the left leg on the
  /// target's right leg) is swapped back: output point i becomes the map's value at the mirror image of
  /// source point i. The mirror plane: each of the three through the source's centroid, normal to a
  /// principal axis, refined to bisect the points and their mirror images' nearest points; the one whose
  /// mirror image of the source lies closest to it. A source whose mirror image
  /// lies farther than MirrorFit of its point spacing from it on average has none (an error).
  bool mirrorMap = false;
  /// Radius (over the target's diagonal) within which a target point counts as covered.
  double coverageRadius = 0.02;
};

/// What registerSurfaces measured on the way.
struct RegistrationResult
{
  std::vector<double> positions;          ///< 3n: where each source point lands on the target
  std::vector<double> targetDistance;     ///< n: distance of each output point to the target surface
  std::vector<long long> nearestTargetId; ///< n: the target point nearest each output point
  double meanResidual = 0.0;              ///< mean targetDistance over the target's diagonal
  double targetCoverage = 0.0;            ///< fraction of target points within coverageRadius of the output
  double meanTargetToOutput = 0.0;        ///< mean distance target point -> output over the target diagonal
  Eigen::Matrix3d rotation = Eigen::Matrix3d::Identity(); ///< the rigid start: x -> scale R (x - c) + t
  double scale = 1.0;
  Eigen::Vector3d sourceCentre = Eigen::Vector3d::Zero(), translation = Eigen::Vector3d::Zero();
  double rigidResidual = 0.0;   ///< robust residual of the chosen rigid candidate (over the diagonal)
  int rigidCandidates = 0;      ///< rigid-start candidates tried
  std::size_t nodes = 0;        ///< simulation nodes of the shell regulariser
  int factorizations = 0;       ///< Gauss-Newton factorisations of the non-rigid stage
  std::size_t guides = 0;       ///< guides of the second non-rigid pass (0: one pass)
  std::size_t foldedPoints = 0; ///< output points found facing against the target (then smoothed out)
  std::vector<std::pair<std::size_t, std::size_t>> spectralMap; ///< ZoomOut's pairs (source id, target id)
  /// The far tail of the coverage: the 99th percentile and the largest target point -> output distance,
  /// over the target's diagonal. A missing horn or tail is a few percent of the points: invisible in the
  /// mean and in targetCoverage, plain here.
  double targetToOutput99 = 0.0, targetToOutputMax = 0.0;
  /// n: the map's local stretch at each source point, the mean |ln(l_out / l_source) - ln s| over the
  /// edges to its MapStretchNeighbours nearest source points (s: the median ratio, the map's scale); and
  /// its median over the points.
  std::vector<double> mapStretch;
  double mapStretchMedian = 0.0;
  int globalCandidates = 0; ///< rigid candidates carried through the registration (the global choice)
  int globalChoice = 0;     ///< which of them won (0: the first: the intrinsic placement, if tried)
  /// The intrinsic placement's share of source samples whose signature match agrees with it (0: not tried).
  double intrinsicAgreement = 0.0;
  /// Whether the reach pass's map was kept (RegistrationOptions::reachStages), and the far tail and the
  /// median stretch of the map before it (what implausibility judges).
  bool reached = false;
  double targetToOutput99BeforeReach = 0.0, mapStretchMedianBeforeReach = 0.0;
};

/// RegistrationOptions::mirrorMap: the largest mean distance (in point spacings) of a source's mirror
/// image from the source for which the source counts as mirror-symmetric (measured: the SMPL man 0.46,
/// the bunny 1.58).
constexpr double MirrorFit = 1.0;
/// The reach pass (RegistrationOptions::reachStages): the target samples farther from the output than this
/// multiple of their median distance pull it; the pass is kept where it lowers the far tail to at most
/// ReachGain of what it was. Measured (docs/Correspondence.md, "Protrusions").
constexpr double ReachFarPull = 1.5;
constexpr double ReachGain = 0.8;
/// Refinements of each candidate mirror plane (RegistrationOptions::mirrorMap).
constexpr int MirrorIterations = 8;

/// The map's local stretch is measured over this many nearest source points (RegistrationResult).
constexpr int MapStretchNeighbours = 8;
/// Where a registration is implausible, measured (docs/Correspondence.md, "When the map is wrong"): the
/// target resampled at 9000 points, in its own frame and turned at random, without landmarks, on every
/// pose pair of ../shared/data (Testing/Python/TestCorrespondenceWarnings.py). The maps off by more than
/// 5% of the diagonal on average (horse-01, -03, cat-01, -05, -07: 5.9% to 48%) left 1.77% to 8.4% of the
/// diagonal as the 99th percentile of the target -> output distance (the far tail) and a median map
/// stretch of 0.27 to 0.33; the maps within 2.1% (horse-08, the SMPL pair) 0.85% to 1.57% and 0.08 to
/// 0.17. A far tail above ImplausibleFarTail says a part of the target was not reached, for any pair. The
/// stretch alone does not judge a map: between different shapes it stretches by nature (sphere -> spot
/// 0.24, -> armadillo 0.25); with the far tail it does: implausible where
/// sqrt(farTail / ImplausibleFarTail x stretch / ImplausibleStretch) > 1 (horse-03 turned: 1.77% and
/// 0.266, 1.09; horse-08: 1.57% and 0.170, 0.82; the SMPL pair 0.43).
constexpr double ImplausibleFarTail = 0.018;
constexpr double ImplausibleStretch = 0.22;
/// The far tail and the stretch together (above 1: implausible; see ImplausibleFarTail), of the map before
/// the reach pass where that pass's map was kept: it stretches a map into what it left uncovered, which
/// would hide the far tail of a misplaced part (cat-05: 1.87% -> 1.43%, its stretch 0.253 -> 0.294).
inline double implausibility(const RegistrationResult& r)
{
  const double farTail = r.reached ? r.targetToOutput99BeforeReach : r.targetToOutput99;
  const double stretch = r.reached ? r.mapStretchMedianBeforeReach : r.mapStretchMedian;
  return std::sqrt(std::max(0.0, farTail / ImplausibleFarTail * stretch / ImplausibleStretch));
}

/**
 * Register the source (3n doubles) onto the target (3m doubles, any count and order): a rigid start
 * that survives any rotation, then a non-rigid registration regularised by the morph's thin-shell energy
 * with the (rigidly placed) source as rest shape, then each point projected onto the target's tangent
 * plane. Normals (3n / 3m, need not be unit, may be empty) sharpen the normal-angle rejection; without
 * them the test is unsigned. Returns an error Status (result left empty) on bad input: empty or
 * non-finite points, fewer target points than needed, normals of the wrong length, landmark ids out of
 * range or repeated. Honours progress (fraction, stage) and its abort.
 */
Status registerSurfaces(const std::vector<double>& source, const std::vector<double>& sourceNormals,
  const std::vector<double>& target, const std::vector<double>& targetNormals,
  const RegistrationOptions& options, RegistrationResult& result, const ProgressCallback& progress = {});

} // namespace pointmorph
