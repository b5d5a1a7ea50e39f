// PointMorph Core, stage 4: the continuation. Gauss-Newton steps at t_k = k / N with the residual
// right-hand side, the path tangent dx/dt at each cached state from the factor already at hand, and the
// end alignment. Steps by need are in StepControl.cpp, the caches built from the path in PathCaches.cpp.
#include "Morph/MorphPlanImpl.h"

#include "Numerics/Parallel.h"

#include <Eigen/Dense>

#include <algorithm>
#include <cmath>
#include <limits>
#include <string>

namespace pointmorph
{

Status MorphPlanImpl::gaussNewtonStep(std::vector<Eigen::Vector3d>& x, double t, double tPrevious, bool naive,
  std::shared_ptr<const Factorization>* assembled, std::vector<Eigen::Vector3d>* assembledAt,
  double* stepSize, EnergyChange* change)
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
  fresh = std::move(plan.scratchFactor);
  if (Status s = plan.system.factorize(fresh); !s)
  {
    return s;
  }
  stats.factorNonZeros = plan.system.factorNonZeros(*fresh);
  stats.factorFlops = plan.system.factorFlops();
  ++stats.factorizations;
  if (cancelRequested())
  {
    plan.scratchFactor = fresh;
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
  plan.scratchFactor = fresh;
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
  if (change)
  {
    change->before = energy(x, t);
    change->predicted = 0.5 * f.dot(dx);
  }
  for (std::size_t I = 0; I < x.size(); ++I)
  {
    x[I] += dx.segment<3>(Eigen::Index(3 * I));
  }
  if (change)
  {
    change->after = energy(x, t);
  }
  if (stepSize)
  {
    *stepSize = largest;
  }
  return Status::success();
}

// The end of the path is known: at t = 1 the target forms are those of the target's own node positions
// through the same shape functions (TargetForms.cpp), so the energy is zero there, and nowhere lower;
// the minimiser is the target's nodes up to a rigid motion. Iterating Gauss-Newton onto it took 3 to 10
// more factorisations a morph (horse-01, cat-01 at the defaults; the update must fall below
// FinalTolerance). The jump is taken only where the target lies downhill of x: the t = 1 energy falls
// at each of LandingChecks points on the straight way from x to the target's nodes placed on x (Kabsch
// with the node masses, the weights of projectRigid, so that the gauge of the states is kept: the jump
// is an update that satisfies projectRigid's constraints at x). Where it does not (a cap pushed through
// a sphere: Gauss-Newton stops in another minimum, 0.46 diagonals off), the iteration goes on as before,
// and the end is reported as not landed. A straight way downhill does not prove that Gauss-Newton would
// have reached this basin: where it would have stopped in another minimum near it, the end now lands and
// the last Hermite segment bridges the two (the fixed steps have no midpoint check there). The naive
// rule never jumps (its steps are increments, not solves at t).
bool MorphPlanImpl::landOnTarget(std::vector<Eigen::Vector3d>& x) const
{
  constexpr int LandingChecks = 8;
  const std::size_t N = x.size();
  Points y(N);
  for (std::size_t I = 0; I < N; ++I)
  {
    y[I] = target.points[plan.nodeIndex[I]];
  }
  const RigidMotion placed = kabsch(y, x, plan.nodeMass);
  for (auto& p : y)
  {
    p = placed.apply(p);
  }
  std::vector<Eigen::Vector3d> z(N);
  double last = energy(x, 1.0);
  for (int k = 1; k <= LandingChecks; ++k)
  {
    // k = LandingChecks is the end itself (zero up to round-off, but surfels whose target geometry is
    // undefined, which TargetForms.cpp allows up to half of, are skipped there and count on the way).
    const double s = double(k) / LandingChecks;
    for (std::size_t I = 0; I < N; ++I)
    {
      z[I] = k == LandingChecks ? y[I] : x[I] + s * (y[I] - x[I]);
    }
    const double e = energy(z, 1.0);
    if (!(e < last))
    {
      return false;
    }
    last = e;
  }
  x = std::move(y);
  return true;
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
  if (plan.geometry.placement == NodePlacement::Automatic && !automatic.choosing)
  {
    return chooseModel(progress); // solves the path on the models it tries (ModelControl.cpp)
  }
  const int N = fixedStepCount();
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
  pollingFraction = 0.0; // not the last solve's (the articulated model's retry, ModelControl.cpp)
  path.states[0].x = plan.nodes0;
  path.times.resize(std::size_t(N) + 1);
  for (int k = 0; k <= N; ++k)
  {
    path.times[std::size_t(k)] = double(k) / N;
  }
  stats.continuationSteps = N;
  stats.rejectedSteps = 0;
  if (stepsByNeed())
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
      const int iterations = naive ? 1 : fixedIterations() + (k == N ? solver.finalIterations : 0);
      std::vector<Eigen::Vector3d> x = path.states[std::size_t(k) - 1].x;
      // The articulated model's confirmation (ArticulatedResidual): the first step's energy before its
      // iterations, where the measure chose the model and a step follows.
      const bool confirming = automatic.fixedSteps && automatic.articulated && !naive && k == 1 && N > 1;
      const double startEnergy = confirming ? energy(x, t) : 0.0;
      // At t = 1 the target is exactly reachable: iterate on until the update is below
      // FinalTolerance x diagonal (at most MaxExtraFinalIterations more), so that the last frame lands on
      // the target even where a fixed count does not converge (cat-07 at the defaults: 2e-2 otherwise).
      const bool finalStep = k == N && !naive;
      double step = std::numeric_limits<double>::infinity();
      bool landed = false; // an iteration started on the target (landOnTarget): it was the last one
      for (int it = 0;; ++it)
      {
        const bool more = !landed &&
          (it < iterations ||
            (finalStep && step > FinalTolerance * stats.diagonal &&
              it < iterations + MaxExtraFinalIterations));
        if (!more)
        {
          break;
        }
        // After the first iteration (its factor at x_{N-1} gives v_{N-1}): onto the known end, where it
        // lies downhill; this iteration then only assembles there for the end tangent.
        landed = finalStep && it > 0 && landOnTarget(x);
        std::shared_ptr<const Factorization> factor;
        std::vector<Eigen::Vector3d> at;
        const bool startTangent = it == 0; // this factor is assembled at x_{k-1}
        const bool keep = !naive && (startTangent || finalStep);
        // The articulated model's settling check (ArticulatedSettle): the last iteration of a step
        // before the end, while one more step is allowed.
        // (Not with the naive rule: its load is an increment, not the energy's gradient.)
        const bool settling =
          articulatedPath() && !naive && k < N && it + 1 == iterations && N < ArticulatedMaxSteps;
        const bool measured = settling || (confirming && it + 1 == iterations);
        EnergyChange change;
        if (Status s = gaussNewtonStep(x, t, tPrev, naive, keep ? &factor : nullptr, keep ? &at : nullptr,
              &step, measured ? &change : nullptr);
            !s)
        {
          return s;
        }
        if (confirming && it + 1 == iterations && change.after < ArticulatedResidual * startEnergy)
        {
          // The energy fell to almost nothing: the interpolated forms are compatible after all (a
          // zero-residual minimiser), not an articulated scene; the node loop takes it
          // (ModelControl.cpp, chooseModel).
          automatic.compatible = true;
          clearStates();
          return Status::success();
        }
        if (settling && !(std::abs(1.0 - change.fidelity()) <= ArticulatedSettle))
        {
          // Not settled: solved again with one more step (ModelControl.cpp, solveArticulatedModel).
          automatic.moreSteps = true;
          clearStates();
          return Status::success();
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
  // Frames need no factor (Hermite interpolation of the cached path): give its memory back before the
  // surfel passes below, so that the factor and the per-surfel passes do not add up in the peak (1M
  // surfels at 8192 nodes: the factor is about 0.3 GB).
  plan.scratchFactor.reset();
  // End alignment: the solved t = 1 shape onto the target (no anchors) - computed from surfel positions.
  Frame end;
  evaluateFrame(path.states.back().x, 1.0, end);
  Points y(plan.output.size()), yT(plan.output.size());
  for (std::size_t j = 0; j < y.size(); ++j)
  {
    y[j] = Eigen::Vector3d(end.positions[3 * j], end.positions[3 * j + 1], end.positions[3 * j + 2]);
    yT[j] = target.points[plan.outputPoint(j)];
  }
  path.endAlignment = outputKabsch(y, yT);
  // Whether the end landed: the target is exactly reachable, so anything above round-off means that
  // Gauss-Newton stopped elsewhere (measured: a sphere whose cap is pushed through its lower half ends
  // 0.46 diagonals off, with 5, 20 or 50 steps alike).
  double endpoint = 0.0;
  for (std::size_t j = 0; j < y.size(); ++j)
  {
    endpoint = std::max(endpoint, (path.endAlignment.apply(y[j]) - yT[j]).norm());
  }
  reduce(&endpoint, 1, ReduceOp::Max);
  stats.endpointError = endpoint / stats.diagonal;
  cacheStateJets();
  computeEnergyRanges();
  path.ready = true;
  return Status::success();
}

} // namespace pointmorph
