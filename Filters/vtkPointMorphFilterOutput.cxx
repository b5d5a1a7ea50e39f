// vtkPointMorphFilter, its output: a Core frame as the output point set (points, cells, point arrays,
// field data), and the self-intersection count.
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
// A mesh's normals are its own: the frame's vertex normals as ParaView's Generate Surface Normals
// computes them (vtkPolyDataNormals without splitting: the mean of the unit normals of the polygons
// around a point, each polygon's normal the sum of its fan's (b - a) x (c - a); every strip triangle a
// polygon of its own), in double precision. At t = 1, where the positions are the Target's, they are
// the Target's mesh normals. The shell's normals, the chart normals turned with the shell, mix both
// sides of parts thinner than the node spacing (legs, tails, ears: on cat-reference -> cat-07 at t = 1,
// 617 of 7207 points were more than 60 degrees from the mesh's own). They stay where no polygon touches
// a point, and for point clouds (no polygons). With Method Linear a
// mesh gets them too (zero where no polygon touches a point).

/// normals (3n; resized and zero-filled when of another size) set to the unit sums where a sum is
/// non-zero; left as they are elsewhere.
void NormalizeInto(const std::vector<double>& sums, std::vector<double>& normals)
{
  const std::size_t n = sums.size() / 3;
  if (normals.size() != 3 * n)
  {
    normals.assign(3 * n, 0.0);
  }
  for (std::size_t i = 0; i < n; ++i)
  {
    const double* w = &sums[3 * i];
    const double length = std::sqrt(w[0] * w[0] + w[1] * w[1] + w[2] * w[2]);
    if (length > 0.0 && std::isfinite(length))
    {
      for (int k = 0; k < 3; ++k)
      {
        normals[3 * i + std::size_t(k)] = w[k] / length;
      }
    }
  }
}
} // namespace

//------------------------------------------------------------------------------
void vtkPointMorphFilter::FillOutput(vtkPointSet* source, double t, pointmorph::Frame& frame,
  vtkPolyData* output, vtkMultiProcessController* sumOver)
{
  const auto n = static_cast<std::size_t>(source->GetNumberOfPoints());
  const bool physical = this->Method == PHYSICAL;
  const PointMorphTopology& topo = this->Internals->TopologyFor(source);
  bool anyPolygon = false;
  std::vector<double> sums = PointMorphPolygonNormalSums(topo, frame.positions, anyPolygon);
  if (sumOver)
  {
    // Add the pieces' sums by whole point (each polygon lies in one piece; a point where pieces meet is
    // in each of them): one AllReduce of three doubles a whole point.
    const std::vector<vtkIdType>& whole = this->Internals->WholeSource.LocalToWhole();
    const auto wholeCount =
      static_cast<std::size_t>(this->Internals->WholeSource.Whole()->GetNumberOfPoints());
    std::vector<double> mine(3 * wholeCount, 0.0), all(3 * wholeCount, 0.0);
    for (std::size_t i = 0; i < whole.size() && 3 * i + 2 < sums.size(); ++i)
    {
      for (int k = 0; k < 3; ++k)
      {
        mine[3 * std::size_t(whole[i]) + std::size_t(k)] += sums[3 * i + std::size_t(k)];
      }
    }
    int anyHere = anyPolygon ? 1 : 0, anyAnywhere = 0;
    sumOver->AllReduce(&anyHere, &anyAnywhere, 1, vtkCommunicator::MAX_OP);
    sumOver->AllReduce(mine.data(), all.data(), static_cast<vtkIdType>(mine.size()), vtkCommunicator::SUM_OP);
    for (std::size_t i = 0; i < whole.size() && 3 * i + 2 < sums.size(); ++i)
    {
      for (int k = 0; k < 3; ++k)
      {
        sums[3 * i + std::size_t(k)] = all[3 * std::size_t(whole[i]) + std::size_t(k)];
      }
    }
    anyPolygon = anyAnywhere != 0;
  }
  if (anyPolygon)
  {
    NormalizeInto(sums, frame.normals);
  }
  if (sumOver && n == 0)
  {
    return; // an empty piece: it took part in the sum, and outputs nothing
  }
  auto points = vtkSmartPointer<vtkPoints>::New();
  points->SetData(MoveToArray("Points", 3, std::move(frame.positions)));
  output->SetPoints(points);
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
  // The energies with a path range (stretching, bending) report it as their own (ReportPathRange), and
  // so do their log arrays, so that a colour map set at Apply (t = 0, where every energy is 0) spans the
  // whole morph.
  struct Energy
  {
    const char* name;
    std::vector<double>* values;
    const double* pathRange; // nullptr: none
  };
  const Energy energies[] = { { "StretchingEnergy", &frame.stretchingEnergy, frame.stretchingEnergyRange },
    { "BendingEnergy", &frame.bendingEnergy, frame.bendingEnergyRange },
    { "ResidualEnergy", &frame.residualEnergy, nullptr } };
  for (const Energy& e : energies)
  {
    if (!physical || !this->ComputeEnergies || e.values->size() != n)
    {
      continue;
    }
    // The log array's extremes are the values' through the monotone FlooredLog10, as its values are.
    double extremes[2];
    if (e.pathRange)
    {
      const double floor = LogFloor(e.pathRange);
      auto logArray = LogArray((std::string("Log") + e.name).c_str(), *e.values, floor, extremes);
      const double logExtremes[2] = { FlooredLog10(extremes[0], floor), FlooredLog10(extremes[1], floor) };
      ReportPathRange(logArray, FlooredLog10(e.pathRange[0], floor), FlooredLog10(e.pathRange[1], floor),
        extremes[0] <= extremes[1] ? logExtremes : extremes);
      outPD->AddArray(logArray);
    }
    auto array = MoveToArray(e.name, 1, std::move(*e.values));
    if (e.pathRange)
    {
      ReportPathRange(array, e.pathRange[0], e.pathRange[1], extremes);
    }
    outPD->AddArray(array);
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
      // The path's range (the same in every frame), for scripts that set a colour map themselves.
      const std::pair<const char*, const double*> pathRanges[] = {
        { "StretchingEnergy", frame.stretchingEnergyRange }, { "BendingEnergy", frame.bendingEnergyRange }
      };
      for (const auto& [name, range] : pathRanges)
      {
        const double floor = LogFloor(range);
        AddFieldRange(fd, (std::string(name) + "Range").c_str(), range[0], range[1]);
        AddFieldRange(fd, (std::string("Log") + name + "Range").c_str(), FlooredLog10(range[0], floor),
          FlooredLog10(range[1], floor));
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
      vtkPointMorphSay(false,
        "CountSelfIntersections is on but the Input has no polygons or triangle strips (a "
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
