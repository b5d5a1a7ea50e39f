#include "vtkPointMorphFilter.h"

#include "vtkAlgorithmOutput.h"
#include "vtkCellArray.h"
#include "vtkCellData.h"
#include "vtkCellType.h"
#include "vtkCommunicator.h"
#include "vtkDataArray.h"
#include "vtkDoubleArray.h"
#include "vtkFieldData.h"
#include "vtkIdList.h"
#include "vtkInformation.h"
#include "vtkInformationVector.h"
#include "vtkMultiProcessController.h"
#include "vtkIntArray.h"
#include "vtkObjectFactory.h"
#include "vtkPointData.h"
#include "vtkPointMorphSelfIntersections.h"
#include "vtkPointSet.h"
#include "vtkPoints.h"
#include "vtkPolyData.h"
#include "vtkSmartPointer.h"
#include "vtkStreamingDemandDrivenPipeline.h"
#include "vtkUnsignedCharArray.h"

#include "PointMorphMesh.h"
#include "PointMorphPieces.h"

#include "Correspondence.h"
#include "MorphPlan.h"
#include "Validation.h"

#include <algorithm>
#include <cmath>
#include <limits>
#include <memory>
#include <mutex>
#include <sstream>
#include <string>
#include <unordered_map>
#include <utility>
#include <vector>

namespace
{
/// The entry the XML panel shows for "no correspondence array".
const char* const ByIndexName = "(by index)";
/// The entry the XML panel shows for "no per-point material array".
const char* const NoArrayName = "(none)";

/// What identifies an input's state cheaply: the object and its modification times.
struct InputStamp
{
  const void* Object = nullptr;
  vtkMTimeType DataTime = 0;
  vtkMTimeType PointsTime = 0;
  std::string Extra; ///< e.g. the correspondence array name

  bool operator==(const InputStamp& o) const
  {
    return this->Object == o.Object && this->DataTime == o.DataTime && this->PointsTime == o.PointsTime &&
      this->Extra == o.Extra;
  }
};

InputStamp StampOf(vtkPointSet* input, const std::string& extra)
{
  InputStamp s;
  s.Object = input;
  s.DataTime = input->GetMTime();
  s.PointsTime = input->GetPoints() ? input->GetPoints()->GetMTime() : 0;
  if (input->GetPoints() && input->GetPoints()->GetData())
  {
    s.PointsTime = std::max(s.PointsTime, input->GetPoints()->GetData()->GetMTime());
  }
  s.Extra = extra;
  return s;
}

/// The first component of every tuple, as doubles (exact for ids up to 2^53).
std::vector<double> ValuesOf(vtkDataArray* array)
{
  std::vector<double> values(static_cast<std::size_t>(array->GetNumberOfTuples()));
  for (std::size_t j = 0; j < values.size(); ++j)
  {
    values[j] = array->GetComponent(static_cast<vtkIdType>(j), 0);
  }
  return values;
}

/// The names of a data set's point arrays, for messages: "a, b, c", or "none".
std::string PointArrayNames(vtkPointSet* data)
{
  std::ostringstream names;
  vtkPointData* pd = data->GetPointData();
  for (int a = 0; a < pd->GetNumberOfArrays(); ++a)
  {
    const char* name = pd->GetArrayName(a);
    names << (a ? ", " : "") << (name ? name : "(unnamed)");
  }
  return names.str().empty() ? std::string("none") : names.str();
}

/// The Core buffers VTK arrays hold without a copy, keyed by their data pointer. A VTK free function
/// receives only that pointer, so the vector it belongs to is found here. Never destroyed: arrays may be
/// released after static destruction began (at exit).
struct HandedBuffers
{
  std::mutex Mutex;
  std::unordered_map<void*, std::vector<double>> Buffers;
};

HandedBuffers& Handed()
{
  static HandedBuffers* handed = new HandedBuffers;
  return *handed;
}

void ReleaseHandedBuffer(void* data)
{
  HandedBuffers& handed = Handed();
  std::vector<double> released; // freed outside the lock
  {
    std::lock_guard<std::mutex> lock(handed.Mutex);
    auto it = handed.Buffers.find(data);
    if (it != handed.Buffers.end())
    {
      released = std::move(it->second);
      handed.Buffers.erase(it);
    }
  }
}

/// A double array that takes over values without copying them (a frame's arrays are each used once).
vtkSmartPointer<vtkDoubleArray> MoveToArray(const char* name, int components, std::vector<double>&& values)
{
  auto array = vtkSmartPointer<vtkDoubleArray>::New();
  array->SetName(name);
  array->SetNumberOfComponents(components);
  if (values.empty())
  {
    return array;
  }
  double* data = values.data();
  const auto size = static_cast<vtkIdType>(values.size());
  {
    HandedBuffers& handed = Handed();
    std::lock_guard<std::mutex> lock(handed.Mutex);
    handed.Buffers.emplace(data, std::move(values)); // a moved vector keeps its buffer
  }
  array->SetArray(data, size, 0, vtkAbstractArray::VTK_DATA_ARRAY_USER_DEFINED);
  array->SetArrayFreeFunction(&ReleaseHandedBuffer);
  return array;
}

/// The log-scaled energies' floor: six decades below the top of the path's range (the 99th percentile),
/// so the log colours span the whole path's pattern and the zeros (t = 0, degenerate points) sit at the
/// bottom. A path without energy (rigid) has no top: its floor is the smallest normal double.
double LogFloor(const double range[2])
{
  return range[1] > 0.0 ? 1e-6 * range[1] : std::numeric_limits<double>::min();
}

/// log10(max(e, floor)) of each value.
vtkSmartPointer<vtkDoubleArray> LogArray(const char* name, const std::vector<double>& values, double floor)
{
  auto array = vtkSmartPointer<vtkDoubleArray>::New();
  array->SetName(name);
  array->SetNumberOfTuples(static_cast<vtkIdType>(values.size()));
  for (std::size_t i = 0; i < values.size(); ++i)
  {
    array->SetValue(static_cast<vtkIdType>(i), std::log10(std::max(values[i], floor)));
  }
  return array;
}

/// A field array of one tuple of two components (a range).
void AddFieldRange(vtkFieldData* fd, const char* name, double lo, double hi)
{
  auto array = vtkSmartPointer<vtkDoubleArray>::New();
  array->SetName(name);
  array->SetNumberOfComponents(2);
  array->SetNumberOfTuples(1);
  array->SetTypedComponent(0, 0, lo);
  array->SetTypedComponent(0, 1, hi);
  fd->AddArray(array);
}

void AddFieldValue(vtkFieldData* fd, const char* name, double value)
{
  auto array = vtkSmartPointer<vtkDoubleArray>::New();
  array->SetName(name);
  array->SetNumberOfTuples(1);
  array->SetValue(0, value);
  fd->AddArray(array);
}

/// Core's progress mapped into [lo, hi] of the filter's (build 0-0.5, target 0.5-0.6, frame 0.6-1); an
/// abort request cancels Core at its next check. collective: a plan spread over processes, whose stages
/// meet in reductions; one process that stopped alone would leave the others waiting there, so an abort
/// is not taken mid-stage (progress is still reported).
pointmorph::ProgressCallback ProgressIn(vtkAlgorithm* self, double lo, double hi, bool collective)
{
  return [self, lo, hi, collective](double fraction, const char* stage) -> bool {
    self->SetProgressText(stage);
    self->UpdateProgress(lo + (hi - lo) * std::min(1.0, std::max(0.0, fraction)));
    return collective || !self->GetAbortExecute();
  };
}
} // namespace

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

vtkStandardNewMacro(vtkPointMorphFilter);

//------------------------------------------------------------------------------
vtkPointMorphFilter::vtkPointMorphFilter()
  : Internals(new vtkInternals)
{
  this->SetNumberOfInputPorts(2);
  this->SetNumberOfOutputPorts(1);
}

//------------------------------------------------------------------------------
vtkPointMorphFilter::~vtkPointMorphFilter()
{
  this->SetCorrespondenceArrayName(nullptr);
  this->SetYoungsModulusScaleArrayName(nullptr);
  this->SetThicknessArrayName(nullptr);
  delete this->Internals;
}

//------------------------------------------------------------------------------
void vtkPointMorphFilter::SetTargetConnection(vtkAlgorithmOutput* output)
{
  this->SetInputConnection(1, output);
}

//------------------------------------------------------------------------------
void vtkPointMorphFilter::SetTargetData(vtkDataObject* target)
{
  this->SetInputData(1, target);
}

//------------------------------------------------------------------------------
int vtkPointMorphFilter::FillInputPortInformation(int port, vtkInformation* info)
{
  if (port == 0 || port == 1)
  {
    info->Set(vtkAlgorithm::INPUT_REQUIRED_DATA_TYPE(), "vtkPointSet");
    return 1;
  }
  return 0;
}

//------------------------------------------------------------------------------
int vtkPointMorphFilter::RequestInformation(
  vtkInformation*, vtkInformationVector**, vtkInformationVector* outputVector)
{
  vtkInformation* outInfo = outputVector->GetInformationObject(0);
  // Report the morph parameter as time; never the inputs' own time steps.
  const int frames = std::max(2, this->NumberOfFrames);
  std::vector<double> steps(static_cast<std::size_t>(frames));
  for (int i = 0; i < frames; ++i)
  {
    steps[i] = static_cast<double>(i) / (frames - 1);
  }
  steps.back() = 1.0;
  outInfo->Set(vtkStreamingDemandDrivenPipeline::TIME_STEPS(), steps.data(), frames);
  const double range[2] = { 0.0, 1.0 };
  outInfo->Set(vtkStreamingDemandDrivenPipeline::TIME_RANGE(), range, 2);
  // Pieces > 0 are empty (see RequestData): the filter handles any piece request itself.
  outInfo->Set(vtkAlgorithm::CAN_HANDLE_PIECE_REQUEST(), 1);
  return 1;
}

//------------------------------------------------------------------------------
int vtkPointMorphFilter::RequestUpdateExtent(
  vtkInformation*, vtkInformationVector** inputVector, vtkInformationVector* outputVector)
{
  // With several processes every process asks for its own piece (the pipeline's request, passed on)
  // and RequestData gathers the whole; one process asks for the whole inputs, whatever piece is
  // requested, and pieces > 0 stay empty (a streaming writer gets the frame once).
  vtkInformation* outInfo = outputVector->GetInformationObject(0);
  const bool distributed = Distributed() != nullptr;
  const int piece = distributed && outInfo->Has(vtkStreamingDemandDrivenPipeline::UPDATE_PIECE_NUMBER())
    ? outInfo->Get(vtkStreamingDemandDrivenPipeline::UPDATE_PIECE_NUMBER())
    : 0;
  const int pieces = distributed && outInfo->Has(vtkStreamingDemandDrivenPipeline::UPDATE_NUMBER_OF_PIECES())
    ? outInfo->Get(vtkStreamingDemandDrivenPipeline::UPDATE_NUMBER_OF_PIECES())
    : 1;
  for (int port = 0; port < 2; ++port)
  {
    vtkInformation* inInfo = inputVector[port]->GetInformationObject(0);
    if (!inInfo)
    {
      continue;
    }
    // No time: a change of the morph parameter must not re-execute the upstream pipeline.
    inInfo->Remove(vtkStreamingDemandDrivenPipeline::UPDATE_TIME_STEP());
    inInfo->Set(vtkStreamingDemandDrivenPipeline::UPDATE_PIECE_NUMBER(), piece);
    inInfo->Set(vtkStreamingDemandDrivenPipeline::UPDATE_NUMBER_OF_PIECES(), pieces);
    inInfo->Set(vtkStreamingDemandDrivenPipeline::UPDATE_NUMBER_OF_GHOST_LEVELS(), 0);
  }
  return 1;
}

//------------------------------------------------------------------------------
int vtkPointMorphFilter::RequestData(
  vtkInformation*, vtkInformationVector** inputVector, vtkInformationVector* outputVector)
{
  // Errors are reported with vtkErrorMacro and give an empty output; RequestData still returns 1
  // so that the executive does not add a second, less helpful "returned failure" error.
  vtkInformation* outInfo = outputVector->GetInformationObject(0);
  vtkPolyData* output = vtkPolyData::GetData(outInfo);
  if (!output)
  {
    vtkErrorMacro("The output is not a vtkPolyData.");
    return 1;
  }
  output->Initialize();
  const double t = this->MorphTime(outInfo, output);

  vtkPointSet* source = vtkPointSet::GetData(inputVector[0], 0);
  vtkPointSet* target = vtkPointSet::GetData(inputVector[1], 0);
  if (vtkMultiProcessController* controller = Distributed())
  {
    this->DistributedFrame(controller, source, target, t, output);
    return 1;
  }
  // One process holds the whole inputs; piece 0 carries the whole frame, the others stay empty.
  const int piece = outInfo->Has(vtkStreamingDemandDrivenPipeline::UPDATE_PIECE_NUMBER())
    ? outInfo->Get(vtkStreamingDemandDrivenPipeline::UPDATE_PIECE_NUMBER())
    : 0;
  if (piece > 0 || !this->CheckParameters() || !this->CheckInputs(source, target))
  {
    return 1;
  }

  pointmorph::Frame frame;
  const bool computed = this->Method == LINEAR ? this->LinearFrame(source, target, t, frame)
                                               : this->PhysicalFrame(source, target, t, frame);
  if (computed)
  {
    this->FillOutput(source, t, frame, output);
  }
  return 1;
}

//------------------------------------------------------------------------------
vtkMultiProcessController* vtkPointMorphFilter::Distributed()
{
  vtkMultiProcessController* controller = vtkMultiProcessController::GetGlobalController();
  return controller && controller->GetNumberOfProcesses() > 1 ? controller : nullptr;
}

//------------------------------------------------------------------------------
void vtkPointMorphFilter::DistributedFrame(vtkMultiProcessController* controller, vtkPointSet* source,
  vtkPointSet* target, double t, vtkPolyData* output)
{
  // Collective: every process takes the same steps, so no process waits for one that returned early.
  int inputsOk = source && target ? 1 : 0;
  int allOk = 0;
  controller->AllReduce(&inputsOk, &allOk, 1, vtkCommunicator::MIN_OP);
  if (!allOk)
  {
    if (!inputsOk)
    {
      this->CheckInputs(source, target); // says what is wrong here
    }
    return;
  }
  vtkInternals& internals = *this->Internals;
  // The plan spread over the processes reads only points, ids, named arrays, areas and normals of the
  // whole inputs; the whole-frame paths (below) need the whole data sets with their cells.
  const bool spread = this->Method == PHYSICAL && !this->CountSelfIntersections && this->NumberOfNodes > 0;
  PointMorphGather sourceGather, targetGather;
  sourceGather.Cells = targetGather.Cells = !spread;
  sourceGather.Surface = true;
  for (const char* name : { this->YoungsModulusScaleArrayName, this->ThicknessArrayName })
  {
    if (name && *name && std::string(name) != NoArrayName)
    {
      sourceGather.Arrays.emplace_back(name);
    }
  }
  if (!this->IdArrayName().empty())
  {
    targetGather.Arrays.push_back(this->IdArrayName());
  }
  internals.WholeSource.Update(controller, source, sourceGather);
  internals.WholeTarget.Update(controller, target, targetGather);
  struct LocalInputs
  {
    vtkInternals& In;
    LocalInputs(vtkInternals& in, vtkPointSet* source, vtkPointSet* target)
      : In(in)
    {
      In.LocalSource = source;
      In.LocalTarget = target;
    }
    ~LocalInputs() { In.LocalSource = In.LocalTarget = nullptr; }
  } localInputs(internals, source, target);
  vtkPointSet* wholeSource = internals.WholeSource.Whole();
  vtkPointSet* wholeTarget = internals.WholeTarget.Whole();
  // From here on every process has the same whole inputs and takes the same decisions.
  if (!this->CheckParameters())
  {
    return;
  }
  pointmorph::Frame frame;
  if (spread)
  {
    // The plan spread over the processes: each builds and evaluates only its own points (and the
    // quadrature points), the global sums are reduced; the frame's arrays are this piece's.
    internals.SpreadOver(controller, internals.WholeSource);
    if (this->PhysicalFrame(wholeSource, wholeTarget, t, frame) && source->GetNumberOfPoints() > 0)
    {
      this->FillOutput(source, t, frame, output);
    }
    return;
  }
  // The self-intersection count needs every triangle of the frame, the automatic model (NumberOfNodes
  // 0) compares whole models of several sizes, and the linear blend is one line a point: the whole frame
  // on every process, each outputting its own points of it.
  internals.Unspread();
  const bool computed = this->Method == LINEAR ? this->LinearFrame(wholeSource, wholeTarget, t, frame)
                                               : this->PhysicalFrame(wholeSource, wholeTarget, t, frame);
  if (computed)
  {
    auto whole = vtkSmartPointer<vtkPolyData>::New();
    this->FillOutput(wholeSource, t, frame, whole);
    PointMorphExtractPiece(whole, internals.WholeSource, source, output);
  }
}

//------------------------------------------------------------------------------
double vtkPointMorphFilter::MorphTime(vtkInformation* outInfo, vtkDataObject* output)
{
  double requested = 0.0;
  if (outInfo->Has(vtkStreamingDemandDrivenPipeline::UPDATE_TIME_STEP()))
  {
    requested = outInfo->Get(vtkStreamingDemandDrivenPipeline::UPDATE_TIME_STEP());
    output->GetInformation()->Set(vtkDataObject::DATA_TIME_STEP(), requested);
  }
  if (!std::isfinite(requested))
  {
    vtkWarningMacro("Requested time " << requested << " is not finite; using t = 0.");
    return 0.0;
  }
  const double t = std::min(1.0, std::max(0.0, requested));
  if (t != requested)
  {
    vtkWarningMacro("Requested time " << requested << " is outside the morph range [0, 1]; "
                                      << "clamped to " << t << ".");
  }
  return t;
}

//------------------------------------------------------------------------------
bool vtkPointMorphFilter::Succeeded(const pointmorph::Status& status, const char* stage)
{
  if (status.ok())
  {
    return true;
  }
  if (status.code == pointmorph::Status::Code::Cancelled)
  {
    vtkWarningMacro(<< stage << " cancelled; the output is empty.");
    return false;
  }
  const std::string& m = status.message;
  const bool sentence = !m.empty() && m.back() == '.';
  vtkErrorMacro(<< stage << " failed: " << m << (sentence ? "" : ".") << " The output is empty.");
  return false;
}

//------------------------------------------------------------------------------
bool vtkPointMorphFilter::CheckParameters()
{
  // The rules live in Core (parameterRules); checked here in one go so that a bad value is reported
  // before an expensive plan is built, with every bad value named at once.
  std::vector<std::pair<const char*, double>> values = { { "NumberOfFrames", this->NumberOfFrames },
    { "Method", this->Method } };
  if (this->Method == PHYSICAL)
  {
    values.insert(values.end(),
      { { "NumberOfNodes", static_cast<double>(this->NumberOfNodes) }, { "Basis", this->Basis },
        { "NeighborhoodSize", this->NeighborhoodSize }, { "YoungsModulus", this->YoungsModulus },
        { "PoissonRatio", this->PoissonRatio }, { "Thickness", this->Thickness },
        { "IncrementalSteps", this->IncrementalSteps }, { "IterationsPerStep", this->IterationsPerStep },
        { "FrameCacheBudget", this->FrameCacheBudget }, { "Tolerance", this->Tolerance } });
  }
  return this->Succeeded(pointmorph::checkParameters(values), "Checking the parameters");
}

//------------------------------------------------------------------------------
bool vtkPointMorphFilter::CheckInputs(vtkPointSet* source, vtkPointSet* target)
{
  if (!source || !target)
  {
    vtkErrorMacro("Both inputs must be point sets (vtkPolyData, vtkUnstructuredGrid, ...): "
      << (!source ? "Input" : "Target")
      << " is missing or not a point set. For a multiblock data set apply Merge Blocks and "
         "Extract Surface first. The output is empty.");
    return false;
  }
  return true;
}

//------------------------------------------------------------------------------
std::string vtkPointMorphFilter::IdArrayName() const
{
  std::string name = this->CorrespondenceArrayName ? this->CorrespondenceArrayName : "";
  return name == ByIndexName ? std::string() : name;
}

//------------------------------------------------------------------------------
bool vtkPointMorphFilter::TargetInSourceOrder(
  vtkPointSet* source, vtkPointSet* target, std::vector<double>& xyz)
{
  const char* stage = "Matching the Target to the Input";
  const std::string idName = this->IdArrayName();
  const auto un = static_cast<std::size_t>(source->GetNumberOfPoints());
  // Global point ids (partitioned readers, D3, RedistributeDataSet) name the points whatever order the
  // pieces were merged in, so with them the correspondence is by global id (issue 12): the Target's
  // correspondence array names the Input's global ids, and without an array, two inputs that both
  // carry GlobalIds pair the points with equal global ids.
  vtkDataArray* sourceGlobal = source->GetPointData()->GetGlobalIds();
  vtkDataArray* targetGlobal = target->GetPointData()->GetGlobalIds();
  vtkDataArray* ids = nullptr;
  std::string name = idName;
  if (idName.empty() && sourceGlobal && targetGlobal)
  {
    ids = targetGlobal;
    name = targetGlobal->GetName() ? targetGlobal->GetName() : "GlobalIds";
  }
  else if (idName.empty())
  {
    pointmorph::Status counts = pointmorph::correspondenceByIndex(un, target->GetNumberOfPoints());
    if (!counts.ok())
    {
      // Core states the counts and the two ways out; the usual ways into it are ParaView's own.
      counts.message += " Usual causes of a count mismatch between two samplings of one surface: "
                        "Generate Surface Normals with Splitting on duplicates the points along sharp "
                        "edges (turn Splitting off, or apply it after Point Morph); ParaView's OBJ reader "
                        "splits vertices per face corner when the OBJ carries per-face normals (f v//vn), "
                        "for example 3301 vertices read as 19794 points. Apply Clean (Merge Points on) to "
                        "such an input before Point Morph; Clean numbers the points in the order its cells "
                        "use them, so two inputs with the same cells, cleaned alike, still correspond by "
                        "index. Two surfaces sampled differently (other counts or orders): put a Point "
                        "Correspondence filter between, PointMorph(Input=src, "
                        "Target=PointCorrespondence(Input=src, Target=tgt)).";
      return this->Succeeded(counts, stage);
    }
    xyz = PointMorphPointsOf(target);
    return true;
  }
  else
  {
    ids = target->GetPointData()->GetArray(idName.c_str());
    if (!ids)
    {
      vtkErrorMacro("CorrespondenceArrayName is '"
        << idName << "' but the Target has no numeric point array of that name (point arrays: "
        << PointArrayNames(this->Internals->LocalTarget ? this->Internals->LocalTarget : target)
        << "). Pick an existing id array or clear the name to correspond by index. The output is empty.");
      return false;
    }
  }
  if (ids->GetNumberOfComponents() != 1)
  {
    vtkErrorMacro("Correspondence array '" << name << "' has " << ids->GetNumberOfComponents()
                                           << " components; it must have one (the Input point index of "
                                              "each Target point). The output is empty.");
    return false;
  }
  std::vector<std::size_t> order;
  if (!this->Succeeded(pointmorph::correspondenceByIds(name, ValuesOf(ids), un, order,
                         sourceGlobal ? ValuesOf(sourceGlobal) : std::vector<double>()),
        stage))
  {
    return false;
  }
  xyz.resize(3 * un);
  for (std::size_t i = 0; i < un; ++i)
  {
    target->GetPoint(static_cast<vtkIdType>(order[i]), &xyz[3 * i]);
  }
  return true;
}

//------------------------------------------------------------------------------
bool vtkPointMorphFilter::LinearFrame(
  vtkPointSet* source, vtkPointSet* target, double t, pointmorph::Frame& frame)
{
  // The baseline: no cache, the points are read afresh (validated by Core like the physical ones).
  const std::vector<double> s = PointMorphPointsOf(source);
  std::vector<double> g;
  pointmorph::Points checked;
  if (!this->Succeeded(pointmorph::readPoints(s, "source", checked), "Reading the Input") ||
    !this->TargetInSourceOrder(source, target, g) ||
    !this->Succeeded(pointmorph::readPoints(g, "target", checked), "Reading the Target"))
  {
    return false;
  }
  frame.positions = pointmorph::linearBlend(s, g, t);
  frame.displacement.resize(s.size());
  for (std::size_t i = 0; i < s.size(); ++i)
  {
    frame.displacement[i] = frame.positions[i] - s[i];
  }
  this->UpdateProgress(1.0);
  return true;
}

//------------------------------------------------------------------------------
bool vtkPointMorphFilter::PhysicalFrame(
  vtkPointSet* source, vtkPointSet* target, double t, pointmorph::Frame& frame)
{
  // Each step re-uses what is still valid: the plan (source and geometry options), the solver options,
  // the target forms; a change of time only evaluates the frame from the cached states.
  const bool computed = this->UpdatePlan(source) && this->UpdateSolverOptions(source) &&
    this->UpdateTarget(source, target) &&
    this->Succeeded(
      this->Internals->Plan->frame(t, frame, ProgressIn(this, 0.6, 1.0, this->Internals->Spreading())),
      "Computing the frame");
  this->SetProgressText(nullptr);
  const double endpoint = computed ? this->Internals->Plan->statistics().endpointError : 0.0;
  if (computed && t == 1.0 && endpoint > pointmorph::MorphPlan::EndpointTolerance)
  {
    // Said at the last frame, where it shows: the frames are still the path's, but it ends elsewhere.
    vtkWarningMacro("The morph did not reach the Target: at t = 1 a point is "
      << endpoint << " of the bounding-box diagonal from its Target point (field data EndpointError). "
      << "Gauss-Newton stopped in another minimum of the shell energy: a Target that passes through "
         "itself, or a change too large for the continuation. "
      << (this->NumberOfNodes == 0
             ? "The automatic model (NumberOfNodes = 0) chooses its own steps: give NumberOfNodes > 0 "
               "and raise IncrementalSteps or IterationsPerStep, "
             : "Raise IncrementalSteps or IterationsPerStep, ")
      << "or use a Target the surface can reach without passing through itself.");
  }
  return computed;
}

//------------------------------------------------------------------------------
bool vtkPointMorphFilter::UpdatePlan(vtkPointSet* source)
{
  vtkInternals& internals = *this->Internals;
  pointmorph::GeometryOptions geometry;
  geometry.numberOfNodes = static_cast<std::size_t>(this->NumberOfNodes);
  // NumberOfNodes = 0: the automatic model (Core's nodes for the tolerance; ModelControl.cpp).
  geometry.placement =
    this->NumberOfNodes == 0 ? pointmorph::NodePlacement::Automatic : pointmorph::NodePlacement::Shape;
  geometry.neighborhoodSize = this->NeighborhoodSize;
  geometry.detectArticulation = this->DetectArticulation != 0;
  geometry.basis = this->Basis == LINEAR_PAPER ? pointmorph::Basis::Linear : pointmorph::Basis::Quadratic;
  const InputStamp stamp = StampOf(source, std::string());
  if (internals.Plan && stamp == internals.PlanSourceStamp && internals.PlanSpread == internals.Spreading())
  {
    // the areas follow the source, so the stamp covers them
    const pointmorph::GeometryOptions& built = internals.Plan->geometryOptions();
    if (built.numberOfNodes == geometry.numberOfNodes && built.placement == geometry.placement &&
      built.neighborhoodSize == geometry.neighborhoodSize && built.basis == geometry.basis &&
      built.detectArticulation == geometry.detectArticulation)
    {
      return true;
    }
  }
  internals.Plan.reset();
  internals.NodeMask = nullptr;
  internals.PlanSourceStamp = InputStamp();
  internals.PlanTargetStamp = InputStamp();
  const std::vector<double> xyz = PointMorphPointsOf(source); // Core keeps its own copy; this one is dropped
  // A whole gathered without cells brings the areas and normals its pieces' triangles add up to.
  const bool gathered = source == internals.WholeSource.Whole() && !internals.WholeSource.HasCells();
  geometry.areas =
    gathered ? internals.WholeSource.Areas() : PointMorphAreasOf(internals.TopologyFor(source), xyz);
  pointmorph::Status status;
  internals.Plan = pointmorph::MorphPlan::build(
    xyz, geometry, status, ProgressIn(this, 0.0, 0.5, internals.Spreading()), internals.Spread);
  internals.PlanSpread = internals.Spreading();
  if (!internals.Plan || !status.ok())
  {
    internals.Plan.reset();
    return this->Succeeded(status, "Building the morph plan");
  }
  bool estimated = false;
  const std::vector<double> reference = gathered
    ? internals.WholeSource.Normals(estimated)
    : PointMorphNormalsOf(source, internals.TopologyFor(source), xyz, estimated);
  if (!this->Succeeded(internals.Plan->setReferenceNormals(reference, estimated), "Orienting the normals"))
  {
    internals.Plan.reset();
    return false;
  }
  internals.PlanSourceStamp = stamp;
  return true;
}

//------------------------------------------------------------------------------
bool vtkPointMorphFilter::PerPointValues(
  vtkPointSet* source, const char* property, const char* name, std::vector<double>& values)
{
  values.clear();
  const std::string arrayName = name ? name : "";
  if (arrayName.empty() || arrayName == NoArrayName)
  {
    return true;
  }
  vtkDataArray* array = source->GetPointData()->GetArray(arrayName.c_str());
  if (!array)
  {
    vtkErrorMacro(<< property << " is '" << arrayName
                  << "' but the Input has no numeric point array of that name (point arrays: "
                  << PointArrayNames(this->Internals->LocalSource ? this->Internals->LocalSource : source)
                  << "). Pick an existing array or choose (none) for a uniform material. The output is "
                     "empty.");
    return false;
  }
  if (array->GetNumberOfComponents() != 1)
  {
    vtkErrorMacro(<< property << " '" << arrayName << "' has " << array->GetNumberOfComponents()
                  << " components; it must have one (a value per Input point). The output is empty.");
    return false;
  }
  values = ValuesOf(array);
  return true;
}

//------------------------------------------------------------------------------
bool vtkPointMorphFilter::UpdateSolverOptions(vtkPointSet* source)
{
  pointmorph::SolverOptions solver;
  solver.material.youngsModulus = this->YoungsModulus;
  solver.material.poissonRatio = this->PoissonRatio;
  solver.material.thickness = this->Thickness;
  if (!this->PerPointValues(source, "YoungsModulusScaleArrayName", this->YoungsModulusScaleArrayName,
        solver.material.youngsModulusScale) ||
    !this->PerPointValues(
      source, "ThicknessArrayName", this->ThicknessArrayName, solver.material.thicknessPerPoint))
  {
    return false;
  }
  solver.incrementalSteps = this->IncrementalSteps;
  solver.tolerance = this->NumberOfNodes == 0 ? this->Tolerance : 0.0; // steps by need: the automatic model
  solver.iterationsPerStep = this->IterationsPerStep;
  solver.frameCacheBudget = this->FrameCacheBudget;
  solver.detailOffsets = this->DetailOffsets;
  solver.computeEnergies = this->ComputeEnergies;
  pointmorph::MorphPlan& plan = *this->Internals->Plan;
  // Core keeps the cached path when the options equal the current ones.
  // A bad per-point value is found by Core; the stage names the arrays it came from.
  std::string stage = "Setting the solver options";
  if (!solver.material.youngsModulusScale.empty())
  {
    stage += std::string(" (YoungsModulusScaleArrayName '") + this->YoungsModulusScaleArrayName + "')";
  }
  if (!solver.material.thicknessPerPoint.empty())
  {
    stage += std::string(" (ThicknessArrayName '") + this->ThicknessArrayName + "')";
  }
  return this->Succeeded(plan.setSolverOptions(solver), stage.c_str());
}

//------------------------------------------------------------------------------
bool vtkPointMorphFilter::UpdateTarget(vtkPointSet* source, vtkPointSet* target)
{
  vtkInternals& internals = *this->Internals;
  const InputStamp stamp = StampOf(target, this->IdArrayName());
  if (internals.Plan->hasTarget() && stamp == internals.PlanTargetStamp)
  {
    return true;
  }
  internals.PlanTargetStamp = InputStamp();
  std::vector<double> xyz; // Core keeps its own copy; this one is dropped
  if (!this->TargetInSourceOrder(source, target, xyz) ||
    !this->Succeeded(internals.Plan->setTarget(xyz, ProgressIn(this, 0.5, 0.6, internals.Spreading())),
      "Setting the target"))
  {
    return false;
  }
  internals.PlanTargetStamp = stamp;
  return true;
}

//------------------------------------------------------------------------------
void vtkPointMorphFilter::FillOutput(
  vtkPointSet* source, double t, pointmorph::Frame& frame, vtkPolyData* output)
{
  const auto n = static_cast<std::size_t>(source->GetNumberOfPoints());
  const bool physical = this->Method == PHYSICAL;
  auto points = vtkSmartPointer<vtkPoints>::New();
  points->SetData(MoveToArray("Points", 3, std::move(frame.positions)));
  output->SetPoints(points);
  const PointMorphTopology& topo = this->Internals->TopologyFor(source);
  output->SetVerts(topo.Verts);
  output->SetLines(topo.Lines);
  output->SetPolys(topo.Polys);
  output->SetStrips(topo.Strips);

  vtkPointData* outPD = output->GetPointData();
  outPD->CopyNormalsOff(); // the source's normals do not fit the morphed shape
  outPD->PassData(source->GetPointData());
  if (topo.PassCellData)
  {
    output->GetCellData()->CopyNormalsOff();
    output->GetCellData()->PassData(source->GetCellData());
  }
  outPD->AddArray(MoveToArray("Displacement", 3, std::move(frame.displacement)));
  if (frame.normals.size() == 3 * n)
  {
    outPD->SetNormals(MoveToArray("Normals", 3, std::move(frame.normals)));
  }
  if (physical && this->Internals->Plan)
  {
    outPD->AddArray(this->Internals->NodeMaskFor(*this->Internals->Plan, static_cast<vtkIdType>(n)));
  }
  const std::pair<const char*, std::vector<double>*> energies[] = { { "StretchingEnergy",
                                                                      &frame.stretchingEnergy },
    { "BendingEnergy", &frame.bendingEnergy }, { "ResidualEnergy", &frame.residualEnergy } };
  if (physical && this->ComputeEnergies && frame.stretchingEnergy.size() == n)
  {
    outPD->AddArray(
      LogArray("LogStretchingEnergy", frame.stretchingEnergy, LogFloor(frame.stretchingEnergyRange)));
    outPD->AddArray(LogArray("LogBendingEnergy", frame.bendingEnergy, LogFloor(frame.bendingEnergyRange)));
  }
  for (const auto& [name, values] : energies)
  {
    if (physical && this->ComputeEnergies && values->size() == n)
    {
      outPD->AddArray(MoveToArray(name, 1, std::move(*values)));
    }
  }

  vtkFieldData* fd = output->GetFieldData();
  fd->PassData(source->GetFieldData());
  AddFieldValue(fd, "MorphTime", t);
  if (physical)
  {
    if (this->ComputeEnergies)
    {
      AddFieldValue(fd, "TotalStretchingEnergy", frame.totalStretchingEnergy);
      AddFieldValue(fd, "TotalBendingEnergy", frame.totalBendingEnergy);
      AddFieldValue(fd, "TotalResidualEnergy", frame.totalResidualEnergy);
      // The path's range (the same in every frame): for a colour map that holds over the whole morph.
      const std::pair<const char*, const double*> ranges[] = {
        { "StretchingEnergy", frame.stretchingEnergyRange }, { "BendingEnergy", frame.bendingEnergyRange }
      };
      for (const auto& [name, range] : ranges)
      {
        const double floor = LogFloor(range);
        AddFieldRange(fd, (std::string(name) + "Range").c_str(), range[0], range[1]);
        AddFieldRange(fd, (std::string("Log") + name + "Range").c_str(),
          std::log10(std::max(range[0], floor)), std::log10(std::max(range[1], floor)));
      }
    }
    if (this->Internals->Plan)
    {
      AddFieldValue(fd, "EndpointError", this->Internals->Plan->statistics().endpointError);
    }
    if (frame.diagnostics.estimatedError >= 0.0)
    {
      // the automatic model: the frame's estimated distance to the converged path, as Tolerance
      AddFieldValue(fd, "EstimatedError", frame.diagnostics.estimatedError);
    }
    auto solves = vtkSmartPointer<vtkIntArray>::New();
    solves->SetName("Solves");
    solves->SetNumberOfTuples(1);
    solves->SetValue(0, frame.diagnostics.solves);
    fd->AddArray(solves);
  }
  if (this->CountSelfIntersections)
  {
    this->AddSelfIntersections(output);
  }
}

//------------------------------------------------------------------------------
void vtkPointMorphFilter::AddSelfIntersections(vtkPolyData* output)
{
  // Counted on every frame (the points move); the topology is the source's, so a point cloud stays one.
  const vtkPointMorphSelfIntersections::Result found = vtkPointMorphSelfIntersections::Find(output);
  vtkInternals& internals = *this->Internals;
  if (found.Triangles == 0)
  {
    if (!(internals.NoTrianglesWarnedFor == internals.TopologyStamp))
    {
      vtkWarningMacro("CountSelfIntersections is on but the Input has no polygons or triangle strips (a "
                      "point cloud): there are no triangles whose intersections could be counted, so the "
                      "output has no SelfIntersections field data and no SelfIntersecting cell array. "
                      "Mesh the Input first (for example with Delaunay 2D or a surface reconstruction) "
                      "or turn CountSelfIntersections off.");
      internals.NoTrianglesWarnedFor = internals.TopologyStamp;
    }
    return;
  }
  auto pairs = vtkSmartPointer<vtkIntArray>::New();
  pairs->SetName("SelfIntersections");
  pairs->SetNumberOfTuples(1);
  pairs->SetValue(0, static_cast<int>(found.Pairs.size()));
  output->GetFieldData()->AddArray(pairs);
  auto partners = vtkSmartPointer<vtkIntArray>::New();
  partners->SetName("SelfIntersecting");
  partners->SetNumberOfTuples(static_cast<vtkIdType>(found.Partners.size()));
  std::copy(found.Partners.begin(), found.Partners.end(), partners->GetPointer(0));
  output->GetCellData()->AddArray(partners);
}

//------------------------------------------------------------------------------
void vtkPointMorphFilter::PrintSelf(ostream& os, vtkIndent indent)
{
  this->Superclass::PrintSelf(os, indent);
  os << indent << "NumberOfFrames: " << this->NumberOfFrames << "\n";
  os << indent << "NumberOfNodes: " << this->NumberOfNodes << "\n";
  os << indent << "Tolerance: " << this->Tolerance << "\n";
  os << indent << "DetectArticulation: " << this->DetectArticulation << "\n";
  os << indent << "NeighborhoodSize: " << this->NeighborhoodSize << "\n";
  os << indent << "YoungsModulus: " << this->YoungsModulus << "\n";
  os << indent << "PoissonRatio: " << this->PoissonRatio << "\n";
  os << indent << "Thickness: " << this->Thickness << "\n";
  os << indent << "IncrementalSteps: " << this->IncrementalSteps << "\n";
  os << indent << "IterationsPerStep: " << this->IterationsPerStep << "\n";
  os << indent << "FrameCacheBudget: " << this->FrameCacheBudget << " MiB\n";
  os << indent << "Method: " << (this->Method == LINEAR ? "Linear" : "Physical") << "\n";
  os << indent << "CorrespondenceArrayName: "
     << (this->CorrespondenceArrayName ? this->CorrespondenceArrayName : "(none)") << "\n";
  os << indent << "YoungsModulusScaleArrayName: "
     << (this->YoungsModulusScaleArrayName ? this->YoungsModulusScaleArrayName : "(none)") << "\n";
  os << indent << "ThicknessArrayName: " << (this->ThicknessArrayName ? this->ThicknessArrayName : "(none)")
     << "\n";
  os << indent << "ComputeEnergies: " << this->ComputeEnergies << "\n";
  os << indent << "DetailOffsets: " << this->DetailOffsets << "\n";
  os << indent << "Basis: " << (this->Basis == LINEAR_PAPER ? "Linear (paper)" : "Quadratic") << "\n";
  os << indent << "CountSelfIntersections: " << this->CountSelfIntersections << "\n";
}
