#include "PointMorphPieces.h"

#include "PointMorphMesh.h"

#include "vtkCellArray.h"
#include "vtkCellData.h"
#include "vtkCellType.h"
#include "vtkCommunicator.h"
#include "vtkDataArray.h"
#include "vtkDataSetAttributes.h"
#include "vtkFieldData.h"
#include "vtkIdList.h"
#include "vtkMultiProcessController.h"
#include "vtkPointData.h"
#include "vtkPointSet.h"
#include "vtkPoints.h"
#include "vtkPolyData.h"

#include <algorithm>
#include <unordered_map>

namespace
{
/// The points' global ids: the GlobalIds attribute, or (a marshalled copy may lose the attribute's
/// designation) a one-component array named GlobalIds.
vtkDataArray* GlobalIdsOf(vtkPointSet* set)
{
  vtkDataArray* ids = set->GetPointData()->GetGlobalIds();
  if (!ids)
  {
    ids = set->GetPointData()->GetArray("GlobalIds");
  }
  return ids && ids->GetNumberOfComponents() == 1 && ids->GetNumberOfTuples() == set->GetNumberOfPoints()
    ? ids
    : nullptr;
}

/// Appends every cell of from, its point ids mapped through map, to to.
void AppendCells(vtkCellArray* from, const std::vector<vtkIdType>& map, vtkCellArray* to)
{
  if (!from)
  {
    return;
  }
  std::vector<vtkIdType> ids;
  vtkIdType npts;
  const vtkIdType* pts;
  for (from->InitTraversal(); from->GetNextCell(npts, pts);)
  {
    ids.resize(static_cast<std::size_t>(npts));
    for (vtkIdType k = 0; k < npts; ++k)
    {
      ids[k] = map[static_cast<std::size_t>(pts[k])];
    }
    to->InsertNextCell(npts, ids.data());
  }
}

vtkMTimeType TimeOf(vtkPointSet* set)
{
  if (!set)
  {
    return 0;
  }
  vtkMTimeType time = set->GetMTime();
  if (vtkPoints* points = set->GetPoints())
  {
    time = std::max(time, points->GetMTime());
    if (points->GetData())
    {
      time = std::max(time, points->GetData()->GetMTime());
    }
  }
  return time;
}
} // namespace

//------------------------------------------------------------------------------
void PointMorphWholeInput::Update(vtkMultiProcessController* controller, vtkPointSet* local)
{
  // Gather again only if some process's piece changed: one integer reduced over the processes.
  const vtkMTimeType time = TimeOf(local);
  int changed = !this->WholeData || local != this->LocalObject || time != this->LocalTime ? 1 : 0;
  int anyChanged = 0;
  controller->AllReduce(&changed, &anyChanged, 1, vtkCommunicator::MAX_OP);
  if (!anyChanged)
  {
    return;
  }
  this->LocalObject = local;
  this->LocalTime = time;

  vtkSmartPointer<vtkDataObject> mine = local;
  if (!mine)
  {
    mine = vtkSmartPointer<vtkPolyData>::New(); // every process must send something
  }
  std::vector<vtkSmartPointer<vtkDataObject>> received;
  controller->AllGather(mine, received);
  const int processes = controller->GetNumberOfProcesses();
  std::vector<vtkPointSet*> pieces(static_cast<std::size_t>(processes), nullptr);
  std::vector<vtkPointSet*> nonEmpty;
  for (int r = 0; r < processes && r < static_cast<int>(received.size()); ++r)
  {
    auto* set = vtkPointSet::SafeDownCast(received[r]);
    if (set && set->GetNumberOfPoints() > 0)
    {
      pieces[r] = set;
      nonEmpty.push_back(set);
    }
  }
  // Global ids merge the points that two pieces share, when every piece has them.
  const bool byGlobalId = !nonEmpty.empty() &&
    std::all_of(nonEmpty.begin(), nonEmpty.end(), [](vtkPointSet* s) { return GlobalIdsOf(s) != nullptr; });

  auto whole = vtkSmartPointer<vtkPolyData>::New();
  auto points = vtkSmartPointer<vtkPoints>::New();
  points->SetDataTypeToDouble();
  // Point arrays common to all pieces (as vtkAppendFilter does).
  vtkDataSetAttributes::FieldList arrays(static_cast<int>(nonEmpty.size()));
  for (std::size_t k = 0; k < nonEmpty.size(); ++k)
  {
    if (k == 0)
    {
      arrays.InitializeFieldList(nonEmpty[k]->GetPointData());
    }
    else
    {
      arrays.IntersectFieldList(nonEmpty[k]->GetPointData());
    }
  }
  std::vector<std::vector<vtkIdType>> map(static_cast<std::size_t>(processes));
  std::vector<std::pair<int, vtkIdType>> firstOf; // the piece and point each whole point comes from
  if (byGlobalId)
  {
    // The whole in the order of the global ids, whatever the partition: the morph of a partitioned
    // input is then the same problem on any number of processes (a serial input numbered like its
    // global ids included), not one with its points permuted, which would change the node numbering
    // and, through the single-precision shape functions, the energies at 1e-7.
    std::unordered_map<vtkIdType, std::pair<int, vtkIdType>> firstOfId; // first piece, in rank order
    std::vector<vtkIdType> order;
    for (int r = 0; r < processes; ++r)
    {
      vtkPointSet* set = pieces[r];
      vtkDataArray* ids = set ? GlobalIdsOf(set) : nullptr;
      for (vtkIdType k = 0; ids && k < set->GetNumberOfPoints(); ++k)
      {
        const auto id = static_cast<vtkIdType>(ids->GetComponent(k, 0));
        if (firstOfId.emplace(id, std::make_pair(r, k)).second)
        {
          order.push_back(id);
        }
      }
    }
    std::sort(order.begin(), order.end());
    std::unordered_map<vtkIdType, vtkIdType> wholeOfGlobalId;
    wholeOfGlobalId.reserve(order.size());
    for (std::size_t w = 0; w < order.size(); ++w)
    {
      wholeOfGlobalId.emplace(order[w], static_cast<vtkIdType>(w));
      const auto [r, k] = firstOfId[order[w]];
      points->InsertNextPoint(pieces[r]->GetPoint(k));
      firstOf.emplace_back(r, k);
    }
    for (int r = 0; r < processes; ++r)
    {
      vtkPointSet* set = pieces[r];
      vtkDataArray* ids = set ? GlobalIdsOf(set) : nullptr;
      map[r].resize(set ? static_cast<std::size_t>(set->GetNumberOfPoints()) : 0);
      for (vtkIdType k = 0; ids && k < set->GetNumberOfPoints(); ++k)
      {
        map[r][k] = wholeOfGlobalId[static_cast<vtkIdType>(ids->GetComponent(k, 0))];
      }
    }
  }
  else
  {
    for (int r = 0; r < processes; ++r)
    {
      vtkPointSet* set = pieces[r];
      if (!set)
      {
        continue;
      }
      const vtkIdType n = set->GetNumberOfPoints();
      map[r].resize(static_cast<std::size_t>(n));
      for (vtkIdType k = 0; k < n; ++k)
      {
        map[r][k] = points->GetNumberOfPoints();
        points->InsertNextPoint(set->GetPoint(k));
        firstOf.emplace_back(r, k);
      }
    }
  }
  whole->SetPoints(points);
  vtkPointData* wholePD = whole->GetPointData();
  wholePD->CopyGlobalIdsOn(); // off by default; the global ids are what the pieces are matched by
  wholePD->CopyAllocate(arrays, points->GetNumberOfPoints());
  std::vector<int> listIndex(static_cast<std::size_t>(processes), -1);
  for (int r = 0, k = 0; r < processes; ++r)
  {
    listIndex[r] = pieces[r] ? k++ : -1;
  }
  for (vtkIdType w = 0; w < static_cast<vtkIdType>(firstOf.size()); ++w)
  {
    const auto [r, k] = firstOf[static_cast<std::size_t>(w)];
    wholePD->CopyData(arrays, pieces[r]->GetPointData(), listIndex[r], k, w);
  }
  wholePD->Squeeze();

  auto verts = vtkSmartPointer<vtkCellArray>::New();
  auto lines = vtkSmartPointer<vtkCellArray>::New();
  auto polys = vtkSmartPointer<vtkCellArray>::New();
  auto strips = vtkSmartPointer<vtkCellArray>::New();
  for (int r = 0; r < processes; ++r)
  {
    if (pieces[r])
    {
      const PointMorphTopology topo = PointMorphTopologyOf(pieces[r]);
      AppendCells(topo.Verts, map[r], verts);
      AppendCells(topo.Lines, map[r], lines);
      AppendCells(topo.Polys, map[r], polys);
      AppendCells(topo.Strips, map[r], strips);
    }
  }
  whole->SetVerts(verts);
  whole->SetLines(lines);
  whole->SetPolys(polys);
  whole->SetStrips(strips);
  if (!nonEmpty.empty())
  {
    whole->GetFieldData()->ShallowCopy(nonEmpty.front()->GetFieldData());
  }
  this->WholeData = whole; // a new object: the filter's caches see a new input
  const int me = controller->GetLocalProcessId();
  this->LocalIndex = std::move(map[static_cast<std::size_t>(me)]);
  this->LocalFirst.assign(this->LocalIndex.size(), 0);
  for (std::size_t k = 0; k < this->LocalIndex.size(); ++k)
  {
    const auto& first = firstOf[static_cast<std::size_t>(this->LocalIndex[k])];
    this->LocalFirst[k] = first.first == me && first.second == static_cast<vtkIdType>(k) ? 1 : 0;
  }
}

//------------------------------------------------------------------------------
void PointMorphExtractPiece(
  vtkPolyData* wholeOutput, const PointMorphWholeInput& source, vtkPointSet* localSource, vtkPolyData* piece)
{
  piece->Initialize();
  const std::vector<vtkIdType>& map = source.LocalToWhole();
  if (!localSource || wholeOutput->GetNumberOfPoints() == 0 || map.empty())
  {
    return;
  }
  const auto n = static_cast<vtkIdType>(map.size());
  auto points = vtkSmartPointer<vtkPoints>::New();
  points->SetDataTypeToDouble();
  points->SetNumberOfPoints(n);
  vtkPointData* wholePD = wholeOutput->GetPointData();
  vtkPointData* pd = piece->GetPointData();
  pd->CopyGlobalIdsOn(); // as the serial output passes them
  pd->CopyAllocate(wholePD, n);
  for (vtkIdType k = 0; k < n; ++k)
  {
    points->SetPoint(k, wholeOutput->GetPoint(map[k]));
    pd->CopyData(wholePD, map[k], k);
  }
  piece->SetPoints(points);
  const PointMorphTopology topo = PointMorphTopologyOf(localSource);
  piece->SetVerts(topo.Verts);
  piece->SetLines(topo.Lines);
  piece->SetPolys(topo.Polys);
  piece->SetStrips(topo.Strips);
  if (topo.PassCellData)
  {
    piece->GetCellData()->CopyNormalsOff();
    piece->GetCellData()->PassData(localSource->GetCellData());
  }
  piece->GetFieldData()->ShallowCopy(wholeOutput->GetFieldData());
}
