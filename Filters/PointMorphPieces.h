/**
 * @file   PointMorphPieces.h
 * @brief  The whole of an input distributed over MPI processes, and each process's piece of a frame.
 *
 * Under pvbatch or a pvserver with several processes the pipeline gives every process its own piece
 * of each input (a partitioned reader, D3, Redistribute DataSet). The morph's simulation nodes,
 * quadrature and continuation are global, so every process needs the whole source and target:
 * PointMorphWholeInput gathers them (with GlobalIds: points with equal ids merged into one, so a point
 * duplicated where two pieces meet is one point of the shell, and the whole in the order of the ids,
 * whatever the partition; without: pieces in rank order), and
 * PointMorphExtractPiece hands each process back its own points of a whole frame, with its own cells.
 * Every process then outputs a piece, and the pieces together are the whole frame.
 *
 * The whole positions are small (24 bytes a point); what each process builds and evaluates of them
 * is its own piece (vtkPointMorphFilter passes LocalToWhole and LocalCounted to Core as a
 * pointmorph::Distribution).
 *
 * Internal to the Filters module (not wrapped).
 * @sa vtkPointMorphFilter
 */
#ifndef PointMorphPieces_h
#define PointMorphPieces_h

#include "vtkSmartPointer.h"
#include "vtkType.h"

#include <string>
#include <cstdint>
#include <vector>

class vtkMultiProcessController;
class vtkPointSet;
class vtkPolyData;

/**
 * What a gather brings to every process.
 *
 * With Cells, the whole data set: points, the point arrays all pieces have, cells (what the whole-frame
 * paths need: the self-intersection count, the linear blend). Without, only what a plan spread over the
 * processes reads of the whole: the points, the global ids, the named point arrays, and (Surface) each
 * point's area and normal summed over the triangles of every piece around it. That is about 90 bytes a
 * point instead of about 200 for the whole of a triangle mesh with its cells, sent as plain arrays (no
 * data-set marshalling: at 1M points the whole gather took 27 s, this one under a second).
 */
struct PointMorphGather
{
  bool Cells = true;
  bool Surface = false;
  std::vector<std::string> Arrays; ///< without Cells: the point arrays to bring (missing ones are left out)

  bool operator==(const PointMorphGather& o) const
  {
    return this->Cells == o.Cells && this->Surface == o.Surface && this->Arrays == o.Arrays;
  }
};

/**
 * The whole of one input over all processes of a controller, the same on every process.
 */
class PointMorphWholeInput
{
public:
  /**
   * Collective: every process must call it, with its own piece (nullptr or an empty set for none) and
   * the same what. Gathers again only when some process's piece (or what) changed since the last
   * call, so that an unchanged whole keeps its object and modification time (the filter's caches key
   * on them).
   */
  void Update(vtkMultiProcessController* controller, vtkPointSet* local, const PointMorphGather& what = {});

  /// The whole input: a vtkPolyData, in the order of the global ids (without them: rank 0's piece first).
  /// Without PointMorphGather::Cells it has points and point arrays only.
  vtkPolyData* Whole() const { return this->WholeData; }

  /// Whether Whole() has the pieces' cells (PointMorphGather::Cells).
  bool HasCells() const { return this->What.Cells; }

  /// With PointMorphGather::Surface: the whole's areas as PointMorphUsableAreas gives them (the
  /// pieces' sums added), and its normals as PointMorphNormalsOf would give them for the whole with
  /// its cells (the pieces' own normals when every piece has them, else the pieces' sums added, else
  /// none), with estimated as PointMorphNormalsOf sets it.
  const std::vector<double>& Areas() const { return this->WholeAreas; }
  /// With PointMorphGather::Surface: every piece's triangles in the whole's point ids, as
  /// PointMorphTrianglesOf gives them for the whole with its cells.
  const std::vector<std::uint32_t>& Triangles() const { return this->WholeTriangles; }
  const std::vector<double>& Normals(bool& estimated) const
  {
    estimated = this->NormalsEstimated;
    return this->WholeNormals;
  }

  /// Where each point of this process's piece sits in Whole().
  const std::vector<vtkIdType>& LocalToWhole() const { return this->LocalIndex; }

  /// Per point of this process's piece: 1 if the whole point was taken from it (the first piece, in
  /// rank order, that holds a point shared by several), so that a global sum counts every point once.
  const std::vector<unsigned char>& LocalCounted() const { return this->LocalFirst; }

private:
  void GatherWhole(vtkMultiProcessController* controller, vtkPointSet* local);
  void GatherPoints(vtkMultiProcessController* controller, vtkPointSet* local);

  PointMorphGather What;
  vtkSmartPointer<vtkPolyData> WholeData;
  std::vector<double> WholeAreas;
  std::vector<std::uint32_t> WholeTriangles;
  std::vector<double> WholeNormals;
  bool NormalsEstimated = false;
  std::vector<vtkIdType> LocalIndex;
  std::vector<unsigned char> LocalFirst;
  const void* LocalObject = nullptr;
  vtkMTimeType LocalTime = 0;
};

/**
 * This process's piece of a whole frame: the whole output's points and point arrays at the local
 * points, the local piece's cells (and cell data when the piece is a polydata, as the serial output
 * passes the source's), the whole output's field data (the frame totals are global).
 */
void PointMorphExtractPiece(
  vtkPolyData* wholeOutput, const PointMorphWholeInput& source, vtkPointSet* localSource, vtkPolyData* piece);

#endif
// VTK-HeaderTest-Exclude: PointMorphPieces.h
