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

/// The slope that scales velocity g (per unit time at the uniform timing) closest to the aim v.
double fitSlope(const std::vector<double>& g, const std::vector<double>& v)
{
  const double gg = dot(g, g);
  if (!(gg > 0.0) || !std::isfinite(gg))
  {
    return 1.0; // no motion there: any slope moves nothing
  }
  return std::min(MaxWarpSlope, std::max(0.0, dot(g, v) / gg));
}
} // namespace

std::vector<SegmentWarp> keyframeWarps(const std::vector<double>& durations,
  const std::vector<std::vector<double>>& startVelocity, const std::vector<std::vector<double>>& endVelocity)
{
  const std::size_t m = durations.size();
  std::vector<SegmentWarp> warps(m);
  if (m < 2 || startVelocity.size() != m || endVelocity.size() != m)
  {
    return warps;
  }
  // Interior keyframe j (between segments j - 1 and j): the velocities per unit time at the uniform
  // timing, and the parabola's tangent through the three keyframes as the aim.
  for (std::size_t j = 1; j < m; ++j)
  {
    const double dl = durations[j - 1], dr = durations[j];
    std::vector<double> gl = endVelocity[j - 1], gr = startVelocity[j];
    for (double& x : gl)
    {
      x /= dl;
    }
    for (double& x : gr)
    {
      x /= dr;
    }
    std::vector<double> aim(std::min(gl.size(), gr.size()));
    for (std::size_t i = 0; i < aim.size(); ++i)
    {
      aim[i] = (dr * gl[i] + dl * gr[i]) / (dl + dr);
    }
    double end = fitSlope(gl, aim), start = fitSlope(gr, aim);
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

} // namespace pointmorph
