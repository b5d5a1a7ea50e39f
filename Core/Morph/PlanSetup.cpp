// PointMorph Core, Morph, stage 1: the morph's model. Which nodes it takes (by shape at build, by need
// at setTarget: the rigid-fit residual of each cluster), the model on them (Shell/ShellSetup.cpp), and
// the frames' orientation from the caller's normals.
#include "Morph/MorphPlanImpl.h"

#include "Geometry/Neighborhoods.h"
#include "Geometry/NodeSampling.h"
#include "Numerics/Parallel.h"

#include <Eigen/Dense>

#include <cmath>
#include <numeric>
#include <string>

namespace pointmorph
{

namespace
{
// Nodes by need never go below this many (a well-posed shell with K = 24 neighbours per surfel).
constexpr std::size_t MinimumNeedNodes = 64;
} // namespace

// Plan: the source measured; nodes by shape and the model on them, or (nodes by need, the automatic
// model) the nodes chosen at setTarget.
Status MorphPlanImpl::buildPlan(const ProgressCallback& progress)
{
  measureSource();
  if (plan.geometry.placement == NodePlacement::Need || plan.geometry.placement == NodePlacement::Automatic)
  {
    // The nodes follow the deformation: chosen by setTarget (placeNodesByNeed; prepareAutomaticModel,
    // ModelControl.cpp, which first decides whether the scene is articulated).
    return Status::success();
  }
  return buildByShape(modelNeighbours(), progress);
}

// Nodes by need: the target is known, so each cluster's rigid-fit residual says how far it is from
// moving rigidly. Rebuilds the model only when the nodes differ from the current ones (a new target
// that asks for the same nodes keeps the shape functions, quadrature and symbolic analysis).
Status MorphPlanImpl::placeNodesByNeed(const ProgressCallback& progress)
{
  const std::size_t n = plan.source.size();
  NeedClustering rule;
  rule.floor = plan.geometry.needFloor;
  if (plan.geometry.numberOfNodes > 0)
  {
    rule.minCount = rule.maxCount = plan.geometry.numberOfNodes;
  }
  else
  {
    rule.maxCount = std::min(n, AutomaticNodeLimit);
    rule.minCount = std::min(n, MinimumNeedNodes);
    rule.stopBelow = plan.geometry.needStop * double(n);
  }
  std::vector<std::size_t> nodes = selectNodesByNeed(plan.source, target.points, rule);
  if (!plan.surfels.empty() && nodes == plan.nodeIndex)
  {
    return Status::success();
  }
  return buildReadyModel(std::move(nodes), progress);
}

Status MorphPlanImpl::buildReadyModel(std::vector<std::size_t> nodes, const ProgressCallback& progress)
{
  if (Status s = buildModel(std::move(nodes), modelNeighbours(), progress); !s)
  {
    // A model left half built (cancelled, or degenerate) must not pass for one the next target keeps.
    plan.surfels.clear();
    plan.nodeIndex.clear();
    plan.nodes0.clear();
    return s;
  }
  prepareMaterial();
  orient();
  return Status::success();
}

void MorphPlanImpl::orient()
{
  const std::size_t m = plan.surfels.size();
  orientation.sign.clear();
  orientation.reference.clear();
  const std::vector<double>& given = orientation.given;
  if (given.size() != 3 * plan.source.size() || m == 0)
  {
    return;
  }
  std::vector<std::int8_t> sign(m, 1);
  std::vector<Eigen::Vector3d> reference(m, Eigen::Vector3d::Zero());
  const double trust = std::cos(MorphPlan::EstimatedNormalTrust);
  for (std::size_t q = 0; q < m; ++q)
  {
    const double* g = given.data() + 3 * plan.points[q];
    const Eigen::Vector3d r(g[0], g[1], g[2]);
    const double d = r.dot(plan.surfels[q].normal0);
    sign[q] = std::isfinite(d) && d < 0.0 ? -1 : 1;
    const double length = r.norm();
    // An estimate is used only where the chart disagrees with it (MorphPlan::EstimatedNormalTrust).
    if (std::isfinite(length) && length > 0.0 && (!orientation.estimated || std::abs(d) / length < trust))
    {
      reference[q] = r / length;
    }
  }
  orientation.sign = std::move(sign);
  orientation.reference = std::move(reference);
}

} // namespace pointmorph
