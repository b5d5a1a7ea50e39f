/**
 * @class   vtkPointCorrespondenceFilter
 * @brief   Registers one surface onto another sampled independently, so that Point Morph can morph them.
 *
 * vtkPointCorrespondenceFilter takes the source on input port 0 ("Input") and any point set or mesh on
 * input port 1 ("Target"), of any point count and order. It produces a vtkPolyData with the Input's
 * points count and cells in which point i is where Input point i lands on the Target surface, so that
 * the output is a target for vtkPointMorphFilter corresponding to the Input by index:
 * PointMorph(Input=src, Target=PointCorrespondence(Input=src, Target=tgt)).
 *
 * Method (PointMorph Core, Core/Registration.h): a rigid start that survives any rotation of the
 * target (candidate orientations from the principal axes, scale from the second moments, each refined
 * by rigid point-to-plane ICP; the lowest symmetric residual wins), then a non-rigid ICP regularised by
 * the morph's own thin-shell energy with the placed Input as rest shape, stiffness annealed from stiff
 * to soft (Amberg et al. 2007), solved by Gauss-Newton with CHOLMOD on the simulation nodes; finally
 * each point is projected onto the Target's tangent plane. Normals: the inputs' point normals if they
 * have them, else the area-weighted normals of their polygons, else (point clouds) estimated.
 *
 * Landmarks: optional pairs (Input point id, Target point id), AddLandmarkPair(i, j), for symmetric
 * shapes and large pose changes; ParaView shows point ids in its spreadsheet view.
 *
 * Output point arrays: TargetDistance (distance of each output point to the Target surface) and
 * NearestTargetId (the Target point nearest it). Field data: MeanResidual (mean TargetDistance over the
 * Target's bounding-box diagonal), TargetCoverage (fraction of Target points within CoverageRadius x
 * diagonal of an output point) and MeanTargetToOutput (mean distance of the Target points to the
 * output, over the diagonal). A coverage below 95% is a warning: a region of the Target was not
 * reached, the registration failed there (give landmarks).
 *
 * Bad input (a missing input, empty or non-finite points, too few Target points, landmark ids out of
 * range or repeated) gives an error naming the problem and the fix, and an empty output. The inputs are
 * never modified. Progress is reported, and an abort stops the registration at its next iteration.
 *
 * @sa vtkPointMorphFilter, vtkIterativeClosestPointTransform
 */

#ifndef vtkPointCorrespondenceFilter_h
#define vtkPointCorrespondenceFilter_h

#include "PointMorphFiltersModule.h" // for export macro
#include "vtkPolyDataAlgorithm.h"

#include <vector> // for Landmarks

class POINTMORPHFILTERS_EXPORT vtkPointCorrespondenceFilter : public vtkPolyDataAlgorithm
{
public:
  static vtkPointCorrespondenceFilter* New();
  vtkTypeMacro(vtkPointCorrespondenceFilter, vtkPolyDataAlgorithm);
  void PrintSelf(ostream& os, vtkIndent indent) override;

  ///@{
  /** Connect the target point set (input port 1). */
  void SetTargetConnection(vtkAlgorithmOutput* output);
  void SetTargetData(vtkDataObject* target);
  ///@}

  ///@{
  /**
   * Landmark pairs (Input point id, Target point id), each id used once per side. Checked when the
   * filter runs (ids out of range or repeated are an error).
   */
  void AddLandmarkPair(int sourceId, int targetId);
  void RemoveAllLandmarkPairs();
  int GetNumberOfLandmarkPairs() const { return static_cast<int>(this->Landmarks.size() / 2); }
  ///@}

  ///@{
  /**
   * Simulation nodes of the shell regulariser; 0 (default) chooses automatically (all points up to
   * 1024, else 1024 by clustering). Otherwise at least 25.
   */
  vtkSetMacro(NumberOfNodes, vtkIdType);
  vtkGetMacro(NumberOfNodes, vtkIdType);
  ///@}

  ///@{
  /** Radius, over the Target's diagonal, within which a Target point counts as covered (default 0.02). */
  vtkSetMacro(CoverageRadius, double);
  vtkGetMacro(CoverageRadius, double);
  ///@}

  ///@{
  /**
   * The two surfaces are poses of one shape (near-isometric, e.g. an animal in two poses): the rigid
   * start's scale is the ratio of their areas, held fixed (default off: for different shapes the scale
   * that matches their spread is the better start).
   */
  vtkSetMacro(ScaleFromArea, bool);
  vtkGetMacro(ScaleFromArea, bool);
  vtkBooleanMacro(ScaleFromArea, bool);
  ///@}

  ///@{
  /**
   * The two surfaces are poses of one shape: after the first non-rigid pass, a second one whose rest
   * shape is the Input at the ratio of the areas, placed onto the first pass and guided by it (cat-01:
   * 3.8% -> 2.8% mean error, the points far off 4.3% -> 0.07%; about twice the time). Default off: for
   * different shapes (a sphere onto a cow) the area says nothing about the scale.
   */
  vtkSetMacro(PosesOfOneShape, bool);
  vtkGetMacro(PosesOfOneShape, bool);
  vtkBooleanMacro(PosesOfOneShape, bool);
  ///@}

  ///@{
  /**
   * How many rigid placements are each carried through the registration (its first pass), the map that folds
   * and stretches the surface least kept (default 4; 1 to 24; field data GlobalCandidate says which won):
   * first the intrinsic placement (the two surfaces' wave kernel signatures matched, a placement fitted
   * to the matches), then the best principal-axis placements (distinct orientations, by their rigid
   * residual). More tries a symmetric shape's mirror placements too, at one registration each. With
   * LandmarkPairs one is carried: their fit.
   */
  vtkSetClampMacro(PlacementsTried, int, 1, 24);
  vtkGetMacro(PlacementsTried, int);
  ///@}

  ///@{
  /**
   * Swap the map's left and right: for an Input whose left and right are mirror images, a map that came
   * out with them swapped (the left leg on the Target's right leg) is swapped back (output point i is
   * the map's value at the mirror image of Input point i). An Input with no mirror symmetry is an
   * error. Off by default.
   */
  vtkSetMacro(SymmetricFlip, bool);
  vtkGetMacro(SymmetricFlip, bool);
  vtkBooleanMacro(SymmetricFlip, bool);
  ///@}

protected:
  vtkPointCorrespondenceFilter();
  ~vtkPointCorrespondenceFilter() override;

  int FillInputPortInformation(int port, vtkInformation* info) override;
  int RequestData(vtkInformation*, vtkInformationVector**, vtkInformationVector*) override;

  vtkIdType NumberOfNodes = 0;
  double CoverageRadius = 0.02;
  bool ScaleFromArea = false;
  bool PosesOfOneShape = false;
  int PlacementsTried = 4;
  bool SymmetricFlip = false;
  std::vector<int> Landmarks; // i0, j0, i1, j1, ...

private:
  vtkPointCorrespondenceFilter(const vtkPointCorrespondenceFilter&) = delete;
  void operator=(const vtkPointCorrespondenceFilter&) = delete;
};

#endif
