// PointMorph Core, stage 4: the continuation. Gauss-Newton steps at t_k = k / N with the residual
// right-hand side, the path tangent dx/dt at each cached state from the factor already at hand, the
// end alignment, and the frame cache (the jets of every cached state and tangent).
#include "MorphPlanImpl.h"

#include "Parallel.h"

#include <Eigen/Dense>

#include <algorithm>
#include <cmath>
#include <limits>
#include <string>

namespace pointmorph
{

namespace
{
constexpr double FinalTolerance = 1e-6;
constexpr int MaxExtraFinalIterations = 20;
// Steps by need: Gauss-Newton iterations a step may take to converge before it is retried shorter, and the
// shortest step (as a fraction of the path) before the continuation gives up.
constexpr int MaxStepIterations = 8;
constexpr double MinAdaptiveStep = 1e-4;
// The frame cache (jets of every cached state and tangent, see cacheStateJets) is kept up to this size;
// larger plans evaluate frames from the node positions instead.
constexpr std::size_t FrameCacheBudgetBytes = std::size_t(256) << 20;
} // namespace

Status MorphPlanImpl::gaussNewtonStep(std::vector<Eigen::Vector3d>& x, double t, double tPrevious, bool naive,
  std::shared_ptr<const Factorization>* assembled, std::vector<Eigen::Vector3d>* assembledAt,
  double* stepSize)
{
  Eigen::VectorXd f, dx;
  std::shared_ptr<const Factorization> fresh;
  if (Status s = assemble(x, t, tPrevious, naive, true, f); !s)
  {
    return s;
  }
  removeRigidLoad(x, f);
  if (cancelRequested())
  {
    return Status::cancelled();
  }
  // Factorise into the scratch factor's storage whenever nobody else still holds it (no reallocation,
  // no page faults: measured 5% memset and a third of the bar's time in the kernel before).
  fresh = std::move(path.scratchFactor);
  if (Status s = plan.system.factorize(fresh); !s)
  {
    return s;
  }
  stats.factorNonZeros = plan.system.factorNonZeros(*fresh);
  stats.factorFlops = plan.system.factorFlops();
  ++stats.factorizations;
  if (cancelRequested())
  {
    path.scratchFactor = fresh;
    return Status::cancelled();
  }
  if (Status s = plan.system.solve(*fresh, f, dx); !s)
  {
    return s;
  }
  if (assembled)
  {
    *assembled = fresh;
  }
  path.scratchFactor = fresh;
  if (assembledAt)
  {
    *assembledAt = x;
  }
  projectRigid(x, dx);
  if (!dx.allFinite())
  {
    return Status::numerical("the Gauss-Newton update is not finite: the system is singular; raise "
                             "NeighborhoodSize or Thickness");
  }
  double largest = 0.0;
  for (std::size_t I = 0; I < x.size(); ++I)
  {
    largest = std::max(largest, dx.segment<3>(Eigen::Index(3 * I)).norm());
  }
  // Divergence guard (found by the fuzz driver): no step of a morph between two shapes of size D moves a
  // node by more than a few D; a larger one means the iteration has left the basin.
  if (largest > 10.0 * std::max(stats.diagonal, target.diagonal))
  {
    return Status::numerical("the Gauss-Newton iteration diverged (a step moved a node " +
      std::to_string(largest / stats.diagonal) +
      " diagonals): check the correspondence, or raise "
      "IncrementalSteps or Thickness");
  }
  for (std::size_t I = 0; I < x.size(); ++I)
  {
    x[I] += dx.segment<3>(Eigen::Index(3 * I));
  }
  if (stepSize)
  {
    *stepSize = largest;
  }
  return Status::success();
}

// Path tangent at `at`: differentiating J^T W (r*(t) - r(x)) = 0 in t gives K dx/dt = J^T W dr*/dt,
// the naive-increment right-hand side for a unit step. One solve with the factor assembled at `at`.
Status MorphPlanImpl::tangent(
  const std::vector<Eigen::Vector3d>& at, const Factorization& factor, std::vector<Eigen::Vector3d>& v)
{
  Eigen::VectorXd f, dx;
  if (Status s = assemble(at, 1.0, 0.0, true, false, f); !s)
  {
    return s;
  }
  removeRigidLoad(at, f);
  if (Status s = plan.system.solve(factor, f, dx); !s)
  {
    return s;
  }
  projectRigid(at, dx);
  v.resize(at.size());
  for (std::size_t I = 0; I < at.size(); ++I)
  {
    v[I] = dx.segment<3>(Eigen::Index(3 * I));
  }
  return dx.allFinite() ? Status::success() : Status::numerical("the path tangent is not finite");
}

Status MorphPlanImpl::computeStates(const ProgressCallback& progress)
{
  if (path.ready)
  {
    return Status::success();
  }
  const int N = solver.incrementalSteps;
  const bool naive = solver.update == UpdateRule::NaiveIncrement;
  path.states.assign(std::size_t(N) + 1, StepState());
  struct Polling
  {
    MorphPlanImpl& plan;
    Polling(MorphPlanImpl& p, const ProgressCallback& cb)
      : plan(p)
    {
      plan.polling = &cb;
    }
    ~Polling() { plan.polling = nullptr; }
  } polling(*this, progress);
  path.states[0].x = plan.nodes0;
  path.times.resize(std::size_t(N) + 1);
  for (int k = 0; k <= N; ++k)
  {
    path.times[std::size_t(k)] = double(k) / N;
  }
  stats.continuationSteps = N;
  stats.rejectedSteps = 0;
  if (!target.rigid && solver.tolerance > 0.0 && !naive)
  {
    if (Status s = computeAdaptiveStates(progress); !s)
    {
      clearStates();
      return s;
    }
  }
  else if (!target.rigid)
  {
    for (int k = 1; k <= N; ++k)
    {
      const double t = double(k) / N, tPrev = double(k - 1) / N;
      // The first iteration from x_{k-1} is the tangent step x_{k-1} + dt v_{k-1} plus a correction of
      // x_{k-1}'s own residual; its factor, assembled exactly at x_{k-1}, also gives v_{k-1}, and
      // iterationsPerStep - 1 corrections follow.
      // Tried and dropped: starting step k from the second-order extrapolation x_{k-1} + dt (3 v_{k-1} -
      // v_{k-2}) / 2 with v_k from the step's last factor. On the bar 4000/512 it was 7x closer to the exact
      // arcs at the same 12 factorisations (4 steps: 10 factorisations, 2.5x closer), but a tangent from a
      // factor assembled off the path is wrong in the soft (bending) modes, and with a guard (predict only
      // after a converged step) it still failed the hard cases: 5% target noise mid-frame 0.09 against
      // 0.0017, alpha/beta 1e-2 and 1 did not land (endpoint 0.24 of the diagonal).
      const int iterations = naive ? 1 : solver.iterationsPerStep + (k == N ? solver.finalIterations : 0);
      std::vector<Eigen::Vector3d> x = path.states[std::size_t(k) - 1].x;
      // At t = 1 the target is exactly reachable: iterate on until the update is below
      // FinalTolerance x diagonal (at most MaxExtraFinalIterations more), so that the last frame lands on
      // the target even where a fixed count does not converge (cat-07 at the defaults: 2e-2 otherwise).
      const bool finalStep = k == N && !naive;
      double step = std::numeric_limits<double>::infinity();
      for (int it = 0;; ++it)
      {
        const bool more = it < iterations ||
          (finalStep && step > FinalTolerance * stats.diagonal && it < iterations + MaxExtraFinalIterations);
        if (!more)
        {
          break;
        }
        std::shared_ptr<const Factorization> factor;
        std::vector<Eigen::Vector3d> at;
        const bool startTangent = it == 0; // this factor is assembled at x_{k-1}
        const bool keep = !naive && (startTangent || finalStep);
        if (Status s =
              gaussNewtonStep(x, t, tPrev, naive, keep ? &factor : nullptr, keep ? &at : nullptr, &step);
            !s)
        {
          return s;
        }
        if (keep && startTangent)
        {
          if (Status s = tangent(at, *factor, path.states[std::size_t(k) - 1].v); !s)
          {
            return s;
          }
        }
        if (keep && finalStep)
        {
          // The end tangent from this iteration's factor (assembled within one update of x_N); the
          // last iteration's wins. A solve is cheap; holding the factor would force a new allocation.
          if (Status s = tangent(at, *factor, path.states.back().v); !s)
          {
            return s;
          }
        }
        if (finalStep)
        {
          stats.iterationsAtEnd = it + 1;
        }
        pollingFraction = (k - 1 + std::min(1.0, (it + 1.0) / iterations)) / N;
        if (!report(progress, pollingFraction, "continuation"))
        {
          clearStates();
          return Status::cancelled();
        }
      }
      path.states[std::size_t(k)].x = std::move(x);
    }
  }
  else
  {
    for (int k = 1; k <= N; ++k)
    {
      path.states[std::size_t(k)].x = plan.nodes0;
    }
  }
  // End alignment: the solved t = 1 shape onto the target (no anchors) - computed from surfel positions.
  Frame end;
  evaluateFrame(path.states.back().x, 1.0, end);
  Points y(plan.source.size());
  for (std::size_t q = 0; q < y.size(); ++q)
  {
    y[q] = Eigen::Vector3d(end.positions[3 * q], end.positions[3 * q + 1], end.positions[3 * q + 2]);
  }
  path.endAlignment = kabsch(y, target.points, plan.areaWeights);
  cacheStateJets();
  computeEnergyRanges();
  path.ready = true;
  // Frames need no factor (Hermite interpolation of the cached path): give its memory back.
  path.scratchFactor.reset();
  return Status::success();
}

// The interpolation error of the Hermite segment between states a (at ta) and b (at tb), estimated at
// its midpoint, where the cubic's error peaks: the size of one Gauss-Newton update at tm from the Hermite
// value x_h = (x_a + x_b) / 2 + (tb - ta) (v_a - v_b) / 8 (largest node update). It needs its own
// factorisation: a factor from a or b, rotated against x_h by up to the segment's turn, mixes the
// membrane and bending modes (alpha / beta ~ 1e5) and overestimated the bar's error 70-4000x.
Status MorphPlanImpl::estimateSegmentError(
  const StepState& a, const StepState& b, double ta, double tb, double& error)
{
  const double h = tb - ta, tm = 0.5 * (ta + tb);
  std::vector<Eigen::Vector3d> xh(a.x.size());
  for (std::size_t I = 0; I < xh.size(); ++I)
  {
    xh[I] = 0.5 * (a.x[I] + b.x[I]) + 0.125 * h * (a.v[I] - b.v[I]);
  }
  return gaussNewtonStep(xh, tm, ta, false, nullptr, nullptr, &error);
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
  const double tol = solver.tolerance * stats.diagonal;
  const double converged = 0.1 * tol;
  path.states.assign(1, StepState());
  path.states[0].x = plan.nodes0;
  path.times.assign(1, 0.0);
  path.segmentError.clear();
  path.stateError.assign(1, 0.0);
  stats.continuationSteps = 0;
  stats.rejectedSteps = 0;
  double t = 0.0, dt = 1.0;
  while (t < 1.0)
  {
    const double tn = t + dt >= 1.0 - 1e-12 ? 1.0 : t + dt;
    const bool finalStep = tn == 1.0;
    const double limit = finalStep ? std::min(converged, FinalTolerance * stats.diagonal) : converged;
    const int maxIterations = MaxStepIterations + (finalStep ? MaxExtraFinalIterations : 0);
    StepState& from = path.states.back();
    StepState next;
    next.x = from.x;
    double step = std::numeric_limits<double>::infinity(), error = 0.0;
    bool accepted = false;
    std::shared_ptr<const Factorization> factor;
    for (int it = 0; it < maxIterations; ++it)
    {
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
        if (Status st = estimateSegmentError(from, next, t, tn, error); !st)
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
      ++stats.rejectedSteps;
      // Not converged: a quarter; converged but too coarse: from the error's fourth-order law.
      const bool converges = step <= limit;
      dt *= converges ? std::max(0.2, std::min(0.9, 0.9 * std::pow(tol / error, 0.25))) : 0.25;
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
    ++stats.continuationSteps;
    dt *= error > 0.0 ? std::max(1.0, std::min(2.0, 0.9 * std::pow(tol / error, 0.25))) : 2.0;
    t = tn;
  }
  return Status::success();
}

// The frame cache. The jet (approximant and its derivatives) is linear in the node values, so the jet of
// the Hermite interpolant h00 x_k + h01 x_k+1 + h10 v_k + h11 v_k+1 is the same combination of the four
// cached jets: a frame costs 4 x 18 multiply-adds per surfel instead of 6 K x 3 (K = 24: 72 against 432)
// and reads 576 bytes per surfel instead of the 1248 bytes of its shape functions. Identical to the
// direct evaluation up to rounding. Skipped above FrameCacheBudgetBytes (1M surfels at 5 steps would need
// 1.7 GB); frames are then evaluated from the interpolated node positions.
void MorphPlanImpl::cacheStateJets()
{
  path.stateJets.clear();
  stats.frameCacheBytes = 0;
  const std::size_t n = plan.surfels.size();
  const std::size_t bytes = path.states.size() * 2 * n * sizeof(ApproximantJet);
  if (!solver.frameCache || target.rigid || bytes > FrameCacheBudgetBytes)
  {
    return;
  }
  path.stateJets.resize(path.states.size());
  for (std::size_t k = 0; k < path.states.size(); ++k)
  {
    const StepState& state = path.states[k];
    std::vector<ApproximantJet>& jets = path.stateJets[k];
    jets.resize(2 * n);
    parallelFor(n, ParallelWork / std::max<std::size_t>(plan.K, 1), [&](std::size_t begin, std::size_t end) {
      for (std::size_t q = begin; q < end; ++q)
      {
        evaluateJet(plan.coeffs(q), plan.nodesOf(q), plan.K, state.x, jets[2 * q]);
        if (state.v.empty())
        {
          jets[2 * q + 1].columns.setZero();
        }
        else
        {
          evaluateJet(plan.coeffs(q), plan.nodesOf(q), plan.K, state.v, jets[2 * q + 1]);
        }
      }
    });
  }
  stats.frameCacheBytes = bytes;
}

namespace
{
// The smallest value and the 99th percentile (nearest rank) of values; reorders them.
void minAndPercentile(std::vector<double>& values, double range[2])
{
  range[0] = range[1] = 0.0;
  if (values.empty())
  {
    return;
  }
  range[0] = *std::min_element(values.begin(), values.end());
  const auto rank = std::ptrdiff_t(std::ceil(0.99 * double(values.size()))) - 1;
  std::nth_element(values.begin(), values.begin() + rank, values.end());
  range[1] = values[std::size_t(rank)];
}
} // namespace

// The energy densities' range over the path, from the cached states (one surfel evaluation each, about a
// frame's cost): every frame reports it, so colours can be fixed once for the whole morph. Per point,
// not area-weighted: it is for colouring points. Frames between the states interpolate them, so their
// values stay near this range (the 99th percentile leaves the hottest 1% above it on purpose).
void MorphPlanImpl::computeEnergyRanges()
{
  path.stretchingRange[0] = path.stretchingRange[1] = 0.0;
  path.bendingRange[0] = path.bendingRange[1] = 0.0;
  if (!solver.computeEnergies)
  {
    return;
  }
  std::vector<double> stretching, bending;
  Frame state;
  for (std::size_t k = 0; k < path.states.size(); ++k)
  {
    evaluateFrame(path.states[k].x, path.times[k], state);
    stretching.insert(stretching.end(), state.stretchingEnergy.begin(), state.stretchingEnergy.end());
    bending.insert(bending.end(), state.bendingEnergy.begin(), state.bendingEnergy.end());
  }
  minAndPercentile(stretching, path.stretchingRange);
  minAndPercentile(bending, path.bendingRange);
}

} // namespace pointmorph
