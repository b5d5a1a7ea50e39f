// vtkPointMorphFilter's private state: the plan, the stamps of what it was built from, the output's
// topology and the inputs as gathered over processes. Included by the filter's .cxx files only.
#pragma once

#include "vtkPointMorphFilter.h"

#include "vtkCommunicator.h"
#include "vtkMultiProcessController.h"

#include "PointMorphInputStamp.h"
#include "PointMorphMesh.h"
#include "PointMorphPieces.h"

#include "MorphPlan.h"

#include <memory>
#include <set>
#include <sstream>
#include <string>
#include <vector>

// An error (or a warning) said once per change of the inputs or the properties: vtkPointMorphFilter::Say.
#define vtkPointMorphSay(error, x)                                                                           \
  do                                                                                                         \
  {                                                                                                          \
    std::ostringstream pointMorphMessage;                                                                    \
    pointMorphMessage << x;                                                                                  \
    this->Say(error, pointMorphMessage.str());                                                               \
  } while (false)

using pointmorph::filters::InputStamp;
using pointmorph::filters::StampOf;

//------------------------------------------------------------------------------
class vtkPointMorphFilter::vtkInternals
{
public:
  // The inputs as this process has them, during RequestData: messages that name their point arrays
  // list these, since the gathered wholes hold only the arrays the morph reads (with MPI: GlobalIds and
  // the named ones).
  vtkPointSet* LocalSource = nullptr;
  vtkPointSet* LocalTarget = nullptr;
  // the output cells, derived from the source
  InputStamp TopologyStamp;
  PointMorphTopology Topology;
  // the topology that CountSelfIntersections last warned about (it has no triangles): once per source
  InputStamp NoTrianglesWarnedFor;
  // What has been said (Say) since the inputs or the properties last changed: RequestStamp is the
  // newest modification time among the filter and its inputs at this request, SaidStamp the one the
  // messages in Said were said at.
  vtkMTimeType RequestStamp = 0;
  vtkMTimeType SaidStamp = 0;
  std::set<std::string> Said;

  const PointMorphTopology& TopologyFor(vtkPointSet* source)
  {
    const InputStamp stamp = StampOf(source, std::string());
    if (!(stamp == this->TopologyStamp))
    {
      this->Topology = PointMorphTopologyOf(source);
      this->TopologyStamp = stamp;
    }
    return this->Topology;
  }

  // with several processes: the whole inputs, gathered from every process's piece
  PointMorphWholeInput WholeSource;
  PointMorphWholeInput WholeTarget;

  // the Core plan holds the only copy of the source and target points; the stamps say which inputs
  std::unique_ptr<pointmorph::MorphPlan> Plan;
  InputStamp PlanSourceStamp;
  InputStamp PlanTargetStamp;

  // With several processes (DistributedFrame): this process's points of the whole source, whether it
  // counts each, and the reduction over the processes; the plan then evaluates only those points.
  // Spread.reduce is empty when the plan is not spread (one process, or a whole frame on every process).
  pointmorph::Distribution Spread;
  bool PlanSpread = false;
  // The gathered whole Spread.points refers to: each gather makes its whole while the previous one is
  // still held, so two successive wholes never share an address.
  const void* SpreadWhole = nullptr;

  void SpreadOver(vtkMultiProcessController* controller, const PointMorphWholeInput& whole)
  {
    if (this->Spreading() && this->SpreadWhole == whole.Whole())
    {
      return; // the same gather: the same points (not copied again on every frame)
    }
    this->SpreadWhole = whole.Whole();
    this->Spread.points.assign(whole.LocalToWhole().begin(), whole.LocalToWhole().end());
    this->Spread.counted = whole.LocalCounted();
    this->Spread.reduce = [controller](double* values, std::size_t count, pointmorph::ReduceOp op) {
      const std::vector<double> mine(values, values + count);
      const int operation = op == pointmorph::ReduceOp::Sum ? vtkCommunicator::SUM_OP
        : op == pointmorph::ReduceOp::Min                   ? vtkCommunicator::MIN_OP
                                                            : vtkCommunicator::MAX_OP;
      controller->AllReduce(mine.data(), values, static_cast<vtkIdType>(count), operation);
    };
  }
  void Unspread()
  {
    this->Spread = pointmorph::Distribution();
    this->SpreadWhole = nullptr;
  }
  bool Spreading() const { return static_cast<bool>(this->Spread.reduce); }

  // 1 at the points the plan chose as simulation nodes, 0 elsewhere (the paper's Figure 6: where the
  // model spent its nodes), at the output's points; made once per plan (UpdatePlan drops it with the
  // plan), shared by every frame's output.
  vtkSmartPointer<vtkUnsignedCharArray> NodeMask;
  std::vector<std::size_t> MaskNodes; // the nodes NodeMask marks

  vtkUnsignedCharArray* NodeMaskFor(const pointmorph::MorphPlan& plan, vtkIdType n)
  {
    // The automatic model may choose other nodes for a new target or tolerance: the mask follows them.
    if (!this->NodeMask || this->MaskNodes != plan.nodeIndices())
    {
      this->MaskNodes = plan.nodeIndices();
      std::vector<unsigned char> isNode(plan.statistics().surfels, 0);
      for (std::size_t i : plan.nodeIndices())
      {
        isNode[i] = 1;
      }
      this->NodeMask = vtkSmartPointer<vtkUnsignedCharArray>::New();
      this->NodeMask->SetName("SimulationNode");
      this->NodeMask->SetNumberOfTuples(n);
      for (vtkIdType k = 0; k < n; ++k)
      {
        const std::size_t p =
          this->Spreading() ? this->Spread.points[static_cast<std::size_t>(k)] : static_cast<std::size_t>(k);
        this->NodeMask->SetValue(k, isNode[p]);
      }
    }
    return this->NodeMask;
  }
};
