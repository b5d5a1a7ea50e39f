// PointMorph Core, Morph: the time warps of a keyframe series' segments (KeyframeTiming.h says why).
#include "Morph/KeyframeTiming.h"

#include <algorithm>
#include <cmath>

namespace pointmorph
{

double SegmentWarp::at(double u) const
{
  u = std::min(1.0, std::max(0.0, u));
  const double u2 = u * u, u3 = u2 * u;
  return (3.0 * u2 - 2.0 * u3) + start * (u3 - 2.0 * u2 + u) + end * (u3 - u2);
}

double SegmentWarp::rate(double u) const
{
  u = std::min(1.0, std::max(0.0, u));
  const double u2 = u * u;
  return (6.0 * u - 6.0 * u2) + start * (3.0 * u2 - 4.0 * u + 1.0) + end * (3.0 * u2 - 2.0 * u);
}

namespace
{
double dot(const std::vector<double>& a, const std::vector<double>& b)
{
  double s = 0.0;
  for (std::size_t i = 0; i < std::min(a.size(), b.size()); ++i)
  {
    s += a[i] * b[i];
  }
  return s;
}

/// The slope that scales a velocity g (per unit time at the uniform timing) closest to the aim v, from
/// g.v and g.g; 1 where g is zero (no motion: any slope moves nothing).
double fitSlope(double gv, double gg)
{
  if (!(gg > 0.0) || !std::isfinite(gg) || !std::isfinite(gv))
  {
    return 1.0;
  }
  return std::min(MaxWarpSlope, std::max(0.0, gv / gg));
}
} // namespace

std::vector<SegmentWarp> keyframeWarpsFromProducts(
  const std::vector<double>& durations, const std::vector<std::array<double, 3>>& products)
{
  const std::size_t m = durations.size();
  std::vector<SegmentWarp> warps(m);
  if (m < 2 || products.size() != m - 1)
  {
    return warps;
  }
  // Interior keyframe j (between segments j - 1 and j): with e, s the velocities per unit s and
  // dl, dr the durations, the velocities per unit time at the uniform timing are gl = e / dl and
  // gr = s / dr, and the parabola's tangent through the three keyframes, the aim, is
  // v = (dr gl + dl gr) / (dl + dr). Each slope is g.v / g.g.
  for (std::size_t j = 1; j < m; ++j)
  {
    const double dl = durations[j - 1], dr = durations[j];
    const double ee = products[j - 1][0], es = products[j - 1][1], ss = products[j - 1][2];
    const double glgl = ee / (dl * dl), grgr = ss / (dr * dr), glgr = es / (dl * dr);
    const double glv = (dr * glgl + dl * glgr) / (dl + dr), grv = (dr * glgr + dl * grgr) / (dl + dr);
    double end = fitSlope(glv, glgl), start = fitSlope(grv, grgr);
    if (end == 0.0 || start == 0.0)
    {
      end = start = 0.0; // one side moves against the aim (the motion reverses): rest at the keyframe
    }
    warps[j - 1].end = end;
    warps[j].start = start;
  }
  // The ends of the series: w'' = 0 there (the natural cubic's end).
  warps.front().start = 0.5 * (3.0 - warps.front().end);
  warps.back().end = 0.5 * (3.0 - warps.back().start);
  for (SegmentWarp& w : warps)
  {
    const double r = std::hypot(w.start, w.end);
    if (r > MaxWarpSlope)
    {
      w.start *= MaxWarpSlope / r;
      w.end *= MaxWarpSlope / r;
    }
  }
  return warps;
}

std::vector<SegmentWarp> keyframeWarps(const std::vector<double>& durations,
  const std::vector<std::vector<double>>& startVelocity, const std::vector<std::vector<double>>& endVelocity)
{
  const std::size_t m = durations.size();
  if (m < 2 || startVelocity.size() != m || endVelocity.size() != m)
  {
    return std::vector<SegmentWarp>(m);
  }
  std::vector<std::array<double, 3>> products;
  for (std::size_t j = 1; j < m; ++j)
  {
    const std::vector<double>&e = endVelocity[j - 1], &s = startVelocity[j];
    products.push_back({ dot(e, e), dot(e, s), dot(s, s) });
  }
  return keyframeWarpsFromProducts(durations, products);
}

} // namespace pointmorph
