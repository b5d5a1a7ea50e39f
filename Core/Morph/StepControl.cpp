// PointMorph Core, stage 4b (experimental): continuation steps by need (SolverOptions::tolerance > 0).
// Each step converged, each Hermite segment's interpolation error estimated at its midpoint, the step
// length from the error's fourth-order law. docs/Design.md section 2 says what it reaches and where it
// does not hold yet (articulated poses).
#include "Morph/MorphPlanImpl.h"

#include <cmath>
#include <limits>

namespace pointmorph
{

namespace
{
// Gauss-Newton iterations a step may take to converge before it is retried shorter, and the shortest
// step (as a fraction of the path) before the continuation gives up.
constexpr int MaxStepIterations = 8;
constexpr double MinAdaptiveStep = 1e-4;
} // namespace

// The interpolation error of the Hermite segment between states a (at ta) and b (at tb), estimated at
// its midpoint, where the cubic's error peaks: the size of one Gauss-Newton update at tm from the Hermite
// value x_h = (x_a + x_b) / 2 + (tb - ta) (v_a - v_b) / 8 (largest node update). It needs its own
// factorisation: a factor from a or b, rotated against x_h by up to the segment's turn, mixes the
// membrane and bending modes (alpha / beta ~ 1e5) and overestimated the bar's error 70-4000x.
Status MorphPlanImpl::estimateSegmentError(const StepState& a, const StepState& b, double ta, double tb,
  double& error, std::vector<Eigen::Vector3d>& mid)
{
  const double h = tb - ta, tm = 0.5 * (ta + tb);
  mid.resize(a.x.size());
  for (std::size_t I = 0; I < mid.size(); ++I)
  {
    mid[I] = 0.5 * (a.x[I] + b.x[I]) + 0.125 * h * (a.v[I] - b.v[I]);
  }
  return gaussNewtonStep(mid, tm, ta, false, nullptr, nullptr, &error);
}

// Steps by need (SolverOptions::tolerance > 0). From the last accepted state at t, try t + dt: iterate
// Gauss-Newton to convergence (updates below a tenth of the tolerance; at t = 1 also below
// FinalTolerance), take the end tangent, estimate the segment's interpolation error at its midpoint, and
// accept the step if that is within the tolerance. The next dt scales with (tolerance / error)^(1/4),
// the order of the cubic Hermite error, within [1/5, 2] of the last. A step that does not converge or
// diverges is retried at a quarter of its length. The first try is the whole path: a small deformation
// takes one step.
Status MorphPlanImpl::computeAdaptiveStates(const ProgressCallback& progress)
{
  // The automatic model leaves the steps their share of the tolerance (the nodes take the rest).
  const double share = plan.geometry.placement == NodePlacement::Automatic ? 1.0 - AutomaticNodeShare : 1.0;
  const double tol = share * solver.tolerance * stats.diagonal;
  const double converged = 0.1 * tol;
  path.states.assign(1, StepState());
  path.states[0].x = plan.nodes0;
  path.times.assign(1, 0.0);
  path.segmentError.clear();
  path.midStates.clear();
  path.stateError.assign(1, 0.0);
  stats.continuationSteps = 0;
  stats.rejectedSteps = 0;
  double t = 0.0, dt = 1.0;
  int stalls = 0; // tries that did not converge
  // The automatic model's finer models start from the coarser one's path (ModelControl.cpp): its step
  // times and states, so that no step is rejected and each converges from close by; the first step that
  // is rejected all the same ends that.
  const std::vector<double>& seedTimes = automatic.seedTimes;
  bool seeded = automatic.choosing && seedTimes.size() > 1 && automatic.seedStates.size() == seedTimes.size();
  std::size_t seed = 1;
  if (seeded)
  {
    // The first step's tangent needs a factor at x(0); a seeded step's first factor is at its seed.
    std::vector<Eigen::Vector3d> x0 = plan.nodes0, at;
    std::shared_ptr<const Factorization> factor;
    double step0 = 0.0;
    if (Status s = gaussNewtonStep(x0, 0.0, 0.0, false, &factor, &at, &step0); !s)
    {
      return s;
    }
    if (Status s = tangent(at, *factor, path.states[0].v); !s)
    {
      return s;
    }
  }
  while (t < 1.0)
  {
    const double tn = seeded ? seedTimes[seed] : t + dt >= 1.0 - 1e-12 ? 1.0 : t + dt;
    if (seeded)
    {
      dt = tn - t;
    }
    const bool finalStep = tn == 1.0;
    const double limit = finalStep ? std::min(converged, FinalTolerance * stats.diagonal) : converged;
    const int maxIterations = MaxStepIterations + (finalStep ? MaxExtraFinalIterations : 0);
    StepState& from = path.states.back();
    StepState next;
    next.x = seeded ? automatic.seedStates[seed] : from.x;
    double step = std::numeric_limits<double>::infinity(), error = 0.0;
    std::vector<Eigen::Vector3d> mid;
    bool accepted = false;
    std::shared_ptr<const Factorization> factor;
    bool landed = false;
    for (int it = 0; it < maxIterations; ++it)
    {
      // The last step onto the known end where it lies downhill (Continuation.cpp, landOnTarget): this
      // iteration then assembles there for the end tangent, and its update is at round-off. The first
      // step's first iteration must assemble at x(0) for that state's tangent.
      if (finalStep && !landed && !(it == 0 && from.v.empty()))
      {
        landed = landOnTarget(next.x);
      }
      std::vector<Eigen::Vector3d> at;
      factor.reset(); // so that the factorisation reuses the scratch factor's storage
      const Status s = gaussNewtonStep(next.x, tn, t, false, &factor, &at, &step);
      if (s.code == Status::Code::Cancelled)
      {
        return s;
      }
      if (!s)
      {
        break; // diverged or singular from this start: a shorter step
      }
      if (it == 0 && from.v.empty())
      {
        if (Status st = tangent(at, *factor, from.v); !st)
        {
          return st;
        }
      }
      pollingFraction = t;
      if (!report(progress, t + dt * (it + 1.0) / maxIterations, "continuation"))
      {
        return Status::cancelled();
      }
      if (step <= limit)
      {
        if (Status st = tangent(at, *factor, next.v); !st)
        {
          return st;
        }
        factor.reset();
        if (Status st = estimateSegmentError(from, next, t, tn, error, mid); !st)
        {
          if (st.code == Status::Code::Cancelled)
          {
            return st;
          }
          error = std::numeric_limits<double>::infinity(); // the midpoint diverged: far too long a step
        }
        accepted = error <= tol;
        if (finalStep)
        {
          stats.iterationsAtEnd = it + 1;
        }
        break;
      }
    }
    factor.reset();
    if (!accepted)
    {
      seeded = false;
      ++stats.rejectedSteps;
      // Not converged: a quarter; converged but too coarse: from the error's fourth-order law.
      const bool converges = step <= limit;
      dt *= converges ? std::max(0.2, std::min(0.9, 0.9 * std::pow(tol / error, 0.25))) : 0.25;
      stalls += converges ? 0 : 1;
      if (automatic.choosing && stalls >= AutomaticStalls)
      {
        // The automatic model (ModelControl.cpp) takes the articulated model: on the poses where steps
        // stall, shorter steps stall as well (the update stays at the limit down to steps of 2e-4).
        return Status::numerical("the continuation does not converge to the path tolerance (a soft mode)");
      }
      if (dt < MinAdaptiveStep)
      {
        return Status::numerical(
          "the continuation needs steps below 1e-4 of the path to meet the path tolerance: "
          "raise the tolerance or Thickness, or check the correspondence");
      }
      continue;
    }
    path.states.push_back(std::move(next));
    path.times.push_back(tn);
    path.segmentError.push_back(error);
    path.stateError.push_back(step);
    path.midStates.push_back(std::move(mid));
    ++stats.continuationSteps;
    seed += seeded ? 1 : 0;
    dt *= error > 0.0 ? std::max(1.0, std::min(2.0, 0.9 * std::pow(tol / error, 0.25))) : 2.0;
    t = tn;
  }
  return Status::success();
}

} // namespace pointmorph
