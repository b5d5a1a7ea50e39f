// Shared helpers of the hard-case tests: run a morph to t = 1 and t = 0.5, check finiteness.
#pragma once

#include "MorphPlan.h"
#include "Shapes.h"

#include <algorithm>
#include <cmath>
#include <memory>
#include <vector>

namespace morphtesting
{

struct Morph
{
  pointmorph::Status status;
  std::unique_ptr<pointmorph::MorphPlan> plan;
  pointmorph::Frame end, mid;
};

/// Build, set the solver options and the target, compute t = 1 and t = 0.5 (stops at the first error).
inline Morph runMorph(const shapes::Points& src, const shapes::Points& tgt,
  const pointmorph::GeometryOptions& g = pointmorph::GeometryOptions(),
  const pointmorph::SolverOptions& s = pointmorph::SolverOptions())
{
  Morph m;
  m.plan = pointmorph::MorphPlan::build(src, g, m.status);
  if (!m.plan)
  {
    return m;
  }
  if ((m.status = m.plan->setSolverOptions(s)); !m.status)
  {
    return m;
  }
  if ((m.status = m.plan->setTarget(tgt)); !m.status)
  {
    return m;
  }
  if ((m.status = m.plan->frame(1.0, m.end)); !m.status)
  {
    return m;
  }
  m.status = m.plan->frame(0.5, m.mid);
  return m;
}

inline bool finite(const std::vector<double>& v)
{
  return std::all_of(v.begin(), v.end(), [](double x) { return std::isfinite(x); });
}

} // namespace morphtesting
