// PointMorph Core: the public API of MorphPlan. Validates the inputs, decides what each call
// invalidates, and turns every exception (std::bad_alloc on a large input, above all) into a Status, so
// that Core never takes its host application down. The stages live in their own files (MorphPlanImpl.h
// lists them).
#include "MorphPlan.h"

#include "Morph/MorphPlanImpl.h"

#include <Eigen/Dense>

#include <cmath>
#include <exception>
#include <new>
#include <string>

namespace pointmorph
{

namespace
{
/// Run a stage; an exception from it (or from one of its worker threads, which Parallel.cpp carries over)
/// becomes an error Status.
template <class Stage>
Status guarded(const char* what, Stage&& stage)
{
  try
  {
    return stage();
  }
  catch (const std::bad_alloc&)
  {
    return Status::numerical(std::string("out of memory while ") + what +
      ": lower NumberOfNodes or NeighborhoodSize, or decimate the surface");
  }
  catch (const std::exception& e)
  {
    return Status::numerical(std::string("internal error while ") + what + ": " + e.what());
  }
  catch (...)
  {
    return Status::numerical(std::string("internal error while ") + what);
  }
}

std::vector<double> flatten(const std::vector<Eigen::Vector3d>& x)
{
  std::vector<double> out(3 * x.size());
  for (std::size_t i = 0; i < x.size(); ++i)
  {
    for (int c = 0; c < 3; ++c)
    {
      out[3 * i + c] = x[i][c];
    }
  }
  return out;
}
} // namespace

MorphPlan::MorphPlan(std::unique_ptr<MorphPlanImpl> impl)
  : Impl(std::move(impl))
{
}

MorphPlan::~MorphPlan() = default;

std::unique_ptr<MorphPlan> MorphPlan::build(const std::vector<double>& source, const GeometryOptions& options,
  Status& status, const ProgressCallback& progress, Distribution distribution)
{
  std::unique_ptr<MorphPlanImpl> impl;
  status = guarded("building the plan", [&]() -> Status {
    impl = std::make_unique<MorphPlanImpl>();
    impl->plan.geometry = options;
    if (Status s = readPoints(source, "source", impl->plan.source); !s)
    {
      return s;
    }
    const std::size_t n = impl->plan.source.size();
    if (n >= std::size_t(UINT32_MAX))
    {
      return Status::invalid("the source has " + std::to_string(n) + " points; at most " +
        std::to_string(UINT32_MAX - 1) + " are supported: decimate it or split it over more processes");
    }
    if (!distribution.reduce && !distribution.points.empty())
    {
      return Status::invalid("a distribution names its points but has no reduce callback: without one "
                             "(one process) every point is output");
    }
    for (std::size_t p : distribution.points)
    {
      if (p >= n)
      {
        return Status::invalid("a distributed output point index is " + std::to_string(p) +
          " but the source has " + std::to_string(n) + " points");
      }
    }
    if (!distribution.counted.empty() && distribution.counted.size() != distribution.points.size())
    {
      return Status::invalid("the distribution counts " + std::to_string(distribution.counted.size()) +
        " points but outputs " + std::to_string(distribution.points.size()) +
        ": give one flag per output point");
    }
    if (distribution.reduce && options.placement != NodePlacement::Shape)
    {
      return Status::invalid("a plan spread over processes places its nodes by the source's shape: the "
                             "automatic model and nodes by need compare or choose whole models (set "
                             "NumberOfNodes > 0)");
    }
    impl->distribution = std::move(distribution);
    if (Status s = checkGeometryOptions(options, impl->plan.source.size()); !s)
    {
      return s;
    }
    if (Status s = checkSpansSurface(impl->plan.source, "source"); !s)
    {
      return s;
    }
    if (Status s = impl->buildPlan(progress); !s)
    {
      return s;
    }
    if (!report(progress, 1.0, "symbolic analysis"))
    {
      return Status::cancelled();
    }
    impl->prepareMaterial();
    return Status::success();
  });
  if (!status)
  {
    return nullptr;
  }
  return std::unique_ptr<MorphPlan>(new MorphPlan(std::move(impl)));
}

Status MorphPlan::setTarget(const std::vector<double>& target, const ProgressCallback& progress)
{
  MorphPlanImpl& p = *Impl;
  return guarded("setting the target", [&]() -> Status {
    Points t;
    if (Status s = readPoints(target, "target", t); !s)
    {
      return s;
    }
    if (t.size() != p.plan.source.size())
    {
      return Status::invalid("the source has " + std::to_string(p.plan.source.size()) +
        " points and the target " + std::to_string(t.size()) +
        ": give both the same number of points corresponding by index, or name a "
        "correspondence id array");
    }
    p.target.set = false;
    p.clearStates();
    p.clearFineLevel();
    p.target.points = std::move(t);
    if (p.plan.geometry.placement == NodePlacement::Need)
    {
      if (Status s = p.placeNodesByNeed(progress); !s)
      {
        return s;
      }
    }
    else if (p.plan.geometry.placement == NodePlacement::Automatic)
    {
      if (Status s = p.prepareAutomaticModel(progress); !s)
      {
        return s;
      }
    }
    if (Status s = p.prepareTarget(progress); !s)
    {
      return s;
    }
    p.target.set = true;
    return Status::success();
  });
}

Status MorphPlan::setReferenceNormals(const std::vector<double>& normals, bool estimated)
{
  MorphPlanImpl& p = *Impl;
  return guarded("setting the reference normals", [&]() -> Status {
    const std::size_t n = p.plan.source.size();
    if (!normals.empty() && normals.size() != 3 * n)
    {
      return Status::invalid("the reference normals have " + std::to_string(normals.size()) +
        " values; give 3 per source point (" + std::to_string(3 * n) + ")");
    }
    p.orientation.given = normals;
    p.orientation.estimated = estimated;
    p.orient(); // again whenever nodes by need rebuild the model
    if (p.plan.geometry.placement == NodePlacement::Shape)
    {
      // Nodes by shape are never rebuilt for a target: the directions are not needed again (24 bytes
      // a point of the whole source).
      std::vector<double>().swap(p.orientation.given);
    }
    return Status::success();
  });
}

Status MorphPlan::setSolverOptions(const SolverOptions& options)
{
  MorphPlanImpl& p = *Impl;
  SolverOptions pathOptions = options;
  pathOptions.fineLevel = p.solver.fineLevel;
  if (pathOptions == p.solver)
  {
    // Nothing the path depends on changed: the cached path stays valid. The fine level is a stage of
    // each frame only (its factor depends on the points alone and is kept).
    p.solver.fineLevel = options.fineLevel;
    return Status::success();
  }
  return guarded("setting the solver options", [&]() -> Status {
    if (Status s = checkSolverOptions(options, p.plan.source.size()); !s)
    {
      return s;
    }
    const bool solverChanged = options.solver != p.solver.solver;
    p.solver = options;
    p.clearStates();
    p.clearFineLevel(); // the edges weigh the material
    if (solverChanged && p.modelBuilt())
    {
      if (Status s = p.setPattern(); !s)
      {
        return s;
      }
    }
    p.prepareMaterial();
    return Status::success();
  });
}

Status MorphPlan::frame(double t, Frame& out, const ProgressCallback& progress)
{
  const Status s = guarded("computing the frame", [&]() { return Impl->frame(t, out, progress); });
  if (!s)
  {
    out = Frame();
  }
  return s;
}

Status MorphPlan::stepState(int k, std::vector<double>& nodePositions, const ProgressCallback& progress)
{
  MorphPlanImpl& p = *Impl;
  return guarded("computing the continuation", [&]() -> Status {
    if (!p.target.set)
    {
      return Status::invalid("no target set");
    }
    if (Status s = p.computeStates(progress); !s)
    {
      return s;
    }
    if (k < 0 || k >= int(p.path.states.size()))
    {
      return Status::invalid("step index out of range");
    }
    nodePositions = flatten(p.path.states[std::size_t(k)].x);
    return Status::success();
  });
}

const PlanStatistics& MorphPlan::statistics() const
{
  return Impl->stats;
}
const GeometryOptions& MorphPlan::geometryOptions() const
{
  return Impl->plan.geometry;
}
const SolverOptions& MorphPlan::solverOptions() const
{
  return Impl->solver;
}
bool MorphPlan::hasTarget() const
{
  return Impl->target.set;
}
const std::vector<std::size_t>& MorphPlan::nodeIndices() const
{
  return Impl->plan.nodeIndex;
}

void MorphPlan::denseStiffnessAtSource(std::vector<double>& K, std::vector<double>& rigidModes) const
{
  MorphPlanImpl& p = *Impl;
  K.clear();
  rigidModes.clear();
  if (!p.modelBuilt())
  {
    return; // nodes by need: no model before the target
  }
  if (p.target.gT.empty())
  {
    p.target.gT.assign(p.plan.surfels.size(), Eigen::Matrix2d::Identity());
    p.target.bT.assign(p.plan.surfels.size(), Eigen::Matrix2d::Zero());
    for (std::size_t q = 0; q < p.plan.surfels.size(); ++q)
    {
      p.target.gT[q] = p.plan.surfels[q].g0;
      p.target.bT[q] = p.plan.surfels[q].b0;
    }
  }
  Eigen::VectorXd f;
  p.assemble(p.plan.nodes0, 0.0, 0.0, false, true, f);
  const Eigen::MatrixXd Kd = p.plan.system.dense();
  K.assign(Kd.data(), Kd.data() + Kd.size());
  const std::size_t N = p.plan.nodes0.size();
  Eigen::MatrixXd T = Eigen::MatrixXd::Zero(Eigen::Index(3 * N), 6);
  for (std::size_t I = 0; I < N; ++I)
  {
    T.block<3, 3>(Eigen::Index(3 * I), 0).setIdentity();
    T.block<3, 3>(Eigen::Index(3 * I), 3) = -cross(p.plan.nodes0[I]);
  }
  rigidModes.assign(T.data(), T.data() + T.size());
}

Status MorphPlan::systemAt(const std::vector<double>& nodePositions, double t, double& energy,
  std::vector<double>& load, std::vector<double>* stiffness) const
{
  MorphPlanImpl& p = *Impl;
  return guarded("assembling", [&]() -> Status {
    if (!p.target.set)
    {
      return Status::invalid("no target set");
    }
    Points x;
    if (Status s = readPoints(nodePositions, "node configuration", x); !s)
    {
      return s;
    }
    if (x.size() != p.plan.nodes0.size())
    {
      return Status::invalid("the node configuration has " + std::to_string(x.size()) + " nodes, the plan " +
        std::to_string(p.plan.nodes0.size()));
    }
    Eigen::VectorXd f;
    if (Status s = p.assemble(x, t, 0.0, false, stiffness != nullptr, f); !s)
    {
      return s;
    }
    energy = p.energy(x, t);
    load.assign(f.data(), f.data() + f.size());
    if (stiffness)
    {
      const Eigen::MatrixXd Kd = p.plan.system.dense();
      stiffness->assign(Kd.data(), Kd.data() + Kd.size());
    }
    return Status::success();
  });
}

Status morphFrame(const std::vector<double>& source, const std::vector<double>& target,
  const GeometryOptions& geometry, const SolverOptions& solver, double t, Frame& out)
{
  Status status;
  auto plan = MorphPlan::build(source, geometry, status);
  if (!plan)
  {
    return status;
  }
  if (Status s = plan->setSolverOptions(solver); !s)
  {
    return s;
  }
  if (Status s = plan->setTarget(target); !s)
  {
    return s;
  }
  return plan->frame(t, out);
}

std::vector<double> linearBlend(
  const std::vector<double>& source, const std::vector<double>& target, double t)
{
  std::vector<double> out(source.size());
  for (std::size_t i = 0; i < source.size() && i < target.size(); ++i)
  {
    out[i] = (1.0 - t) * source[i] + t * target[i];
  }
  return out;
}

} // namespace pointmorph
