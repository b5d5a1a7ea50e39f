/**
 * @class   vtkPointMorphSelfIntersections
 * @brief   Finds the pairs of non-adjacent triangles of a surface mesh that intersect.
 *
 * vtkPointMorphSelfIntersections measures how much a morph makes a surface pass through itself (the
 * paper's claim against the linear blend). The triangles are those of a vtkPolyData's polygons (fanned
 * from their first point, as vtkPointMorphFilter fans them for the areas) and triangle strips; vertices
 * and lines have none. Two triangles are adjacent when they share a point id; adjacent pairs always
 * touch and are never tested, so a pair that folds through itself around a shared point is not counted
 * either. A pair counts when the two closed triangles have a point in common: a crossing, a corner
 * touching the other triangle, or a coplanar overlap. Triangles of zero area (repeated or collinear
 * corners) are skipped.
 *
 * Candidates are the pairs whose bounding boxes overlap, found by sorting the boxes along the longest
 * axis of the mesh and sweeping (vtkStaticCellLocator::FindCellsWithinBounds was measured 5 times
 * slower with tuned bins and 150 times slower with its automatic ones: see the .cxx). Each candidate is
 * tested exactly with vtkTriangle::TrianglesIntersect (Guigue-Devillers orientation predicates). That
 * test calls a determinant below 256 machine epsilons (an absolute threshold on a length cubed)
 * coplanar, so the points are first mapped into the unit box of the mesh: then the threshold is a
 * relative one and the answer does not depend on the units. The sweep is split over Core's worker
 * threads (pointmorph::parallelFor: vtkSMPTools is sequential in this ParaView build).
 *
 * Pairs are counted per triangle pair: two polygons fanned into k and m triangles make up to k m
 * pairs. For a triangle mesh the sum of the per-cell partner counts is twice the number of pairs.
 *
 * @sa vtkTriangle, vtkIntersectionPolyDataFilter, vtkPointMorphFilter
 */

#ifndef vtkPointMorphSelfIntersections_h
#define vtkPointMorphSelfIntersections_h

#include "vtkType.h" // for vtkIdType

#include <utility> // for std::pair
#include <vector>  // for Pairs, Partners

class vtkPolyData;

class vtkPointMorphSelfIntersections
{
public:
  /// What Find reports.
  struct Result
  {
    /// Triangles the mesh's polygons and strips make (zero-area ones included: they are skipped).
    vtkIdType Triangles = 0;
    /// The intersecting triangle pairs as the ids of the cells they belong to (first <= second, in
    /// the mesh's cell order: vertices, lines, polygons, strips), sorted. A polygon pair appears once
    /// for every pair of their fan triangles that intersects.
    std::vector<std::pair<vtkIdType, vtkIdType>> Pairs;
    /// For every cell of the mesh, the number of pairs it takes part in (0 for vertices and lines; a
    /// pair of two triangles of one strip counts twice there).
    std::vector<int> Partners;
  };

  /// The intersecting pairs of mesh (its points and its polygons and strips; nothing is modified).
  static Result Find(vtkPolyData* mesh);
};

#endif
