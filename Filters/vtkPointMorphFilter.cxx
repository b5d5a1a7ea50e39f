#include "vtkPointMorphFilter.h"
#include "vtkPointMorphFilterInternals.h"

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

#include "PointMorphArrays.h"
#include "PointMorphMesh.h"
#include "PointMorphPieces.h"
#include "PointMorphProgress.h"

#include "Geometry/Correspondence.h"
#include "MorphPlan.h"
#include "Geometry/Validation.h"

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

using namespace pointmorph::filters;

namespace
{
// Tolerance as it comes (vtkPointMorphFilter.h, Plugin/PointMorph.xml): the messages about Tolerance
// speak only where a user set another.
constexpr double DefaultTolerance = 1e-3;
} // namespace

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
    // The Target is required, but said so by the filter (CheckInputs: one line naming what to pick)
    // rather than by the executive, which repeats its own message at every request.
    if (port == 1)
    {
      info->Set(vtkAlgorithm::INPUT_IS_OPTIONAL(), 1);
    }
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
    vtkPointMorphSay(true, "The output is not a vtkPolyData.");
    return 1;
  }
  output->Initialize();
  const double t = this->MorphTime(outInfo, output);

  vtkPointSet* source = vtkPointSet::GetData(inputVector[0], 0);
  vtkPointSet* target = vtkPointSet::GetData(inputVector[1], 0);
  this->Internals->RequestStamp =
    std::max({ this->GetMTime(), source ? source->GetMTime() : 0, target ? target->GetMTime() : 0 });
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
    // Collective from here: every process takes part in the normals' sum (FillOutput), its piece empty
    // or not, so that none waits for one that returned.
    const bool computed = this->PhysicalFrame(wholeSource, wholeTarget, t, frame);
    int allComputed = 0, mine = computed ? 1 : 0;
    controller->AllReduce(&mine, &allComputed, 1, vtkCommunicator::MIN_OP);
    if (allComputed)
    {
      this->FillOutput(source, t, frame, output, controller);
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
    vtkPointMorphSay(false, "Requested time " << requested << " is not finite; using t = 0.");
    return 0.0;
  }
  const double t = std::min(1.0, std::max(0.0, requested));
  if (t != requested)
  {
    vtkPointMorphSay(false,
      "Requested time " << requested << " is outside the morph range [0, 1]; "
                        << "clamped to " << t << ".");
  }
  return t;
}

//------------------------------------------------------------------------------
void vtkPointMorphFilter::Say(bool error, const std::string& message)
{
  vtkInternals& in = *this->Internals;
  if (in.SaidStamp != in.RequestStamp)
  {
    in.Said.clear();
    in.SaidStamp = in.RequestStamp;
  }
  if (!in.Said.insert((error ? "E" : "W") + message).second)
  {
    return;
  }
  if (error)
  {
    vtkErrorMacro(<< message);
  }
  else
  {
    vtkWarningMacro(<< message);
  }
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
    vtkPointMorphSay(false, stage << " cancelled; the output is empty.");
    return false;
  }
  const std::string& m = status.message;
  const bool sentence = !m.empty() && m.back() == '.';
  vtkPointMorphSay(true, stage << " failed: " << m << (sentence ? "" : ".") << " The output is empty.");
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
    vtkPointMorphSay(false,
      "The morph did not reach the Target: at t = 1 a point is "
        << endpoint << " of the bounding-box diagonal from its Target point (field data EndpointError). "
        << "Gauss-Newton stopped in another minimum of the shell energy: a Target that passes through "
           "itself, or a change too large for the continuation. "
        << (this->NumberOfNodes == 0
               ? "The automatic model (NumberOfNodes = 0) chooses its own steps: give NumberOfNodes > 0 "
                 "and raise IncrementalSteps or IterationsPerStep, "
               : "Raise IncrementalSteps or IterationsPerStep, ")
        << "or use a Target the surface can reach without passing through itself.");
  }
  if (computed && this->NumberOfNodes == 0)
  {
    // The automatic model says where it cannot meet Tolerance (once per change, as every message).
    const pointmorph::PlanStatistics& stats = this->Internals->Plan->statistics();
    const double estimate = frame.diagnostics.estimatedError;
    if ((stats.articulatedModel || stats.fixedModel) && this->Tolerance != DefaultTolerance)
    {
      // Said where a Tolerance was asked for. At the default (the automatic model as it comes) an
      // articulated pose simply gets its model, as faithful as the fixed 2048 (Benchmarks/REPORT.md):
      // a warning on every pose would teach users to ignore warnings.
      vtkPointMorphSay(false,
        "Tolerance " << this->Tolerance << " is not checked: "
                     << (stats.articulatedModel
                            ? "the automatic model (NumberOfNodes = 0) found an articulated scene (parts "
                              "turn against each other while the surface stretches at the joints), where "
                              "no path converges to a tolerance on positions, and took its articulated "
                              "model ("
                            : "no continuation step of the automatic model (NumberOfNodes = 0) converged "
                              "(a path that is not smooth at its start, as from a flat sheet), and it took "
                              "the fixed model (")
                     << stats.nodes
                     << (stats.articulatedModel ? " nodes, a few steps)"
                                                : " nodes, IncrementalSteps fixed steps)")
                     << ", whose frames carry no EstimatedError. "
                     << (stats.articulatedModel
                            ? "For the fixed model's accuracy give NumberOfNodes 2048; DetectArticulation "
                              "off makes the model loop for Tolerance anyway."
                            : "More IncrementalSteps follow the path more closely."));
    }
    else if (estimate > this->Tolerance)
    {
      const vtkIdType n = source->GetNumberOfPoints();
      vtkPointMorphSay(false,
        "Frames of this path have an EstimatedError (field data) above Tolerance "
          << this->Tolerance << ": the automatic model stopped at " << stats.nodes
          << (static_cast<vtkIdType>(stats.nodes) >= n ? " nodes, every point of the Input"
                                                       : " nodes, its node limit")
          << ", and cannot refine further. A denser Input (more points where it bends), or a larger "
             "Tolerance, is what it needs.");
    }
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
  // The triangles give the fine level each triangle's own turn (Core/Morph/FineLevel.cpp, "The
  // triangle term"); a point cloud has none.
  geometry.triangles = gathered ? internals.WholeSource.Triangles()
                                : PointMorphTrianglesOf(internals.TopologyFor(source), xyz.size() / 3);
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
  if (this->NumberOfNodes > 0 && this->Tolerance != DefaultTolerance)
  {
    vtkPointMorphSay(false,
      "Tolerance " << this->Tolerance << " has no effect with NumberOfNodes = " << this->NumberOfNodes
                   << " (the fixed model): only the automatic model (NumberOfNodes = 0) chooses its nodes "
                      "and steps for Tolerance. Set NumberOfNodes to 0 to use it.");
  }
  solver.iterationsPerStep = this->IterationsPerStep;
  solver.frameCacheBudget = this->FrameCacheBudget;
  solver.detailOffsets = this->DetailOffsets;
  solver.fineLevel = this->FineLevel;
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
  os << indent << "FineLevel: " << this->FineLevel << "\n";
  os << indent << "Basis: " << (this->Basis == LINEAR_PAPER ? "Linear (paper)" : "Quadratic") << "\n";
  os << indent << "CountSelfIntersections: " << this->CountSelfIntersections << "\n";
}
