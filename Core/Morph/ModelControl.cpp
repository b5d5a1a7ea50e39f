// PointMorph Core, stage 4c: the automatic model (NodePlacement::Automatic, the filter's NumberOfNodes =
// 0). Its first decision is made at setTarget, from the points alone (DeformationMeasure.h): where parts
// turn against each other by more than ArticulatedTurn while the metric changes at some places and not
// at others (articulated poses), the interpolated forms are not those of any surface, Gauss-Newton
// converges only linearly along soft modes and no model's path converges to a tolerance in positions;
// such a scene gets the articulated model (AutomaticNodeLimit nodes by shape, ArticulatedNeighbours
// neighbours, ArticulatedSteps fixed steps of ArticulatedIterations, solved again with a step more, up
// to ArticulatedMaxSteps, where a state does not settle; no EstimatedError: MorphPlanImpl.h says what it
// was chosen on).
// Any other scene gets an a posteriori loop over the node count, for SolverOptions::tolerance: the path is
// solved (steps by need, StepControl.cpp) on a coarse model of nodes by shape, then on one with twice the
// nodes, and so on, until the shapes of two successive models agree to the tolerance at t = 0.25, 0.5,
// 0.75 (largest point distance after the best rigid fit). Each finer model starts from the coarser one's
// step times and states (no step rejected on the bar and the strip). The finer of the two is kept; their
// distance times the ratio of the last two distances (at least 1/2) is the node part of each frame's
// EstimatedError, and the loop stops when that is below half the tolerance (the steps get the other half).
// Where steps by need stall all the same (AutomaticStalls tries that do not converge), the loop stops
// with the articulated model. docs/Design.md section 2 says what it reaches (Benchmarks/REPORT.md, "The
// automatic model").
#include "Morph/MorphPlanImpl.h"

#include "Geometry/NodeSampling.h"

#include <algorithm>
#include <cmath>
#include <string>

namespace pointmorph
{

namespace
{
// The first model: 128 nodes by shape (K = 24 neighbours per surfel need 25 at least; the bar, the strip
// and the dented torus were met from 128 with 256 kept, one level above it). Without
// GeometryOptions::numberOfNodes the loop stops at 4096 nodes (twice the fixed model's).
constexpr std::size_t FirstNodes = 128;
constexpr std::size_t MaxNodes = 4096;
constexpr double CheckTimes[3] = { 0.25, 0.5, 0.75 };
} // namespace

double AutomaticModelData::errorAt(double t) const
{
  const double u = std::min(1.0, std::max(0.0, t)) * 4.0;
  const int i = std::min(3, int(std::floor(u)));
  return modelError[i] + (u - i) * (modelError[i + 1] - modelError[i]);
}

Status MorphPlanImpl::prepareAutomaticModel(const ProgressCallback& progress)
{
  automatic.measure = measureDeformation(plan.source, target.points);
  const DeformationMeasure& d = automatic.measure;
  automatic.articulated = plan.geometry.detectArticulation && d.turn > ArticulatedTurn &&
    d.metricChange > ArticulatedMetric && d.metricMedian < ArticulatedConcentration * d.metricChange;
  stats.metricChange = d.metricChange;
  stats.metricMedian = d.metricMedian;
  stats.turn = d.turn;
  stats.modelLevels.clear(); // until the first frame solves this target's path
  stats.modelError = 0.0;
  if (automatic.articulated)
  {
    return useArticulatedModel(progress);
  }
  // The loop (chooseModel) starts from its first model at the first frame; setTarget's forms need a
  // model now: the current one if it is the loop's first (which the loop would build again), else that.
  const bool wasArticulated = automatic.fixedSteps;
  automatic.fixedSteps = false;
  automatic.fixedModel = false;
  stats.articulatedModel = false;
  stats.fixedModel = false;
  const std::size_t first = firstAutomaticNodes();
  if (!wasArticulated && modelIs(first))
  {
    return Status::success();
  }
  return buildReadyModel(selectNodesByClustering(plan.source, first), progress);
}

Status MorphPlanImpl::useArticulatedModel(const ProgressCallback& progress, bool* built)
{
  return useFixedStepsModel(progress, true, built);
}

Status MorphPlanImpl::useFixedStepsModel(const ProgressCallback& progress, bool articulated, bool* built)
{
  automatic.fixedSteps = true;
  automatic.fixedModel = !articulated;
  stats.articulatedModel = articulated;
  stats.fixedModel = !articulated;
  const std::size_t n = plan.source.size();
  const std::size_t nodes = std::min(n,
    plan.geometry.numberOfNodes > 0 ? std::min(plan.geometry.numberOfNodes, AutomaticNodeLimit)
                                    : AutomaticNodeLimit);
  if (built)
  {
    *built = !modelIs(nodes);
  }
  if (modelIs(nodes))
  {
    return Status::success(); // the model of the last target holds (the nodes are by shape alone)
  }
  clearStates();
  return buildReadyModel(selectNodesByClustering(plan.source, nodes), progress);
}

std::size_t MorphPlanImpl::firstAutomaticNodes() const
{
  const std::size_t n = plan.source.size();
  const std::size_t cap = plan.geometry.numberOfNodes > 0 ? plan.geometry.numberOfNodes : MaxNodes;
  return std::min({ n, FirstNodes, std::max(cap, std::size_t(plan.geometry.neighborhoodSize) + 1) });
}

Status MorphPlanImpl::chooseModel(const ProgressCallback& progress)
{
  if (!(solver.tolerance > 0.0))
  {
    return Status::invalid("the automatic model (NumberOfNodes = 0) needs a Tolerance in (0, 0.1] "
                           "(1e-3 is the default); or give NumberOfNodes > 0 for a fixed model");
  }
  struct Choosing
  {
    bool& flag;
    explicit Choosing(bool& f)
      : flag(f)
    {
      flag = true;
    }
    ~Choosing() { flag = false; }
  } choosing(automatic.choosing);
  const std::size_t n = plan.source.size();
  const std::size_t cap =
    std::min(n, plan.geometry.numberOfNodes > 0 ? plan.geometry.numberOfNodes : MaxNodes);
  const double tol = solver.tolerance * stats.diagonal;
  std::fill(std::begin(automatic.modelError), std::end(automatic.modelError), 0.0);
  automatic.levels.clear();
  automatic.seedTimes.clear();
  automatic.seedStates.clear();
  if (automatic.articulated)
  {
    // Chosen at setTarget (prepareAutomaticModel): no loop, unless its first step finds the forms
    // compatible (Continuation.cpp, ArticulatedResidual): then the loop after all, from 128 nodes.
    automatic.compatible = false;
    if (Status s = solveArticulatedModel(progress); !s || !automatic.compatible)
    {
      return s;
    }
    automatic.articulated = false;
    automatic.compatible = false;
  }
  automatic.fixedSteps = false;
  automatic.fixedModel = false;
  stats.articulatedModel = false;
  stats.fixedModel = false;
  std::vector<Points> previous;
  double lastWorst = 0.0;
  std::size_t nodes = firstAutomaticNodes();
  for (int level = 0;; ++level)
  {
    // Progress: each level costs about twice the one before, so level l ends near 1 - 2^-(l+1).
    const ProgressCallback scaled = [&](double f, const char* stage) {
      return report(
        progress, std::min(0.99, (1.0 - std::pow(0.5, level)) + f * std::pow(0.5, level + 1)), stage);
    };
    if (!modelIs(nodes))
    {
      // The coarser path's surfel positions at each state: the finer model starts from them.
      std::vector<std::vector<double>> seedPositions;
      if (path.ready)
      {
        automatic.seedTimes = path.times;
        for (std::size_t k = 0; k < path.states.size(); ++k)
        {
          Frame f;
          evaluateFrame(path.states[k].x, path.times[k], f);
          seedPositions.push_back(std::move(f.positions));
        }
      }
      clearStates();
      if (Status s = buildReadyModel(selectNodesByClustering(plan.source, nodes), scaled); !s)
      {
        return s;
      }
      automatic.seedStates.assign(seedPositions.size(), {});
      for (std::size_t k = 0; k < seedPositions.size(); ++k)
      {
        for (std::size_t i : plan.nodeIndex)
        {
          automatic.seedStates[k].emplace_back(
            seedPositions[k][3 * i], seedPositions[k][3 * i + 1], seedPositions[k][3 * i + 2]);
        }
      }
      if (Status s = prepareTarget(scaled); !s)
      {
        return s;
      }
    }
    automatic.levels.push_back(nodes);
    Status solved = computeStates(scaled);
    if (solved.code == Status::Code::NumericalFailure && !automatic.fixedSteps)
    {
      // Steps by need stall (Gauss-Newton creeps along a soft, nearly isometric mode, as on articulated
      // poses that the measure did not flag): no model's path converges to the tolerance in positions
      // there, and finer ones do not help (horse-01 and cat-01 ran to 4096 nodes, 5x the fixed model's
      // time, before the stall rule). The loop stops with the articulated model, with no EstimatedError.
      // Where the metric changes everywhere alike (no joints: not a pose the measure missed) the
      // steps stall for another reason: a flat square bent into a cap (metric median 0.84 of its
      // mean) has a path that starts as sqrt(t), so that no step from the flat sheet converges. There
      // the fixed model's steps are kept (TestPointMorphMaterials: with the articulated model's 2 or
      // 5 steps a stiff half no longer bent less than a soft one at t = 0.25, 1.01 and 1.07 apart
      // against 0.60).
      clearStates();
      const DeformationMeasure& d = automatic.measure;
      if (!(d.metricMedian < ArticulatedConcentration * d.metricChange))
      {
        return solveFixedModel(scaled);
      }
      return solveArticulatedModel(scaled);
    }
    if (!solved)
    {
      return solved;
    }
    // The shapes at the check times (the frames before their rigid placement, which follows the shape):
    // two models are compared after the rigid motion that best fits one onto the other, as a shape
    // error is measured (the bar against its exact arcs). Refined as the frames are (at their own t):
    // half the fine level's turns are the kinematic ones, the same for every model, so the shells'
    // frames differ by about twice as much as the frames a user gets (the bar at 1e-3: an estimate
    // 4.2x the error on the shells' frames).
    std::vector<Points> current;
    for (double t : CheckTimes)
    {
      Frame f;
      if (Status s = interpolatedFrame(t, f, {}); !s)
      {
        return s;
      }
      if (Status s = refineExactly(t, f, scaled); !s)
      {
        return s;
      }
      Points p(n);
      for (std::size_t q = 0; q < n; ++q)
      {
        p[q] = Eigen::Vector3d(f.positions[3 * q], f.positions[3 * q + 1], f.positions[3 * q + 2]);
      }
      current.push_back(std::move(p));
    }
    bool agree = false;
    if (!previous.empty())
    {
      double worst = 0.0, distance[3] = { 0.0, 0.0, 0.0 };
      for (int c = 0; c < 3; ++c)
      {
        const RigidMotion fit = kabsch(previous[c], current[c], plan.outputWeight); // one process: the areas
        double d = 0.0;
        for (std::size_t q = 0; q < n; ++q)
        {
          d = std::max(d, (fit.apply(previous[c][q]) - current[c][q]).squaredNorm());
        }
        distance[c] = std::sqrt(d);
        worst = std::max(worst, std::sqrt(d));
      }
      // The finer model's own error: the distance shrinks by the ratio of the last two distances per
      // doubling (clamped to [1/2, 1]; 1/2 before there are two), so the finer model is about that ratio
      // times the distance from its own converged limit. The tolerance is shared: half for the nodes,
      // half for the steps (StepControl.cpp), so that the sum, the frame's EstimatedError, meets it.
      // (A floor of 1/4 stopped the bar at 1e-5 on 512 nodes, 1.09e-5 from the exact arcs.)
      const double ratio = lastWorst > 0.0 ? std::min(1.0, std::max(0.5, worst / lastWorst)) : 0.5;
      agree = ratio * worst <= AutomaticNodeShare * tol;
      for (int c = 0; c < 3; ++c)
      {
        automatic.modelError[c + 1] = ratio * distance[c];
      }
      lastWorst = worst;
    }
    stats.modelLevels = automatic.levels;
    stats.modelError =
      *std::max_element(std::begin(automatic.modelError), std::end(automatic.modelError)) / stats.diagonal;
    if (agree || nodes >= cap)
    {
      automatic.seedTimes.clear();
      automatic.seedStates.clear();
      return Status::success();
    }
    previous = std::move(current);
    nodes = std::min(cap, 2 * nodes);
  }
}

Status MorphPlanImpl::solveFixedModel(const ProgressCallback& progress)
{
  automatic.seedTimes.clear();
  automatic.seedStates.clear();
  std::fill(std::begin(automatic.modelError), std::end(automatic.modelError), 0.0);
  bool built = false;
  if (Status s = useFixedStepsModel(progress, false, &built); !s)
  {
    return s;
  }
  if (built)
  {
    if (Status s = prepareTarget(progress); !s)
    {
      return s;
    }
  }
  automatic.levels.push_back(plan.nodes0.size());
  if (Status s = computeStates(progress); !s)
  {
    return s;
  }
  stats.modelLevels = automatic.levels;
  stats.modelError = -1.0; // not estimated
  return Status::success();
}

Status MorphPlanImpl::solveArticulatedModel(const ProgressCallback& progress)
{
  automatic.seedTimes.clear();
  automatic.seedStates.clear();
  std::fill(std::begin(automatic.modelError), std::end(automatic.modelError), 0.0);
  bool built = false;
  if (Status s = useArticulatedModel(progress, &built); !s)
  {
    return s;
  }
  if (built)
  {
    if (Status s = prepareTarget(progress); !s)
    {
      return s;
    }
  }
  automatic.levels.push_back(plan.nodes0.size());
  // ArticulatedSteps steps, one more for as long as a state does not settle (Continuation.cpp), at most
  // ArticulatedMaxSteps (computeStates checks no state there). Progress goes on from where the
  // abandoned try stopped, so that it never runs backwards.
  double start = 0.0, reached = 0.0;
  const ProgressCallback onwards = [&](double f, const char* stage) {
    reached = start + (1.0 - start) * f;
    return report(progress, reached, stage);
  };
  // Each step turns the parts by at most ArticulatedTurn, the turn that makes a scene articulated
  // (DeformationMeasure::turn over the steps): the horse and cat poses up to 1.5 rad take
  // ArticulatedSteps, the SMPL arm raised 150 degrees (turn 2.6) 4, where 2 left the arm's bend 10x
  // the fixed model's (Benchmarks/REPORT.md, "The automatic model").
  const int byTurn = int(std::ceil(automatic.measure.turn / ArticulatedTurn - 1e-9));
  const int firstSteps = std::max(ArticulatedSteps, byTurn);
  const int lastSteps = std::max(ArticulatedMaxSteps, firstSteps + 1);
  for (automatic.articulatedSteps = firstSteps; automatic.articulatedSteps <= lastSteps;
       ++automatic.articulatedSteps)
  {
    automatic.moreSteps = false;
    if (Status s = computeStates(onwards); !s)
    {
      return s;
    }
    if (automatic.compatible)
    {
      return Status::success(); // not articulated after all: chooseModel goes on to the loop
    }
    if (!automatic.moreSteps)
    {
      break;
    }
    start = reached;
  }
  stats.modelLevels = automatic.levels;
  stats.modelError = -1.0; // not estimated
  return Status::success();
}

} // namespace pointmorph
