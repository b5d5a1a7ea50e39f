// PointMorph Core, Morph: the timing of a keyframe series (the Physical Temporal Interpolator).
//
// A series of K keyframes at times tau_0 < ... < tau_K-1 is morphed segment by segment: segment k is the
// two-shape morph from keyframe k to keyframe k+1, its own MorphPlan, exact at both ends. Played in
// uniform time, each segment's motion starts and stops with its own speed, so the motion jumps at every
// keyframe (a strip bent by 0, 100 and 120 degrees at tau = 0, 1, 2 turns at 100 degrees per unit
// time, then at 20). Each segment is therefore played through a warp s = w(u) of its local time
// u = (tau - tau_k) / (tau_k+1 - tau_k): a cubic with w(0) = 0, w(1) = 1 and end slopes chosen so that
// the velocity is continuous at the keyframes (keyframeWarps).
//
// Why a warp of each segment's time and not a spline of the shell's forms over all keyframes: every
// frame then is a frame of a two-shape morph (the segment's physical path, its exact ends and
// endpoint checks, its caches), and the series needs no new solver. The velocity is exactly
// continuous where the motions before and after a keyframe are alike in direction (a bend that goes
// on bending, a gait cycle sampled finely): the warp only changes speeds. Where they differ (a joint
// that stops while another starts), a speed can be matched but not a direction; the slopes are then
// the least-squares match, and where the motion reverses the series comes to rest at the keyframe
// (slope 0), which is C1 as well. A spline of the forms would turn directions smoothly too, at the cost
// of a continuation over the whole series.
#pragma once

#include <array>
#include <cstddef>
#include <vector>

namespace pointmorph
{

/// One segment's time warp: the cubic Hermite w(u) on [0, 1] with w(0) = 0, w(1) = 1, w'(0) = start
/// and w'(1) = end.
struct SegmentWarp
{
  double start = 1.0;
  double end = 1.0;
  /// s = w(u), u clamped to [0, 1].
  double at(double u) const;
  /// dw/du.
  double rate(double u) const;
};

/// The warps of the K - 1 segments of a series.
/// durations: tau_k+1 - tau_k of each segment (positive).
/// startVelocity, endVelocity: per segment, d positions / d s of its path at s = 0 and s = 1 (3n values,
/// the same n for all; per unit of the segment's own parameter s, not of time).
/// At an interior keyframe the velocity aimed at is the parabolic (Bessel) tangent of the neighbouring
/// segments' mean velocities, weighted by the other segment's duration; each side's slope is the
/// least-squares fit of its own velocity to it, clamped to [0, 3] (a slope above 3 makes the cubic
/// overshoot 1). The series' ends take the natural condition (w'' = 0 there), and a warp whose slopes
/// would make it non-monotone is scaled as Fritsch and Carlson do (start^2 + end^2 <= 9). A single
/// segment keeps the uniform time (both slopes 1).
std::vector<SegmentWarp> keyframeWarps(const std::vector<double>& durations,
  const std::vector<std::vector<double>>& startVelocity, const std::vector<std::vector<double>>& endVelocity);

/// The same from the velocities' inner products, for a series whose points are spread over processes
/// (each sums its own points' products, and every process gets the same warps from the global sums).
/// products[j - 1], for interior keyframe j: (e.e, e.s, s.s) with e the end velocity of segment j - 1 and
/// s the start velocity of segment j (per unit of each segment's own parameter, as above).
std::vector<SegmentWarp> keyframeWarpsFromProducts(
  const std::vector<double>& durations, const std::vector<std::array<double, 3>>& products);

/// Slopes above this make a cubic warp overshoot: keyframeWarps keeps start^2 + end^2 <= MaxWarpSlope^2.
constexpr double MaxWarpSlope = 3.0;

} // namespace pointmorph
