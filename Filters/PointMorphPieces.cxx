#include "PointMorphPieces.h"

#include "PointMorphMesh.h"

#include "vtkCellArray.h"
#include "vtkCellData.h"
#include "vtkCellType.h"
#include "vtkCommunicator.h"
#include "vtkDataArray.h"
#include "vtkDataSetAttributes.h"
#include "vtkDoubleArray.h"
#include "vtkFieldData.h"
#include "vtkIdList.h"
#include "vtkIdTypeArray.h"
#include "vtkMultiProcessController.h"
#include "vtkPointData.h"
#include "vtkPointSet.h"
#include "vtkPoints.h"
#include "vtkPolyData.h"

#include <algorithm>
#include <utility>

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
/// How the pieces' points make the whole. With global ids: one whole point per id, in the order of the
/// ids whatever the partition (so a partitioned input is the same problem on any number of processes:
/// a permuted one would number its nodes differently and, through the single-precision shape
/// functions, move the energies by 1e-7), taken from the first piece in rank order (then its first
/// point) that holds the id. Without: the pieces one after another.
struct WholeOrder
{
  std::vector<std::vector<vtkIdType>> wholeOf;    ///< per piece, per point: its whole point
  std::vector<std::pair<int, vtkIdType>> firstOf; ///< per whole point: the piece and point it comes from
};

/// ids: per piece, its points' global ids (used only with byGlobalId); counts: per piece, its points.
WholeOrder OrderWhole(
  const std::vector<std::vector<vtkIdType>>& ids, const std::vector<vtkIdType>& counts, bool byGlobalId)
{
  WholeOrder order;
  order.wholeOf.resize(counts.size());
  struct Occurrence
  {
    vtkIdType id;
    int piece;
    vtkIdType k;
  };
  std::vector<Occurrence> occurrences;
  for (std::size_t r = 0; r < counts.size(); ++r)
  {
    order.wholeOf[r].resize(static_cast<std::size_t>(counts[r]));
    for (vtkIdType k = 0; k < counts[r]; ++k)
    {
      occurrences.push_back({ byGlobalId ? ids[r][static_cast<std::size_t>(k)] : 0, static_cast<int>(r), k });
    }
  }
  if (byGlobalId)
  {
    std::sort(occurrences.begin(), occurrences.end(), [](const Occurrence& a, const Occurrence& b) {
      return a.id < b.id || (a.id == b.id && (a.piece < b.piece || (a.piece == b.piece && a.k < b.k)));
    });
  }
  for (std::size_t o = 0; o < occurrences.size(); ++o)
  {
    const Occurrence& c = occurrences[o];
    if (!byGlobalId || o == 0 || c.id != occurrences[o - 1].id)
    {
      order.firstOf.emplace_back(c.piece, c.k);
    }
    order.wholeOf[static_cast<std::size_t>(c.piece)][static_cast<std::size_t>(c.k)] =
      static_cast<vtkIdType>(order.firstOf.size()) - 1;
  }
  return order;
}

/// This process's points in the whole, and whether each is the one its whole point comes from (so that
/// a global sum counts a shared point once).
void LocalOf(
  const WholeOrder& order, int me, std::vector<vtkIdType>& index, std::vector<unsigned char>& first)
{
  index = order.wholeOf[static_cast<std::size_t>(me)];
  first.assign(index.size(), 0);
  for (std::size_t k = 0; k < index.size(); ++k)
  {
    const auto& from = order.firstOf[static_cast<std::size_t>(index[k])];
    first[k] = from.first == me && from.second == static_cast<vtkIdType>(k) ? 1 : 0;
  }
}
} // namespace

//------------------------------------------------------------------------------
void PointMorphWholeInput::Update(
  vtkMultiProcessController* controller, vtkPointSet* local, const PointMorphGather& what)
{
  // Gather again only if some process's piece changed: one integer reduced over the processes.
  const vtkMTimeType time = TimeOf(local);
  int changed =
    !this->WholeData || local != this->LocalObject || time != this->LocalTime || !(what == this->What) ? 1
                                                                                                       : 0;
  int anyChanged = 0;
  controller->AllReduce(&changed, &anyChanged, 1, vtkCommunicator::MAX_OP);
  if (!anyChanged)
  {
    return;
  }
  this->LocalObject = local;
  this->LocalTime = time;
  this->What = what;
  this->WholeAreas.clear();
  this->WholeNormals.clear();
  this->NormalsEstimated = false;
  if (what.Cells)
  {
    this->GatherWhole(controller, local);
  }
  else
  {
    this->GatherPoints(controller, local);
  }
}

//------------------------------------------------------------------------------
void PointMorphWholeInput::GatherWhole(vtkMultiProcessController* controller, vtkPointSet* local)
{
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
  std::vector<std::vector<vtkIdType>> ids(static_cast<std::size_t>(processes));
  std::vector<vtkIdType> counts(static_cast<std::size_t>(processes), 0);
  for (int r = 0; r < processes; ++r)
  {
    vtkPointSet* set = pieces[r];
    counts[r] = set ? set->GetNumberOfPoints() : 0;
    vtkDataArray* global = set && byGlobalId ? GlobalIdsOf(set) : nullptr;
    for (vtkIdType k = 0; global && k < counts[r]; ++k)
    {
      ids[r].push_back(static_cast<vtkIdType>(global->GetComponent(k, 0)));
    }
  }
  const WholeOrder order = OrderWhole(ids, counts, byGlobalId);
  const auto& firstOf = order.firstOf;
  const auto& map = order.wholeOf;
  for (const auto& [r, k] : firstOf)
  {
    points->InsertNextPoint(pieces[r]->GetPoint(k));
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
  LocalOf(order, controller->GetLocalProcessId(), this->LocalIndex, this->LocalFirst);
}

//------------------------------------------------------------------------------
void PointMorphWholeInput::GatherPoints(vtkMultiProcessController* controller, vtkPointSet* local)
{
  const PointMorphGather& what = this->What;
  const int processes = controller->GetNumberOfProcesses();
  const int me = controller->GetLocalProcessId();
  const vtkIdType n = local ? local->GetNumberOfPoints() : 0;
  const std::size_t arrays = what.Arrays.size();

  // Decided together, so that every process packs the same columns: global ids and given normals
  // when every non-empty piece has them, each named array when every non-empty piece has it with one
  // number of components (an empty piece agrees with anything); a triangle anywhere.
  vtkPointData* pd = n > 0 ? local->GetPointData() : nullptr;
  std::vector<vtkDataArray*> mineArrays(arrays, nullptr);
  std::vector<int> has(2 + arrays, 1), compsMin(arrays, VTK_INT_MAX), compsMax(arrays, 0);
  if (n > 0)
  {
    has[0] = GlobalIdsOf(local) != nullptr;
    has[1] = what.Surface && PointMorphGivenNormals(local) != nullptr;
    for (std::size_t a = 0; a < arrays; ++a)
    {
      mineArrays[a] = pd->GetArray(what.Arrays[a].c_str());
      has[2 + a] = mineArrays[a] != nullptr;
      compsMin[a] = compsMax[a] = mineArrays[a] ? mineArrays[a]->GetNumberOfComponents() : 0;
    }
  }
  const PointMorphTopology topo = n > 0 && what.Surface ? PointMorphTopologyOf(local) : PointMorphTopology();
  const std::vector<double> xyz = n > 0 ? PointMorphPointsOf(local) : std::vector<double>();
  bool anyLocal = false;
  std::vector<double> areaSums, normalSums;
  if (what.Surface && n > 0)
  {
    areaSums = PointMorphAreaSums(topo, xyz, anyLocal);
    normalSums = PointMorphNormalSums(topo, xyz, anyLocal);
  }
  std::vector<int> all(has.size()), allMin(arrays), allMax(arrays);
  int anyTriangle = anyLocal ? 1 : 0;
  int triangles = 0;
  controller->AllReduce(has.data(), all.data(), static_cast<vtkIdType>(has.size()), vtkCommunicator::MIN_OP);
  if (arrays > 0)
  {
    controller->AllReduce(
      compsMin.data(), allMin.data(), static_cast<vtkIdType>(arrays), vtkCommunicator::MIN_OP);
    controller->AllReduce(
      compsMax.data(), allMax.data(), static_cast<vtkIdType>(arrays), vtkCommunicator::MAX_OP);
  }
  controller->AllReduce(&anyTriangle, &triangles, 1, vtkCommunicator::MAX_OP);
  const long long count = n;
  std::vector<long long> pointsOf(static_cast<std::size_t>(processes));
  controller->AllGather(&count, pointsOf.data(), 1);
  const bool byGlobalId =
    all[0] == 1 && std::any_of(pointsOf.begin(), pointsOf.end(), [](long long c) { return c > 0; });
  const bool givenNormals = what.Surface && all[1] == 1;
  std::vector<int> columns; // per named array: its components, 0 when left out
  for (std::size_t a = 0; a < arrays; ++a)
  {
    columns.push_back(all[2 + a] == 1 && allMin[a] == allMax[a] ? allMin[a] : 0);
  }

  // One row per local point: global id, x y z, [area, normal x y z], named arrays' components.
  // Doubles throughout: global ids are exact up to 2^53.
  std::size_t stride = 4 + (what.Surface ? 4 : 0);
  for (int c : columns)
  {
    stride += static_cast<std::size_t>(c);
  }
  vtkDataArray* localIds = n > 0 ? GlobalIdsOf(local) : nullptr;
  vtkDataArray* given = givenNormals && n > 0 ? PointMorphGivenNormals(local) : nullptr;
  std::vector<double> rows(static_cast<std::size_t>(n) * stride);
  for (vtkIdType k = 0; k < n; ++k)
  {
    double* row = &rows[static_cast<std::size_t>(k) * stride];
    *row++ = byGlobalId ? localIds->GetComponent(k, 0) : static_cast<double>(k);
    for (int c = 0; c < 3; ++c)
    {
      *row++ = xyz[3 * static_cast<std::size_t>(k) + c];
    }
    if (what.Surface)
    {
      *row++ = areaSums[static_cast<std::size_t>(k)];
      for (int c = 0; c < 3; ++c)
      {
        *row++ = given ? given->GetComponent(k, c) : normalSums[3 * static_cast<std::size_t>(k) + c];
      }
    }
    for (std::size_t a = 0; a < arrays; ++a)
    {
      for (int c = 0; c < columns[a]; ++c)
      {
        *row++ = mineArrays[a]->GetComponent(k, c);
      }
    }
  }
  std::vector<vtkIdType> lengths(static_cast<std::size_t>(processes)), offsets(lengths.size());
  vtkIdType total = 0;
  for (int r = 0; r < processes; ++r)
  {
    lengths[r] = static_cast<vtkIdType>(pointsOf[r]) * static_cast<vtkIdType>(stride);
    offsets[r] = total;
    total += lengths[r];
  }
  std::vector<double> received(static_cast<std::size_t>(total));
  controller->AllGatherV(
    rows.data(), received.data(), static_cast<vtkIdType>(rows.size()), lengths.data(), offsets.data());
  std::vector<double>().swap(rows);

  // The whole: one point per global id in the order of the ids (as GatherWhole), its values from the
  // first piece in rank order that holds it, its area and normal sums added over every piece.
  std::vector<std::vector<vtkIdType>> pieceIds(static_cast<std::size_t>(processes));
  std::vector<vtkIdType> counts(pointsOf.begin(), pointsOf.end());
  auto rowOf = [&](int r, vtkIdType k) {
    return &received[static_cast<std::size_t>(offsets[r]) + static_cast<std::size_t>(k) * stride];
  };
  for (int r = 0; byGlobalId && r < processes; ++r)
  {
    for (vtkIdType k = 0; k < counts[r]; ++k)
    {
      pieceIds[r].push_back(static_cast<vtkIdType>(rowOf(r, k)[0]));
    }
  }
  const WholeOrder order = OrderWhole(pieceIds, counts, byGlobalId);
  const auto m = static_cast<vtkIdType>(order.firstOf.size());
  auto points = vtkSmartPointer<vtkPoints>::New();
  points->SetDataTypeToDouble();
  points->SetNumberOfPoints(m);
  auto ids = vtkSmartPointer<vtkIdTypeArray>::New();
  ids->SetName("GlobalIds");
  std::vector<vtkSmartPointer<vtkDoubleArray>> named(arrays);
  for (std::size_t a = 0; a < arrays; ++a)
  {
    if (columns[a] > 0)
    {
      named[a] = vtkSmartPointer<vtkDoubleArray>::New();
      named[a]->SetName(what.Arrays[a].c_str());
      named[a]->SetNumberOfComponents(columns[a]);
      named[a]->SetNumberOfTuples(m);
    }
  }
  if (byGlobalId)
  {
    ids->SetNumberOfTuples(m);
  }
  if (what.Surface)
  {
    this->WholeAreas.assign(static_cast<std::size_t>(m), 0.0);
    this->WholeNormals.assign(3 * static_cast<std::size_t>(m), 0.0);
  }
  // Every piece's rows in rank order: each whole point's sums are added in rank order, its values
  // taken from the piece it comes from.
  for (int r = 0; r < processes; ++r)
  {
    for (vtkIdType k = 0; k < counts[r]; ++k)
    {
      const double* row = rowOf(r, k);
      const vtkIdType w = order.wholeOf[static_cast<std::size_t>(r)][static_cast<std::size_t>(k)];
      const bool first = order.firstOf[static_cast<std::size_t>(w)] == std::make_pair(r, k);
      if (first)
      {
        points->SetPoint(w, row + 1);
        if (byGlobalId)
        {
          ids->SetValue(w, static_cast<vtkIdType>(row[0]));
        }
      }
      std::size_t column = 4;
      if (what.Surface)
      {
        this->WholeAreas[static_cast<std::size_t>(w)] += row[4];
        for (int c = 0; c < 3; ++c)
        {
          double& normal = this->WholeNormals[3 * static_cast<std::size_t>(w) + c];
          normal = givenNormals ? (first ? row[5 + c] : normal) : normal + row[5 + c];
        }
        column = 8;
      }
      for (std::size_t a = 0; a < arrays; ++a)
      {
        if (first && columns[a] > 0)
        {
          named[a]->SetTuple(w, row + column);
        }
        column += static_cast<std::size_t>(columns[a]);
      }
    }
  }
  this->WholeTriangles.clear();
  if (what.Surface)
  {
    // Every piece's triangles, in its local ids, then in the whole's (ids exact as doubles up to 2^53).
    const std::vector<std::uint32_t> mine =
      n > 0 ? PointMorphTrianglesOf(topo, static_cast<std::size_t>(n)) : std::vector<std::uint32_t>();
    const long long ownCount = static_cast<long long>(mine.size());
    std::vector<long long> idsOf(static_cast<std::size_t>(processes));
    controller->AllGather(&ownCount, idsOf.data(), 1);
    std::vector<vtkIdType> idLengths(static_cast<std::size_t>(processes)), idOffsets(idLengths.size());
    vtkIdType idTotal = 0;
    for (int r = 0; r < processes; ++r)
    {
      idLengths[r] = static_cast<vtkIdType>(idsOf[r]);
      idOffsets[r] = idTotal;
      idTotal += idLengths[r];
    }
    std::vector<double> sent(mine.begin(), mine.end()), got(static_cast<std::size_t>(idTotal));
    controller->AllGatherV(
      sent.data(), got.data(), static_cast<vtkIdType>(sent.size()), idLengths.data(), idOffsets.data());
    for (int r = 0; r < processes; ++r)
    {
      for (vtkIdType q = 0; q < idLengths[r]; ++q)
      {
        const auto k = static_cast<std::size_t>(got[static_cast<std::size_t>(idOffsets[r] + q)]);
        this->WholeTriangles.push_back(
          static_cast<std::uint32_t>(order.wholeOf[static_cast<std::size_t>(r)][k]));
      }
    }
    PointMorphCanonicalTriangles(this->WholeTriangles);
    this->WholeAreas = PointMorphUsableAreas(triangles == 1, std::move(this->WholeAreas));
    this->NormalsEstimated = !givenNormals && triangles == 1;
    if (!givenNormals && triangles == 0)
    {
      this->WholeNormals.clear();
    }
  }
  auto whole = vtkSmartPointer<vtkPolyData>::New();
  whole->SetPoints(points);
  if (byGlobalId)
  {
    whole->GetPointData()->SetGlobalIds(ids);
  }
  for (const auto& array : named)
  {
    if (array)
    {
      whole->GetPointData()->AddArray(array);
    }
  }
  this->WholeData = whole; // a new object: the filter's caches see a new input
  LocalOf(order, me, this->LocalIndex, this->LocalFirst);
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
