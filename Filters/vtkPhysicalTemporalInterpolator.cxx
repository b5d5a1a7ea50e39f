// vtkPhysicalTemporalInterpolator: a keyframe series morphed segment by segment (one vtkPointMorphFilter
// each), each segment's time warped so that the motion is continuous through the keyframes (Core's
// keyframeWarps). The filter converts times and delegates: the morph is Point Morph's.
#include "vtkPhysicalTemporalInterpolator.h"

#include "vtkCallbackCommand.h"
#include "vtkCommand.h"
#include "vtkCommunicator.h"
#include "vtkDataObject.h"
#include "vtkDoubleArray.h"
#include "vtkFieldData.h"
#include "vtkInformation.h"
#include "vtkInformationVector.h"
#include "vtkIntArray.h"
#include "vtkNew.h"
#include "vtkMultiProcessController.h"
#include "vtkObjectFactory.h"
#include "vtkPointMorphFilter.h"
#include "vtkPointSet.h"
#include "vtkPoints.h"
#include "vtkPolyData.h"
#include "vtkSmartPointer.h"
#include "vtkStreamingDemandDrivenPipeline.h"

#include "PointMorphArrays.h"

#include "Morph/KeyframeTiming.h"

#include <algorithm>
#include <array>
#include <cmath>
#include <sstream>
#include <string>
#include <vector>

using namespace pointmorph::filters;

namespace
{
// The parameter step of the finite differences that give each segment's velocity at its ends (a
// frame from the cached path costs about a millisecond; the path's Hermite interpolation is smooth
// there, so the one-sided difference is first-order accurate: 1e-3 of the rate).
constexpr double VelocityStep = 1e-3;

// Spread over MPI processes (pvbatch under mpiexec, a pvserver on several): each process holds its
// piece of every keyframe and each segment's Point Morph is collective (it gathers the whole and
// outputs each process's own points). Every decision that could end the request early is therefore
// agreed by all processes, and the warps come from global sums, so that no process waits in a
// collective that another left.
vtkMultiProcessController* Spread()
{
  vtkMultiProcessController* c = vtkMultiProcessController::GetGlobalController();
  return c && c->GetNumberOfProcesses() > 1 ? c : nullptr;
}

/// ok on every process.
bool Everywhere(bool ok)
{
  vtkMultiProcessController* c = Spread();
  if (!c)
  {
    return ok;
  }
  int mine = ok ? 1 : 0, all = 0;
  c->AllReduce(&mine, &all, 1, vtkCommunicator::MIN_OP);
  return all != 0;
}

/// The sums over every process, in place.
void SumEverywhere(std::vector<double>& values)
{
  vtkMultiProcessController* c = Spread();
  if (!c || values.empty())
  {
    return;
  }
  std::vector<double> sums(values.size());
  c->AllReduce(values.data(), sums.data(), static_cast<vtkIdType>(values.size()), vtkCommunicator::SUM_OP);
  values = sums;
}
} // namespace

struct vtkPhysicalTemporalInterpolator::vtkInternals
{
  std::vector<double> Times;                             // the input's time steps (the keyframes' times)
  std::vector<vtkSmartPointer<vtkDataObject>> Keyframes; // the inputs the segments were built from
  std::vector<vtkMTimeType> KeyframeTimes;               // and their modification times
  std::vector<vtkSmartPointer<vtkPointMorphFilter>> Segments;
  std::vector<pointmorph::SegmentWarp> Warps;
  vtkMTimeType WarpsBuilt = 0; // this->GetMTime() when the warps were computed
  std::string LastError;       // said once per change (as Point Morph's messages)
};

vtkStandardNewMacro(vtkPhysicalTemporalInterpolator);

vtkPhysicalTemporalInterpolator::vtkPhysicalTemporalInterpolator()
  : Internals(new vtkInternals)
{
  this->SetNumberOfInputPorts(1);
  this->SetNumberOfOutputPorts(1);
  this->CacheData = true; // scrubbing re-reads no keyframe
  vtkNew<vtkPointMorphFilter> defaults;
  this->NumberOfNodes = defaults->GetNumberOfNodes();
  this->Tolerance = defaults->GetTolerance();
  this->NeighborhoodSize = defaults->GetNeighborhoodSize();
  this->YoungsModulus = defaults->GetYoungsModulus();
  this->PoissonRatio = defaults->GetPoissonRatio();
  this->Thickness = defaults->GetThickness();
  this->IncrementalSteps = defaults->GetIncrementalSteps();
  this->IterationsPerStep = defaults->GetIterationsPerStep();
  this->FineLevel = defaults->GetFineLevel();
  this->ComputeEnergies = defaults->GetComputeEnergies();
}

vtkPhysicalTemporalInterpolator::~vtkPhysicalTemporalInterpolator() = default;

int vtkPhysicalTemporalInterpolator::FillInputPortInformation(int, vtkInformation* info)
{
  info->Set(vtkAlgorithm::INPUT_REQUIRED_DATA_TYPE(), "vtkPointSet");
  return 1;
}

int vtkPhysicalTemporalInterpolator::FillOutputPortInformation(int, vtkInformation* info)
{
  info->Set(vtkDataObject::DATA_TYPE_NAME(), "vtkPolyData");
  return 1;
}

int vtkPhysicalTemporalInterpolator::RequestDataObject(
  vtkInformation*, vtkInformationVector**, vtkInformationVector* outputVector)
{
  vtkInformation* outInfo = outputVector->GetInformationObject(0);
  if (!vtkPolyData::SafeDownCast(outInfo->Get(vtkDataObject::DATA_OBJECT())))
  {
    auto output = vtkSmartPointer<vtkPolyData>::New();
    outInfo->Set(vtkDataObject::DATA_OBJECT(), output);
  }
  return 1;
}

int vtkPhysicalTemporalInterpolator::RequestInformation(
  vtkInformation*, vtkInformationVector** inputVector, vtkInformationVector* outputVector)
{
  vtkInformation* inInfo = inputVector[0]->GetInformationObject(0);
  vtkInformation* outInfo = outputVector->GetInformationObject(0);
  std::vector<double>& times = this->Internals->Times;
  times.clear();
  if (inInfo->Has(vtkStreamingDemandDrivenPipeline::TIME_STEPS()))
  {
    const double* steps = inInfo->Get(vtkStreamingDemandDrivenPipeline::TIME_STEPS());
    times.assign(steps, steps + inInfo->Length(vtkStreamingDemandDrivenPipeline::TIME_STEPS()));
  }
  outInfo->Remove(vtkStreamingDemandDrivenPipeline::TIME_STEPS());
  outInfo->Remove(vtkStreamingDemandDrivenPipeline::TIME_RANGE());
  if (times.size() < 2 || !std::is_sorted(times.begin(), times.end()) ||
    std::adjacent_find(times.begin(), times.end()) != times.end())
  {
    return 1; // Execute says what is wrong, once it has the data
  }
  this->NumberOfCacheEntries = static_cast<unsigned int>(times.size());
  const double range[2] = { times.front(), times.back() };
  outInfo->Set(vtkStreamingDemandDrivenPipeline::TIME_RANGE(), range, 2);
  std::vector<double> steps;
  if (this->DiscreteTimeStepInterval > 0.0)
  {
    const double span = range[1] - range[0];
    const long long count = std::min<long long>(
      100000, static_cast<long long>(std::floor(span / this->DiscreteTimeStepInterval + 1e-9)));
    for (long long i = 0; i <= count; ++i)
    {
      steps.push_back(range[0] + static_cast<double>(i) * this->DiscreteTimeStepInterval);
    }
  }
  else if (this->ResampleFactor > 0)
  {
    for (std::size_t k = 0; k + 1 < times.size(); ++k)
    {
      for (int i = 0; i < this->ResampleFactor; ++i)
      {
        steps.push_back(times[k] + (times[k + 1] - times[k]) * static_cast<double>(i) / this->ResampleFactor);
      }
    }
    steps.push_back(times.back());
  }
  if (!steps.empty())
  {
    outInfo->Set(
      vtkStreamingDemandDrivenPipeline::TIME_STEPS(), steps.data(), static_cast<int>(steps.size()));
  }
  return 1;
}

int vtkPhysicalTemporalInterpolator::RequestUpdateExtent(
  vtkInformation*, vtkInformationVector** inputVector, vtkInformationVector*)
{
  // Every keyframe, whatever time is shown: the base class fetches them one by one, once, and serves
  // them from its cache afterwards. A non-temporal input is asked for what it has.
  vtkInformation* inInfo = inputVector[0]->GetInformationObject(0);
  std::vector<double> wanted = this->Internals->Times;
  if (wanted.empty())
  {
    wanted.push_back(0.0);
  }
  inInfo->Set(vtkMultiTimeStepAlgorithm::UPDATE_TIME_STEPS(), wanted.data(), static_cast<int>(wanted.size()));
  return 1;
}

bool vtkPhysicalTemporalInterpolator::BuildSegments(const std::vector<vtkSmartPointer<vtkDataObject>>& inputs)
{
  vtkInternals& in = *this->Internals;
  bool same = in.Keyframes.size() == inputs.size() && !in.Segments.empty();
  for (std::size_t k = 0; same && k < inputs.size(); ++k)
  {
    same = in.Keyframes[k] == inputs[k] && in.KeyframeTimes[k] == inputs[k]->GetMTime();
  }
  if (same)
  {
    return true;
  }
  in.Segments.clear();
  in.Keyframes.clear();
  in.KeyframeTimes.clear();
  in.Warps.clear();
  std::vector<vtkSmartPointer<vtkPointSet>> copies;
  for (const auto& input : inputs)
  {
    vtkPointSet* points = vtkPointSet::SafeDownCast(input);
    if (!points)
    {
      return false;
    }
    vtkSmartPointer<vtkPointSet> copy;
    copy.TakeReference(points->NewInstance());
    copy->ShallowCopy(points); // the segments' inputs: the keyframes as they are now
    copies.push_back(copy);
  }
  for (std::size_t k = 0; k + 1 < copies.size(); ++k)
  {
    auto segment = vtkSmartPointer<vtkPointMorphFilter>::New();
    segment->SetInputData(copies[k]);
    segment->SetTargetData(copies[k + 1]);
    in.Segments.push_back(segment);
  }
  in.Keyframes = inputs;
  for (const auto& input : inputs)
  {
    in.KeyframeTimes.push_back(input->GetMTime());
  }
  return true;
}

bool vtkPhysicalTemporalInterpolator::ComputeWarps()
{
  vtkInternals& in = *this->Internals;
  const std::size_t segments = in.Segments.size();
  std::vector<double> durations;
  // The velocities' inner products at each interior keyframe (e.e, e.s, s.s with e the end velocity of
  // the segment before it and s the start velocity of the one after), summed over the processes; only
  // the last segment's end velocity is kept.
  std::vector<double> products, lastEnd;
  auto positions = [](vtkPointMorphFilter* f, double s, std::vector<double>& xyz) {
    f->UpdateTimeStep(s);
    vtkPolyData* out = f->GetOutput();
    const vtkIdType n = out->GetNumberOfPoints();
    xyz.resize(static_cast<std::size_t>(3 * n));
    for (vtkIdType i = 0; i < n; ++i)
    {
      out->GetPoint(i, &xyz[static_cast<std::size_t>(3 * i)]);
    }
    return n > 0;
  };
  // A segment's own progress (its plan, forms and path: the first frame) as this filter's share k.
  struct Share
  {
    vtkPhysicalTemporalInterpolator* Self;
    double Low, Width, Reached;
  } share{ this, 0.0, 0.0, 0.0 };
  auto forward = vtkSmartPointer<vtkCallbackCommand>::New();
  forward->SetClientData(&share);
  forward->SetCallback([](vtkObject* caller, unsigned long, void* clientData, void*) {
    auto* s = static_cast<Share*>(clientData);
    const double p = vtkAlgorithm::SafeDownCast(caller)->GetProgress();
    // A segment's later frames start their own progress at 0 again: never report backwards.
    s->Reached = std::max(s->Reached, s->Low + s->Width * p);
    s->Self->UpdateProgress(s->Reached);
    if (s->Self->GetAbortExecute())
    {
      vtkAlgorithm::SafeDownCast(caller)->SetAbortExecute(1); // honoured inside the segment's solve
    }
  });
  for (std::size_t k = 0; k < segments; ++k)
  {
    if (!Everywhere(!this->GetAbortExecute()))
    {
      return false;
    }
    vtkPointMorphFilter* f = in.Segments[k];
    share.Low = 0.95 * static_cast<double>(k) / static_cast<double>(segments);
    share.Width = 0.95 / static_cast<double>(segments);
    const unsigned long tag = f->AddObserver(vtkCommand::ProgressEvent, forward);
    std::vector<double> a0, a1, b0, b1;
    // The first frame solves the segment's path (its progress is the filter's, scaled). Every process
    // asks for the same four frames (collective with several); a process with an empty piece gets
    // empty frames.
    positions(f, VelocityStep, a1);
    positions(f, 0.0, a0);
    positions(f, 1.0 - VelocityStep, b0);
    positions(f, 1.0, b1);
    f->RemoveObserver(tag);
    f->SetAbortExecute(0);
    const bool consistent = a0.size() == a1.size() && b0.size() == b1.size() && a0.size() == b0.size();
    std::vector<double> count{ static_cast<double>(consistent ? a0.size() / 3 : 0) };
    SumEverywhere(count);
    if (!Everywhere(consistent && !this->GetAbortExecute()) || count[0] == 0.0)
    {
      if (!this->GetAbortExecute())
      {
        vtkErrorMacro(<< "the morph from keyframe " << k << " (time " << in.Times[k] << ") to keyframe "
                      << k + 1 << " (time " << in.Times[k + 1]
                      << ") failed: Point Morph's message above says why");
      }
      return false;
    }
    for (std::size_t i = 0; i < a0.size(); ++i)
    {
      a1[i] = (a1[i] - a0[i]) / VelocityStep;
      b1[i] = (b1[i] - b0[i]) / VelocityStep;
    }
    // The velocities relative to their mean: the warps match the rates of deformation (and of turn).
    // A segment moves its centroid at one speed along its path (Point Morph's rigid placement), which
    // is no property of the deformation; with it the fit left a 4.7% jump in the bend rate of the
    // non-uniform strip series, without it 0.06% (TestPhysicalTemporalInterpolator).
    std::vector<double> sums(6, 0.0);
    for (std::size_t i = 0; i < a1.size(); ++i)
    {
      sums[i % 3] += a1[i];
      sums[3 + i % 3] += b1[i];
    }
    SumEverywhere(sums);
    for (std::size_t i = 0; i < a1.size(); ++i)
    {
      a1[i] -= sums[i % 3] / count[0];
      b1[i] -= sums[3 + i % 3] / count[0];
    }
    if (k > 0)
    {
      double ee = 0.0, es = 0.0, ss = 0.0;
      for (std::size_t i = 0; i < std::min(lastEnd.size(), a1.size()); ++i)
      {
        ee += lastEnd[i] * lastEnd[i];
        es += lastEnd[i] * a1[i];
        ss += a1[i] * a1[i];
      }
      products.insert(products.end(), { ee, es, ss });
    }
    lastEnd = std::move(b1);
    durations.push_back(in.Times[k + 1] - in.Times[k]);
    share.Reached = 0.95 * static_cast<double>(k + 1) / static_cast<double>(segments);
    this->UpdateProgress(share.Reached);
  }
  SumEverywhere(products);
  std::vector<std::array<double, 3>> perKeyframe;
  for (std::size_t j = 0; j + 2 < products.size(); j += 3)
  {
    perKeyframe.push_back({ products[j], products[j + 1], products[j + 2] });
  }
  in.Warps = pointmorph::keyframeWarpsFromProducts(durations, perKeyframe);
  in.WarpsBuilt = this->GetMTime();
  return true;
}

int vtkPhysicalTemporalInterpolator::Execute(vtkInformation*,
  const std::vector<vtkSmartPointer<vtkDataObject>>& inputs, vtkInformationVector* outputVector)
{
  vtkInformation* outInfo = outputVector->GetInformationObject(0);
  vtkPolyData* output = vtkPolyData::SafeDownCast(outInfo->Get(vtkDataObject::DATA_OBJECT()));
  if (!output)
  {
    return 0;
  }
  output->Initialize();
  vtkInternals& in = *this->Internals;
  // The input as a series: two or more increasing times, point sets of one size.
  std::ostringstream problem;
  const std::vector<double>& times = in.Times;
  if (times.size() < 2)
  {
    problem << "the Input has " << (times.empty() ? "no time steps (it is not temporal)" : "one time step")
            << "; Physical Temporal Interpolator needs a series of two or more keyframes: open a file "
               "series, a .pvd or another temporal reader, or use Point Morph for two shapes";
  }
  else if (!std::is_sorted(times.begin(), times.end()) ||
    std::adjacent_find(times.begin(), times.end()) != times.end())
  {
    problem << "the Input's time steps are not strictly increasing; give each keyframe its own time";
  }
  else if (inputs.size() != times.size())
  {
    problem << "the Input gave " << inputs.size() << " data sets for " << times.size() << " time steps";
  }
  else
  {
    for (std::size_t k = 0; k < inputs.size() && problem.str().empty(); ++k)
    {
      vtkPointSet* points = vtkPointSet::SafeDownCast(inputs[k]);
      vtkPointSet* first = vtkPointSet::SafeDownCast(inputs[0]);
      if (!points || !first)
      {
        problem << "the keyframe at time " << times[k]
                << " is not a point set (a polydata, an unstructured grid): extract a surface first";
      }
      else if (points->GetNumberOfPoints() != first->GetNumberOfPoints())
      {
        problem << "the keyframe at time " << times[k] << " has " << points->GetNumberOfPoints()
                << " points, the first " << first->GetNumberOfPoints()
                << ": every keyframe must have the same points in the same order (use Point Correspondence "
                   "to bring a keyframe into the first's order)";
      }
    }
  }
  if (!Everywhere(problem.str().empty()))
  {
    if (!problem.str().empty() && problem.str() != in.LastError)
    {
      vtkErrorMacro(<< problem.str());
      in.LastError = problem.str();
    }
    return 1; // empty output (on every process: one's piece was wrong)
  }
  in.LastError.clear();
  if (!Everywhere(this->BuildSegments(inputs)))
  {
    return 1;
  }
  for (vtkPointMorphFilter* f : in.Segments)
  {
    f->SetNumberOfNodes(this->NumberOfNodes);
    f->SetTolerance(this->Tolerance);
    f->SetNeighborhoodSize(this->NeighborhoodSize);
    f->SetYoungsModulus(this->YoungsModulus);
    f->SetPoissonRatio(this->PoissonRatio);
    f->SetThickness(this->Thickness);
    f->SetIncrementalSteps(this->IncrementalSteps);
    f->SetIterationsPerStep(this->IterationsPerStep);
    f->SetFineLevel(this->FineLevel);
    f->SetComputeEnergies(this->ComputeEnergies);
  }
  if (!Everywhere(in.Warps.size() == in.Segments.size() && in.WarpsBuilt == this->GetMTime()))
  {
    if (!this->ComputeWarps())
    {
      in.Warps.clear();
      return 1;
    }
  }
  // The requested time, clamped to the series; its segment and the warped parameter there.
  double tau = outInfo->Has(vtkStreamingDemandDrivenPipeline::UPDATE_TIME_STEP())
    ? outInfo->Get(vtkStreamingDemandDrivenPipeline::UPDATE_TIME_STEP())
    : times.front();
  tau = std::min(times.back(), std::max(times.front(), tau));
  const std::size_t k = std::min<std::size_t>(times.size() - 2,
    static_cast<std::size_t>(std::upper_bound(times.begin(), times.end(), tau) - times.begin()) - 1);
  const double u = (tau - times[k]) / (times[k + 1] - times[k]);
  // At a keyframe the segment's own end: the keyframe itself.
  const double s = tau == times[k] ? 0.0 : tau == times[k + 1] ? 1.0 : in.Warps[k].at(u);
  vtkPointMorphFilter* segment = in.Segments[k];
  segment->UpdateTimeStep(s);
  output->ShallowCopy(segment->GetOutput());
  std::vector<double> shown{ static_cast<double>(output->GetNumberOfPoints()) };
  SumEverywhere(shown); // a process's piece may be empty; the frame may not
  if (shown[0] == 0.0)
  {
    vtkErrorMacro(<< "the morph from keyframe " << k << " to keyframe " << k + 1
                  << " gave no frame: Point Morph's message above says why");
    return 1;
  }
  // The segment's field arrays are its own objects: replace, do not modify them.
  auto fd = vtkSmartPointer<vtkFieldData>::New();
  fd->ShallowCopy(output->GetFieldData());
  output->SetFieldData(fd);
  AddFieldValue(fd, "SeriesTime", tau);
  auto keyframe = vtkSmartPointer<vtkIntArray>::New();
  keyframe->SetName("Keyframe");
  keyframe->SetNumberOfTuples(1);
  keyframe->SetValue(0, static_cast<int>(k));
  fd->AddArray(keyframe);
  output->GetInformation()->Set(vtkDataObject::DATA_TIME_STEP(), tau);
  this->UpdateProgress(1.0);
  return 1;
}

void vtkPhysicalTemporalInterpolator::PrintSelf(ostream& os, vtkIndent indent)
{
  this->Superclass::PrintSelf(os, indent);
  os << indent << "DiscreteTimeStepInterval: " << this->DiscreteTimeStepInterval << "\n";
  os << indent << "ResampleFactor: " << this->ResampleFactor << "\n";
  os << indent << "NumberOfNodes: " << this->NumberOfNodes << "\n";
  os << indent << "Tolerance: " << this->Tolerance << "\n";
  os << indent << "Keyframes: " << this->Internals->Times.size() << "\n";
}
