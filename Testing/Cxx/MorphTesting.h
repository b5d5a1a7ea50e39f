// Shared helpers of the Core tests: run a morph to t = 1 and t = 0.5, check finiteness, the round-off
// floor of a converged endpoint, and real-data tests that skip locally but fail under CI.
#pragma once

#include "MorphPlan.h"
#include "Shapes.h"

#include <gtest/gtest.h>

#include <algorithm>
#include <cmath>
#include <cstdlib>
#include <cstring>
#include <memory>
#include <vector>

namespace morphtesting
{

/// Bound on a converged endpoint (t = 1 against the target, RMS or max, as a fraction of the bounding-box
/// diagonal). The last step iterates until its update is below 1e-6 of the diagonal (FinalTolerance), and
/// Gauss-Newton converges quadratically there: t = 1 lands at 1e-17 .. 1e-13 (measured on every test pair).
/// 1e-12 is the round-off floor with room for another summation order (BLAS, compiler, CHOLMOD version), and
/// still fails an endpoint that is 1e-9 of the diagonal off.
constexpr double ConvergedEndpoint = 1e-12;

/// True when the environment says this is a CI run (CI set, and not "0" or "false").
inline bool inContinuousIntegration()
{
  const char* ci = std::getenv("CI");
  return ci && *ci && std::strcmp(ci, "0") != 0 && std::strcmp(ci, "false") != 0;
}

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

/// In a test body: when `found` is false (a real mesh of ../shared/data could not be read), skip the test
/// locally, but fail it under CI=true, where a missing data set must not pass as a green run.
#define POINTMORPH_REQUIRE_DATA(found, what)                                                                 \
  if (!(found))                                                                                              \
  {                                                                                                          \
    if (morphtesting::inContinuousIntegration())                                                             \
    {                                                                                                        \
      FAIL() << what << " not found in " << shapes::dataDirectory() << " (CI is set: a data test must run)"; \
    }                                                                                                        \
    GTEST_SKIP() << what << " not found in " << shapes::dataDirectory();                                     \
  }
