#include "vtkPointCorrespondenceFilter.h"

#include "vtkAlgorithmOutput.h"
#include "vtkCellArray.h"
#include "vtkDataArray.h"
#include "vtkDoubleArray.h"
#include "vtkFieldData.h"
#include "vtkIdTypeArray.h"
#include "vtkInformation.h"
#include "vtkInformationVector.h"
#include "vtkNew.h"
#include "vtkObjectFactory.h"
#include "vtkPointData.h"
#include "vtkPointSet.h"
#include "vtkPoints.h"
#include "vtkPolyData.h"
#include "vtkSmartPointer.h"

#include "PointMorphMesh.h"
#include "Registration.h"

#include <algorithm>
#include <cmath>
#include <string>
#include <vector>

vtkStandardNewMacro(vtkPointCorrespondenceFilter);

namespace
{
/// The normals registerSurfaces takes: the data set's own, else the area-weighted normals of its
/// triangles when every point has one (all or nothing is what Core takes), else none (Core then
/// estimates unoriented normals).
std::vector<double> NormalsOf(vtkPointSet* data, const std::vector<double>& xyz)
{
  bool estimated = false;
  std::vector<double> normals = PointMorphNormalsOf(data, PointMorphTopologyOf(data), xyz, estimated);
  for (std::size_t i = 0; estimated && i < normals.size(); i += 3)
  {
    if (normals[i] == 0.0 && normals[i + 1] == 0.0 && normals[i + 2] == 0.0)
    {
      return {}; // a point no triangle touches
    }
  }
  return normals;
}

void AddField(vtkPolyData* output, const char* name, double value)
{
  vtkNew<vtkDoubleArray> a;
  a->SetName(name);
  a->InsertNextValue(value);
  output->GetFieldData()->AddArray(a);
}
} // namespace

//------------------------------------------------------------------------------
vtkPointCorrespondenceFilter::vtkPointCorrespondenceFilter()
{
  this->SetNumberOfInputPorts(2);
}

vtkPointCorrespondenceFilter::~vtkPointCorrespondenceFilter() = default;

//------------------------------------------------------------------------------
void vtkPointCorrespondenceFilter::SetTargetConnection(vtkAlgorithmOutput* output)
{
  this->SetInputConnection(1, output);
}

void vtkPointCorrespondenceFilter::SetTargetData(vtkDataObject* target)
{
  this->SetInputData(1, target);
}

void vtkPointCorrespondenceFilter::AddLandmarkPair(int sourceId, int targetId)
{
  this->Landmarks.push_back(sourceId);
  this->Landmarks.push_back(targetId);
  this->Modified();
}

void vtkPointCorrespondenceFilter::RemoveAllLandmarkPairs()
{
  if (!this->Landmarks.empty())
  {
    this->Landmarks.clear();
    this->Modified();
  }
}

//------------------------------------------------------------------------------
int vtkPointCorrespondenceFilter::FillInputPortInformation(int port, vtkInformation* info)
{
  if (port == 0 || port == 1)
  {
    info->Set(vtkAlgorithm::INPUT_REQUIRED_DATA_TYPE(), "vtkPointSet");
    return 1;
  }
  return 0;
}

//------------------------------------------------------------------------------
int vtkPointCorrespondenceFilter::RequestData(
  vtkInformation*, vtkInformationVector** inputVector, vtkInformationVector* outputVector)
{
  // Errors are reported with vtkErrorMacro and leave the output empty; RequestData returns 1 so that
  // the executive adds no second, less helpful error.
  vtkPolyData* output = vtkPolyData::GetData(outputVector, 0);
  vtkPointSet* source = vtkPointSet::GetData(inputVector[0], 0);
  vtkPointSet* target = vtkPointSet::GetData(inputVector[1], 0);
  if (!output)
  {
    vtkErrorMacro("The output is not a vtkPolyData.");
    return 1;
  }
  output->Initialize();
  if (!source || !target)
  {
    vtkErrorMacro("Both inputs must be point sets (vtkPolyData, vtkUnstructuredGrid, ...): "
      << (!source ? "Input" : "Target")
      << " is missing or not a point set. For a multiblock data set apply Merge Blocks and Extract "
         "Surface first. The output is empty.");
    return 1;
  }
  if (this->NumberOfNodes < 0)
  {
    vtkErrorMacro("NumberOfNodes is " << this->NumberOfNodes
                                      << ": give 0 (automatic) or a positive count. The output is empty.");
    return 1;
  }
  if (!(this->CoverageRadius > 0.0 && this->CoverageRadius <= 1.0))
  {
    vtkErrorMacro("CoverageRadius is "
      << this->CoverageRadius
      << ": give a fraction of the Target's diagonal in (0, 1]. The output is empty.");
    return 1;
  }
  const std::vector<double> sourceXyz = PointMorphPointsOf(source), targetXyz = PointMorphPointsOf(target);
  pointmorph::RegistrationOptions options;
  options.numberOfNodes = static_cast<std::size_t>(this->NumberOfNodes);
  options.coverageRadius = this->CoverageRadius;
  options.scaleFromArea = this->ScaleFromArea;
  options.isometric = this->PosesOfOneShape;
  options.globalCandidates = this->PlacementsTried;
  options.mirrorMap = this->SymmetricFlip;
  for (std::size_t k = 0; k + 1 < this->Landmarks.size(); k += 2)
  {
    options.landmarks.emplace_back(this->Landmarks[k], this->Landmarks[k + 1]);
  }
  pointmorph::RegistrationResult result;
  const pointmorph::Status status = pointmorph::registerSurfaces(sourceXyz, NormalsOf(source, sourceXyz),
    targetXyz, NormalsOf(target, targetXyz), options, result, [this](double fraction, const char* stage) {
      this->SetProgressText(stage);
      this->UpdateProgress(fraction);
      return !this->GetAbortExecute();
    });
  this->SetProgressText(nullptr);
  if (status.code == pointmorph::Status::Code::Cancelled)
  {
    vtkWarningMacro("Point correspondence cancelled; the output is empty.");
    return 1;
  }
  if (!status)
  {
    const bool sentence = !status.message.empty() && status.message.back() == '.';
    vtkErrorMacro(
      "Point correspondence failed: " << status.message << (sentence ? "" : ".") << " The output is empty.");
    return 1;
  }

  const vtkIdType n = source->GetNumberOfPoints();
  vtkNew<vtkPoints> points;
  points->SetDataTypeToDouble();
  points->SetNumberOfPoints(n);
  for (vtkIdType i = 0; i < n; ++i)
  {
    points->SetPoint(i, &result.positions[3 * static_cast<std::size_t>(i)]);
  }
  output->SetPoints(points);
  if (vtkPolyData* poly = vtkPolyData::SafeDownCast(source))
  {
    // The Input's cells, shared (not copied): the output is the Input's mesh moved onto the Target.
    output->SetVerts(poly->GetVerts());
    output->SetLines(poly->GetLines());
    output->SetPolys(poly->GetPolys());
    output->SetStrips(poly->GetStrips());
  }
  if (output->GetNumberOfCells() == 0)
  {
    vtkNew<vtkCellArray> verts;
    verts->AllocateExact(n, n);
    for (vtkIdType i = 0; i < n; ++i)
    {
      verts->InsertNextCell(1, &i);
    }
    output->SetVerts(verts);
  }
  vtkNew<vtkDoubleArray> distance;
  distance->SetName("TargetDistance");
  distance->SetNumberOfTuples(n);
  vtkNew<vtkIdTypeArray> nearest;
  nearest->SetName("NearestTargetId");
  nearest->SetNumberOfTuples(n);
  for (vtkIdType i = 0; i < n; ++i)
  {
    distance->SetValue(i, result.targetDistance[static_cast<std::size_t>(i)]);
    nearest->SetValue(i, static_cast<vtkIdType>(result.nearestTargetId[static_cast<std::size_t>(i)]));
  }
  vtkNew<vtkDoubleArray> stretch;
  stretch->SetName("MapStretch");
  stretch->SetNumberOfTuples(n);
  for (vtkIdType i = 0; i < n; ++i)
  {
    stretch->SetValue(i, result.mapStretch[static_cast<std::size_t>(i)]);
  }
  output->GetPointData()->AddArray(distance);
  output->GetPointData()->AddArray(nearest);
  output->GetPointData()->AddArray(stretch);
  AddField(output, "MeanResidual", result.meanResidual);
  AddField(output, "TargetCoverage", result.targetCoverage);
  AddField(output, "MeanTargetToOutput", result.meanTargetToOutput);
  // How many output points faced against the Target after the non-rigid stage (folds) and were
  // smoothed back onto it: a large count says the registration struggled there.
  AddField(output, "FoldedPoints", static_cast<double>(result.foldedPoints));
  AddField(output, "TargetToOutput99", result.targetToOutput99);
  AddField(output, "TargetToOutputMax", result.targetToOutputMax);
  AddField(output, "MapStretchMedian", result.mapStretchMedian);
  AddField(output, "Implausibility", pointmorph::implausibility(result));
  AddField(output, "GlobalCandidate", static_cast<double>(result.globalChoice));
  AddField(output, "IntrinsicAgreement", result.intrinsicAgreement);
  // 1 where the reach pass's map was kept (it brought the output into parts the first pass left
  // uncovered), and the far tail before it.
  AddField(output, "ReachPass", result.reached ? 1.0 : 0.0);
  AddField(output, "TargetToOutput99BeforeReach", result.targetToOutput99BeforeReach);
  // The rigid start as a 4 x 4 matrix (row major, as vtkMatrix4x4): x -> scale R (x - c) + t, so that
  // it can be reused (Transform, a SlicerMorph-style alignment) or undone.
  {
    vtkNew<vtkDoubleArray> rigid;
    rigid->SetName("RigidTransform");
    rigid->SetNumberOfComponents(16);
    double m[16] = { 0.0 };
    const Eigen::Vector3d shift = result.translation - result.scale * result.rotation * result.sourceCentre;
    for (int r = 0; r < 3; ++r)
    {
      for (int c = 0; c < 3; ++c)
      {
        m[4 * r + c] = result.scale * result.rotation(r, c);
      }
      m[4 * r + 3] = shift[r];
    }
    m[15] = 1.0;
    rigid->InsertNextTuple(m);
    output->GetFieldData()->AddArray(rigid);
  }
  const double diagonalPercent = 100.0;
  if (result.targetToOutput99 > pointmorph::ImplausibleFarTail)
  {
    vtkWarningMacro("1% of the Target's points are more than "
      << diagonalPercent * result.targetToOutput99 << "% of its diagonal from the output (the farthest "
      << diagonalPercent * result.targetToOutputMax
      << "%): a part of the Target (a horn, an ear, a tail, a limb) was not reached, or the map is wrong "
         "(correct maps between poses of one shape leave at most about 1.6%). Give LandmarkPairs on both "
         "surfaces (three or more, spread over the shape) to fix the map.");
  }
  else if (pointmorph::implausibility(result) > 1.0)
  {
    // Judged on the map before the reach pass (Registration.h, implausibility).
    const bool before = result.reached;
    vtkWarningMacro("The map is implausible: "
      << (before ? "before the reach pass " : "") << "it stretched the surface by a median of "
      << (before ? result.mapStretchMedianBeforeReach : result.mapStretchMedian)
      << " (MapStretch) and left 1% of the Target's points more than "
      << diagonalPercent * (before ? result.targetToOutput99BeforeReach : result.targetToOutput99)
      << "% of its diagonal from the output; correct maps between poses of one shape stay near 0.17 and "
         "1.6% or below. If the two are poses of one shape, it probably sends parts to the wrong places "
         "(head to tail, one leg to another): give LandmarkPairs on both surfaces (three or more, spread "
         "over the shape) to fix the map. Between different shapes (a sphere onto an animal) a map "
         "stretches by nature: there look at TargetToOutput99, which says whether every part was reached.");
  }

  if (result.targetCoverage < 0.95)
  {
    vtkWarningMacro("Only " << 100.0 * result.targetCoverage << "% of the Target's points lie within "
                            << this->CoverageRadius
                            << " of its diagonal from the output: a region of the Target was not reached, "
                               "the registration failed there. Give LandmarkPairs in that region.");
  }
  return 1;
}

//------------------------------------------------------------------------------
void vtkPointCorrespondenceFilter::PrintSelf(ostream& os, vtkIndent indent)
{
  this->Superclass::PrintSelf(os, indent);
  os << indent << "NumberOfNodes: " << this->NumberOfNodes << "\n";
  os << indent << "CoverageRadius: " << this->CoverageRadius << "\n";
  os << indent << "PlacementsTried: " << this->PlacementsTried << "\n";
  os << indent << "SymmetricFlip: " << this->SymmetricFlip << "\n";
  os << indent << "ScaleFromArea: " << this->ScaleFromArea << "\n";
  os << indent << "PosesOfOneShape: " << this->PosesOfOneShape << "\n";
  os << indent << "LandmarkPairs: " << this->GetNumberOfLandmarkPairs() << "\n";
}
