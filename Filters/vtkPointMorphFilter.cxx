#include "vtkPointMorphFilter.h"

#include "vtkAlgorithmOutput.h"
#include "vtkCellArray.h"
#include "vtkCellData.h"
#include "vtkCellType.h"
#include "vtkDataArray.h"
#include "vtkDoubleArray.h"
#include "vtkFieldData.h"
#include "vtkIdList.h"
#include "vtkInformation.h"
#include "vtkInformationVector.h"
#include "vtkIntArray.h"
#include "vtkObjectFactory.h"
#include "vtkPointData.h"
#include "vtkPointSet.h"
#include "vtkPoints.h"
#include "vtkPolyData.h"
#include "vtkSmartPointer.h"
#include "vtkStreamingDemandDrivenPipeline.h"

#include "MorphPlan.h"

#include <algorithm>
#include <cmath>
#include <cstring>
#include <memory>
#include <sstream>
#include <string>
#include <vector>

namespace
{
/// The entry the XML panel shows for "no correspondence array".
const char* const ByIndexName = "(by index)";

/// The polygonal cells the output carries, derived from the source once per source change.
struct OutputTopology
{
  vtkSmartPointer<vtkCellArray> Verts;
  vtkSmartPointer<vtkCellArray> Lines;
  vtkSmartPointer<vtkCellArray> Polys;
  vtkSmartPointer<vtkCellArray> Strips;
  bool PassCellData = false; ///< true when the cells are the source's own (vtkPolyData source)
};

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

std::vector<double> PointsOf(vtkPointSet* input)
{
  const vtkIdType n = input->GetNumberOfPoints();
  std::vector<double> xyz(static_cast<std::size_t>(3 * n));
  for (vtkIdType i = 0; i < n; ++i)
  {
    input->GetPoint(i, &xyz[static_cast<std::size_t>(3 * i)]);
  }
  return xyz;
}

/// Index of the first non-finite coordinate's point, or -1.
vtkIdType FirstNonFinite(const std::vector<double>& xyz)
{
  for (std::size_t i = 0; i < xyz.size(); ++i)
  {
    if (!std::isfinite(xyz[i]))
    {
      return static_cast<vtkIdType>(i / 3);
    }
  }
  return -1;
}

double TriangleArea(const double* a, const double* b, const double* c)
{
  const double u[3] = { b[0] - a[0], b[1] - a[1], b[2] - a[2] };
  const double v[3] = { c[0] - a[0], c[1] - a[1], c[2] - a[2] };
  const double w[3] = { u[1] * v[2] - u[2] * v[1], u[2] * v[0] - u[0] * v[2], u[0] * v[1] - u[1] * v[0] };
  return 0.5 * std::sqrt(w[0] * w[0] + w[1] * w[1] + w[2] * w[2]);
}

/// Builds the output cells from the source: a polydata's own cells, the 0/1/2-D cells of any other
/// point set, or one vertex per point when there are no usable cells.
OutputTopology TopologyOf(vtkPointSet* source)
{
  OutputTopology topo;
  const vtkIdType n = source->GetNumberOfPoints();
  if (auto* pd = vtkPolyData::SafeDownCast(source))
  {
    topo.Verts = pd->GetVerts();
    topo.Lines = pd->GetLines();
    topo.Polys = pd->GetPolys();
    topo.Strips = pd->GetStrips();
    topo.PassCellData = true;
  }
  else if (source->GetNumberOfCells() > 0)
  {
    topo.Verts = vtkSmartPointer<vtkCellArray>::New();
    topo.Lines = vtkSmartPointer<vtkCellArray>::New();
    topo.Polys = vtkSmartPointer<vtkCellArray>::New();
    topo.Strips = vtkSmartPointer<vtkCellArray>::New();
    auto ids = vtkSmartPointer<vtkIdList>::New();
    for (vtkIdType c = 0; c < source->GetNumberOfCells(); ++c)
    {
      source->GetCellPoints(c, ids);
      switch (source->GetCellType(c))
      {
        case VTK_VERTEX:
        case VTK_POLY_VERTEX:
          topo.Verts->InsertNextCell(ids);
          break;
        case VTK_LINE:
        case VTK_POLY_LINE:
          topo.Lines->InsertNextCell(ids);
          break;
        case VTK_TRIANGLE:
        case VTK_QUAD:
        case VTK_POLYGON:
          topo.Polys->InsertNextCell(ids);
          break;
        case VTK_PIXEL:
        {
          // pixel order 0 1 3 2 is not a polygon loop
          const vtkIdType q[4] = { ids->GetId(0), ids->GetId(1), ids->GetId(3), ids->GetId(2) };
          topo.Polys->InsertNextCell(4, q);
          break;
        }
        case VTK_TRIANGLE_STRIP:
          topo.Strips->InsertNextCell(ids);
          break;
        default: // 3-D and higher-order cells are not carried
          break;
      }
    }
  }
  const bool noCells = (!topo.Verts || topo.Verts->GetNumberOfCells() == 0) &&
    (!topo.Lines || topo.Lines->GetNumberOfCells() == 0) &&
    (!topo.Polys || topo.Polys->GetNumberOfCells() == 0) &&
    (!topo.Strips || topo.Strips->GetNumberOfCells() == 0);
  if (noCells && n > 0)
  {
    // a point cloud: one vertex per point so that it renders
    topo = OutputTopology();
    topo.Verts = vtkSmartPointer<vtkCellArray>::New();
    topo.Verts->AllocateExact(n, n);
    for (vtkIdType i = 0; i < n; ++i)
    {
      topo.Verts->InsertNextCell(1, &i);
    }
  }
  return topo;
}

/// Per-point areas: one third of the area of every incident triangle (polygons fan-triangulated).
/// Empty when some point touches no triangle (then Core estimates areas from the neighbourhoods).
std::vector<double> AreasOf(const OutputTopology& topo, const std::vector<double>& xyz)
{
  const std::size_t n = xyz.size() / 3;
  std::vector<double> areas(n, 0.0);
  bool any = false;
  auto addTriangle = [&](vtkIdType a, vtkIdType b, vtkIdType c) {
    if (a < 0 || b < 0 || c < 0 || static_cast<std::size_t>(std::max({ a, b, c })) >= n)
    {
      return;
    }
    const double third = TriangleArea(&xyz[3 * a], &xyz[3 * b], &xyz[3 * c]) / 3.0;
    areas[a] += third;
    areas[b] += third;
    areas[c] += third;
    any = true;
  };
  vtkIdType npts;
  const vtkIdType* pts;
  if (topo.Polys)
  {
    for (topo.Polys->InitTraversal(); topo.Polys->GetNextCell(npts, pts);)
    {
      for (vtkIdType k = 1; k + 1 < npts; ++k)
      {
        addTriangle(pts[0], pts[k], pts[k + 1]);
      }
    }
  }
  if (topo.Strips)
  {
    for (topo.Strips->InitTraversal(); topo.Strips->GetNextCell(npts, pts);)
    {
      for (vtkIdType k = 0; k + 2 < npts; ++k)
      {
        addTriangle(pts[k], pts[k + 1], pts[k + 2]);
      }
    }
  }
  if (!any || std::any_of(areas.begin(), areas.end(), [](double a) { return !(a > 0.0); }))
  {
    return {};
  }
  return areas;
}

vtkSmartPointer<vtkDoubleArray> MakeArray(const char* name, int components, const std::vector<double>& values)
{
  auto array = vtkSmartPointer<vtkDoubleArray>::New();
  array->SetName(name);
  array->SetNumberOfComponents(components);
  array->SetNumberOfTuples(static_cast<vtkIdType>(values.size() / components));
  std::copy(values.begin(), values.end(), array->GetPointer(0));
  return array;
}

void AddFieldValue(vtkFieldData* fd, const char* name, double value)
{
  auto array = vtkSmartPointer<vtkDoubleArray>::New();
  array->SetName(name);
  array->SetNumberOfTuples(1);
  array->SetValue(0, value);
  fd->AddArray(array);
}
} // namespace

//------------------------------------------------------------------------------
class vtkPointMorphFilter::vtkInternals
{
public:
  // source
  InputStamp SourceStamp;
  std::vector<double> SourcePoints;
  OutputTopology Topology;
  std::vector<double> Areas;
  // target (already reordered into source order)
  InputStamp TargetStamp;
  std::vector<double> TargetPoints;
  // the Core plan and what it was built with
  std::unique_ptr<pointmorph::MorphPlan> Plan;
  std::vector<double> PlanSource;
  std::vector<double> PlanAreas;
  std::size_t PlanNodes = 0;
  int PlanNeighbors = 0;
  int PlanBasis = -1;
  std::vector<double> PlanTarget;
  bool PlanHasTarget = false;
  bool PlanHasSolver = false;
  pointmorph::SolverOptions PlanSolver;

  void ResetPlan()
  {
    this->Plan.reset();
    this->PlanHasTarget = false;
    this->PlanHasSolver = false;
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
  vtkInformation*, vtkInformationVector** inputVector, vtkInformationVector*)
{
  for (int port = 0; port < 2; ++port)
  {
    vtkInformation* inInfo = inputVector[port]->GetInformationObject(0);
    if (!inInfo)
    {
      continue;
    }
    // No time: a change of the morph parameter must not re-execute the upstream pipeline.
    inInfo->Remove(vtkStreamingDemandDrivenPipeline::UPDATE_TIME_STEP());
    // The solve is global: every process asks for the whole of both inputs.
    inInfo->Set(vtkStreamingDemandDrivenPipeline::UPDATE_PIECE_NUMBER(), 0);
    inInfo->Set(vtkStreamingDemandDrivenPipeline::UPDATE_NUMBER_OF_PIECES(), 1);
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
  vtkPointSet* source = vtkPointSet::GetData(inputVector[0], 0);
  vtkPointSet* target = vtkPointSet::GetData(inputVector[1], 0);
  if (!output)
  {
    vtkErrorMacro("The output is not a vtkPolyData.");
    return 1;
  }
  output->Initialize();

  // ---- time
  double requested = 0.0;
  if (outInfo->Has(vtkStreamingDemandDrivenPipeline::UPDATE_TIME_STEP()))
  {
    requested = outInfo->Get(vtkStreamingDemandDrivenPipeline::UPDATE_TIME_STEP());
    output->GetInformation()->Set(vtkDataObject::DATA_TIME_STEP(), requested);
  }
  double t = requested;
  if (!std::isfinite(t))
  {
    vtkWarningMacro("Requested time " << t << " is not finite; using t = 0.");
    t = 0.0;
  }
  else if (t < 0.0 || t > 1.0)
  {
    t = std::min(1.0, std::max(0.0, t));
    vtkWarningMacro("Requested time " << requested << " is outside the morph range [0, 1]; "
                                      << "clamped to " << t << ".");
  }

  // ---- parallel: every process holds the whole inputs; piece 0 carries the whole frame.
  const int piece = outInfo->Has(vtkStreamingDemandDrivenPipeline::UPDATE_PIECE_NUMBER())
    ? outInfo->Get(vtkStreamingDemandDrivenPipeline::UPDATE_PIECE_NUMBER())
    : 0;
  if (piece > 0)
  {
    return 1;
  }

  // ---- parameters
  {
    std::ostringstream bad;
    if (this->NumberOfFrames < 2)
    {
      bad << "NumberOfFrames is " << this->NumberOfFrames << "; it must be at least 2. ";
    }
    if (this->Method != PHYSICAL && this->Method != LINEAR)
    {
      bad << "Method is " << this->Method << "; use 0 (Physical) or 1 (Linear). ";
    }
    if (this->Method == PHYSICAL)
    {
      if (this->NumberOfNodes < 0)
      {
        bad << "NumberOfNodes is " << this->NumberOfNodes << "; use 0 (automatic) or a positive "
            << "count. ";
      }
      if (this->Basis != QUADRATIC && this->Basis != LINEAR_PAPER)
      {
        bad << "Basis is " << this->Basis << "; use 0 (Quadratic) or 1 (Linear, paper). ";
      }
      const int minK = this->Basis == LINEAR_PAPER ? 3 : 6;
      if (this->NeighborhoodSize < minK)
      {
        bad << "NeighborhoodSize is " << this->NeighborhoodSize << "; the "
            << (this->Basis == LINEAR_PAPER ? "linear" : "quadratic") << " basis needs at least " << minK
            << " (20-30 is typical). ";
      }
      if (!(this->YoungsModulus > 0.0) || !std::isfinite(this->YoungsModulus))
      {
        bad << "YoungsModulus is " << this->YoungsModulus << "; it must be positive. ";
      }
      if (!(this->PoissonRatio >= 0.0 && this->PoissonRatio < 0.5))
      {
        bad << "PoissonRatio is " << this->PoissonRatio << "; it must be in [0, 0.5). ";
      }
      if (!(this->Thickness >= 0.0) || !std::isfinite(this->Thickness))
      {
        bad << "Thickness is " << this->Thickness << "; use 0 (automatic) or a positive value. ";
      }
      if (this->IncrementalSteps < 1)
      {
        bad << "IncrementalSteps is " << this->IncrementalSteps << "; it must be at least 1. ";
      }
      if (this->IterationsPerStep < 1)
      {
        bad << "IterationsPerStep is " << this->IterationsPerStep << "; it must be at least 1. ";
      }
    }
    if (!bad.str().empty())
    {
      vtkErrorMacro("Invalid parameters: " << bad.str() << "The output is empty.");
      return 1;
    }
  }

  // ---- inputs
  if (!source || !target)
  {
    vtkErrorMacro("Both inputs must be point sets (vtkPolyData, vtkUnstructuredGrid, ...): "
      << (!source ? "Input" : "Target")
      << " is missing or not a point set. For a multiblock data set apply Merge Blocks and "
         "Extract Surface first. The output is empty.");
    return 1;
  }
  const vtkIdType n = source->GetNumberOfPoints();
  const vtkIdType nT = target->GetNumberOfPoints();
  if (n == 0)
  {
    vtkErrorMacro("Input has no points: connect a non-empty source surface. The output is empty.");
    return 1;
  }
  vtkInternals& internals = *this->Internals;

  // source points and cells (reused while the source is unchanged)
  const InputStamp sourceStamp = StampOf(source, std::string());
  if (!(sourceStamp == internals.SourceStamp) ||
    internals.SourcePoints.size() != static_cast<std::size_t>(3 * n))
  {
    internals.SourceStamp = InputStamp();
    internals.SourcePoints = PointsOf(source);
    internals.Topology = TopologyOf(source);
    internals.Areas.clear();
    const vtkIdType bad = FirstNonFinite(internals.SourcePoints);
    if (bad >= 0)
    {
      vtkErrorMacro("Input point " << bad << " has a non-finite coordinate (NaN or infinity): "
                                   << "remove or repair such points (e.g. Clean, Threshold) "
                                      "before morphing. The output is empty.");
      internals.SourcePoints.clear();
      return 1;
    }
    internals.Areas = AreasOf(internals.Topology, internals.SourcePoints);
    internals.SourceStamp = sourceStamp;
  }

  // target points, reordered into the source's order
  std::string idName =
    this->CorrespondenceArrayName ? std::string(this->CorrespondenceArrayName) : std::string();
  if (idName == ByIndexName)
  {
    idName.clear();
  }
  const InputStamp targetStamp = StampOf(target, idName);
  if (!(targetStamp == internals.TargetStamp) ||
    internals.TargetPoints.size() != static_cast<std::size_t>(3 * n))
  {
    internals.TargetStamp = InputStamp();
    internals.TargetPoints.clear();
    if (idName.empty())
    {
      if (nT != n)
      {
        vtkErrorMacro("Input has " << n << " points but Target has " << nT
                                   << ": without a correspondence array, point i of the Target "
                                      "must correspond to point i of the Input. Give both the "
                                      "same sampling, or set CorrespondenceArrayName to a Target "
                                      "point array holding the Input index of each Target point. "
                                      "The output is empty.");
        return 1;
      }
      internals.TargetPoints = PointsOf(target);
    }
    else
    {
      vtkDataArray* ids = target->GetPointData()->GetArray(idName.c_str());
      if (!ids)
      {
        std::ostringstream names;
        for (int a = 0; a < target->GetPointData()->GetNumberOfArrays(); ++a)
        {
          const char* name = target->GetPointData()->GetArrayName(a);
          names << (a ? ", " : "") << (name ? name : "(unnamed)");
        }
        vtkErrorMacro("CorrespondenceArrayName is '"
          << idName << "' but the Target has no numeric point array of that name (point arrays: "
          << (names.str().empty() ? std::string("none") : names.str())
          << "). Pick an existing id array or clear the name to correspond by index. The output "
             "is empty.");
        return 1;
      }
      if (ids->GetNumberOfComponents() != 1)
      {
        vtkErrorMacro("Correspondence array '" << idName << "' has " << ids->GetNumberOfComponents()
                                               << " components; it must have one (the Input "
                                                  "point index of each Target point). The output "
                                                  "is empty.");
        return 1;
      }
      if (nT != n)
      {
        vtkErrorMacro("Input has " << n << " points but Target has " << nT
                                   << ": with a correspondence array every Input point needs "
                                      "exactly one Target point. Resample so the counts agree. "
                                      "The output is empty.");
        return 1;
      }
      std::vector<double> xyz(static_cast<std::size_t>(3 * n));
      std::vector<vtkIdType> owner(static_cast<std::size_t>(n), -1);
      for (vtkIdType j = 0; j < nT; ++j)
      {
        const double v = ids->GetComponent(j, 0);
        if (!std::isfinite(v) || v != std::floor(v) || v < 0 || v >= static_cast<double>(n))
        {
          vtkErrorMacro("Correspondence array '"
            << idName << "': Target point " << j << " has id " << v
            << ", which is not an Input point index in [0, " << n - 1
            << "]. Ids must be a permutation of 0 .. n-1. The output is empty.");
          return 1;
        }
        const auto i = static_cast<vtkIdType>(v);
        if (owner[i] >= 0)
        {
          vtkErrorMacro("Correspondence array '"
            << idName << "': id " << i << " is repeated (Target points " << owner[i] << " and " << j
            << "); each Input point must correspond to exactly one Target point. The output "
               "is empty.");
          return 1;
        }
        owner[i] = j;
        target->GetPoint(j, &xyz[static_cast<std::size_t>(3 * i)]);
      }
      internals.TargetPoints = std::move(xyz);
    }
    const vtkIdType bad = FirstNonFinite(internals.TargetPoints);
    if (bad >= 0)
    {
      vtkErrorMacro("Target point corresponding to Input point "
        << bad
        << " has a non-finite coordinate (NaN or infinity): repair the target before "
           "morphing. The output is empty.");
      internals.TargetPoints.clear();
      return 1;
    }
    internals.TargetStamp = targetStamp;
  }

  // ---- the frame
  std::vector<double> positions;
  std::vector<double> displacement;
  pointmorph::Frame frame;
  const bool physical = this->Method == PHYSICAL;
  if (!physical)
  {
    const std::vector<double>& s = internals.SourcePoints;
    const std::vector<double>& g = internals.TargetPoints;
    positions.resize(s.size());
    displacement.resize(s.size());
    for (std::size_t i = 0; i < s.size(); ++i)
    {
      positions[i] = (1.0 - t) * s[i] + t * g[i];
      displacement[i] = positions[i] - s[i];
    }
    this->UpdateProgress(1.0);
  }
  else
  {
    if (n < this->NeighborhoodSize)
    {
      vtkErrorMacro("Input has " << n << " points, fewer than NeighborhoodSize (" << this->NeighborhoodSize
                                 << "): lower NeighborhoodSize or sample the surface more densely. "
                                    "The output is empty.");
      return 1;
    }
    // Progress: build 0-0.5, target 0.5-0.6, frame 0.6-1.
    auto progressIn = [this](double lo, double hi) {
      return [this, lo, hi](double fraction, const char* stage) -> bool {
        this->SetProgressText(stage);
        this->UpdateProgress(lo + (hi - lo) * std::min(1.0, std::max(0.0, fraction)));
        return !this->GetAbortExecute();
      };
    };
    auto fail = [this](const pointmorph::Status& status, const char* what) {
      if (status.code == pointmorph::Status::Code::Cancelled)
      {
        vtkWarningMacro(<< what << " cancelled; the output is empty.");
        return 1;
      }
      vtkErrorMacro(<< what << " failed: " << status.message << " The output is empty.");
      return 1;
    };

    const std::size_t nodes = static_cast<std::size_t>(this->NumberOfNodes);
    const bool rebuild = !internals.Plan || internals.PlanSource != internals.SourcePoints ||
      internals.PlanAreas != internals.Areas || internals.PlanNodes != nodes ||
      internals.PlanNeighbors != this->NeighborhoodSize || internals.PlanBasis != this->Basis;
    if (rebuild)
    {
      internals.ResetPlan();
      pointmorph::GeometryOptions geometry;
      geometry.numberOfNodes = nodes;
      geometry.neighborhoodSize = this->NeighborhoodSize;
      geometry.basis = this->Basis == LINEAR_PAPER ? pointmorph::Basis::Linear : pointmorph::Basis::Quadratic;
      geometry.areas = internals.Areas;
      pointmorph::Status status;
      internals.Plan =
        pointmorph::MorphPlan::build(internals.SourcePoints, geometry, status, progressIn(0, 0.5));
      if (!internals.Plan || !status.ok())
      {
        internals.ResetPlan();
        return fail(status, "Building the morph plan");
      }
      internals.PlanSource = internals.SourcePoints;
      internals.PlanAreas = internals.Areas;
      internals.PlanNodes = nodes;
      internals.PlanNeighbors = this->NeighborhoodSize;
      internals.PlanBasis = this->Basis;
    }

    pointmorph::SolverOptions solver;
    solver.material.youngsModulus = this->YoungsModulus;
    solver.material.poissonRatio = this->PoissonRatio;
    solver.material.thickness = this->Thickness;
    solver.incrementalSteps = this->IncrementalSteps;
    solver.iterationsPerStep = this->IterationsPerStep;
    solver.detailOffsets = this->DetailOffsets;
    solver.computeEnergies = this->ComputeEnergies;
    const pointmorph::SolverOptions& old = internals.PlanSolver;
    const bool solverChanged = !internals.PlanHasSolver ||
      old.material.youngsModulus != solver.material.youngsModulus ||
      old.material.poissonRatio != solver.material.poissonRatio ||
      old.material.thickness != solver.material.thickness ||
      old.incrementalSteps != solver.incrementalSteps || old.iterationsPerStep != solver.iterationsPerStep ||
      old.detailOffsets != solver.detailOffsets || old.computeEnergies != solver.computeEnergies;
    if (solverChanged)
    {
      internals.PlanHasSolver = false;
      const pointmorph::Status status = internals.Plan->setSolverOptions(solver);
      if (!status.ok())
      {
        return fail(status, "Setting the solver options");
      }
      internals.PlanSolver = solver;
      internals.PlanHasSolver = true;
    }

    if (!internals.PlanHasTarget || internals.PlanTarget != internals.TargetPoints)
    {
      internals.PlanHasTarget = false;
      const pointmorph::Status status =
        internals.Plan->setTarget(internals.TargetPoints, progressIn(0.5, 0.6));
      if (!status.ok())
      {
        return fail(status, "Setting the target");
      }
      internals.PlanTarget = internals.TargetPoints;
      internals.PlanHasTarget = true;
    }

    const pointmorph::Status status = internals.Plan->frame(t, frame, progressIn(0.6, 1.0));
    if (!status.ok())
    {
      return fail(status, "Computing the frame");
    }
    if (frame.positions.size() != static_cast<std::size_t>(3 * n))
    {
      vtkErrorMacro("The morph returned " << frame.positions.size() / 3 << " positions for " << n
                                          << " input points (internal error). The output is "
                                             "empty.");
      return 1;
    }
    positions = std::move(frame.positions);
    displacement = std::move(frame.displacement);
    if (displacement.size() != positions.size())
    {
      displacement.resize(positions.size());
      for (std::size_t i = 0; i < positions.size(); ++i)
      {
        displacement[i] = positions[i] - internals.SourcePoints[i];
      }
    }
    this->SetProgressText(nullptr);
  }

  // ---- output
  auto points = vtkSmartPointer<vtkPoints>::New();
  points->SetDataTypeToDouble();
  points->SetData(MakeArray("Points", 3, positions));
  output->SetPoints(points);
  const OutputTopology& topo = internals.Topology;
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
  outPD->AddArray(MakeArray("Displacement", 3, displacement));
  if (physical && this->ComputeEnergies)
  {
    const std::size_t un = static_cast<std::size_t>(n);
    if (frame.stretchingEnergy.size() == un)
    {
      outPD->AddArray(MakeArray("StretchingEnergy", 1, frame.stretchingEnergy));
    }
    if (frame.bendingEnergy.size() == un)
    {
      outPD->AddArray(MakeArray("BendingEnergy", 1, frame.bendingEnergy));
    }
    if (frame.residualEnergy.size() == un)
    {
      outPD->AddArray(MakeArray("ResidualEnergy", 1, frame.residualEnergy));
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
    }
    auto solves = vtkSmartPointer<vtkIntArray>::New();
    solves->SetName("Solves");
    solves->SetNumberOfTuples(1);
    solves->SetValue(0, frame.diagnostics.solves);
    fd->AddArray(solves);
  }
  return 1;
}

//------------------------------------------------------------------------------
void vtkPointMorphFilter::PrintSelf(ostream& os, vtkIndent indent)
{
  this->Superclass::PrintSelf(os, indent);
  os << indent << "NumberOfFrames: " << this->NumberOfFrames << "\n";
  os << indent << "NumberOfNodes: " << this->NumberOfNodes << "\n";
  os << indent << "NeighborhoodSize: " << this->NeighborhoodSize << "\n";
  os << indent << "YoungsModulus: " << this->YoungsModulus << "\n";
  os << indent << "PoissonRatio: " << this->PoissonRatio << "\n";
  os << indent << "Thickness: " << this->Thickness << "\n";
  os << indent << "IncrementalSteps: " << this->IncrementalSteps << "\n";
  os << indent << "IterationsPerStep: " << this->IterationsPerStep << "\n";
  os << indent << "Method: " << (this->Method == LINEAR ? "Linear" : "Physical") << "\n";
  os << indent << "CorrespondenceArrayName: "
     << (this->CorrespondenceArrayName ? this->CorrespondenceArrayName : "(none)") << "\n";
  os << indent << "ComputeEnergies: " << this->ComputeEnergies << "\n";
  os << indent << "DetailOffsets: " << this->DetailOffsets << "\n";
  os << indent << "Basis: " << (this->Basis == LINEAR_PAPER ? "Linear (paper)" : "Quadratic") << "\n";
}
