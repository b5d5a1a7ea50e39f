/**
 * @class   vtkPointMorphFilter
 * @brief   Physically based morph of one point-sampled surface into another (meshless thin shell).
 *
 * vtkPointMorphFilter takes two point sets with corresponding points: the source on input port 0
 * ("Input") and the target on input port 1 ("Target"). It produces the in-between shape at the
 * requested time t in [0, 1]: t = 0 is the source, t = 1 the target. The in-between shapes minimise
 * the stretching and bending energy of a thin elastic shell whose rest strains are interpolated
 * linearly in t (Bao, Guo, Qin, "Physically based morphing of point-sampled surfaces", Computer
 * Animation and Virtual Worlds 16, 2005, with the corrections of the PointMorph design notes).
 * Method Linear gives the plain blend (1 - t) source + t target for comparison.
 *
 * Correspondence: by index (the point counts must agree) or, when CorrespondenceArrayName names a
 * one-component point array of the target, the target point carrying id i corresponds to source
 * point i (the ids must be a permutation of 0 .. n-1).
 *
 * Time: the filter reports NumberOfFrames time steps evenly spanning [0, 1] and the time range
 * [0, 1]; any t in [0, 1] may be requested (values outside are clamped with a warning). The inputs
 * are requested without a time, so a change of time never re-executes the upstream pipeline, and
 * as a whole (piece 0 of 1) on every process, because the solve is global. In parallel, piece 0 of
 * the output carries the whole frame and the other pieces are empty, so a parallel run gives the
 * same frames as a serial one.
 *
 * Caching: the expensive parts are rebuilt only when what they depend on changes: the plan (nodes,
 * neighbourhoods, charts, shape functions, factorisation) on the source and the geometry options;
 * the target forms on the target and the correspondence array name; the continuation states on the
 * material and the step options. What changed is told by the inputs' stamps (the data object and
 * the modification times of it and of its points), so the filter keeps no copy of the points: the
 * Core plan holds the only one. A change of time only evaluates a frame from the cached states.
 * Method Linear keeps nothing: it reads both inputs on every request.
 *
 * Output: a vtkPolyData with the morphed points, the source's vertices, lines, polygons and strips
 * (for a vtkPolyData source; 0-, 1- and 2-D cells for other point sets; vertex cells for a point
 * cloud), the source's point data (except normals, which no longer apply) and the point arrays
 * Normals (with Method Physical, set as the output's point normals: the unit normal of the morphed
 * shell at each point, oriented once per source so that at t = 0 it agrees with the source's own point
 * normals if it has them, else with the area-weighted normals of its polygons, else (a point cloud)
 * with the sign of Core's local charts, which need not agree between neighbours), Displacement (3
 * components), StretchingEnergy, BendingEnergy and ResidualEnergy (energy per unit
 * area; only with ComputeEnergies and Method Physical) and LogStretchingEnergy, LogBendingEnergy
 * (log10 of the energy, floored at 1e-6 of the top of the path's range), and SimulationNode (unsigned
 * char, Method Physical: 1 at the points the plan chose as simulation nodes). The points and the
 * Core arrays are Core's own buffers, handed to VTK without a copy. Field data: MorphTime (the t
 * used); with Method Physical also Solves (linear solves spent on this frame; 0 when it is
 * interpolated from the cached path), EstimatedError (the automatic model, NumberOfNodes = 0: the
 * frame's estimated distance to the converged path over the diagonal, as Tolerance) and, with
 * ComputeEnergies, TotalStretchingEnergy, TotalBendingEnergy and TotalResidualEnergy, and the path's ranges
 * StretchingEnergyRange, BendingEnergyRange (two components: the smallest value and the 99th percentile over
 * all points of the cached continuation states, the same in every frame: a colour range for the whole morph)
 * and LogStretchingEnergyRange, LogBendingEnergyRange (the same for the log arrays). The four energy point
 * arrays report the path's range as their data range (GetRange, widened to the frame's own extremes;
 * ReportPathRange in PointMorphArrays.h), so that ParaView's colour map set at Apply, t = 0, spans the path.
 * With CountSelfIntersections (both methods, meshes only) also the field value SelfIntersections and
 * the cell array SelfIntersecting (see CountSelfIntersections).
 * The output's DATA_TIME_STEP is the requested time.
 *
 * Parameters: the ranges are Core's (pointmorph::parameterRules in Core/Validation.h, the same as
 * the domains of the server-manager XML); the filter checks its values against them before any work.
 *
 * Bad input (different counts without a correspondence array, bad ids, non-finite coordinates,
 * too few points, parameters out of range) gives an error message naming the stage, the problem
 * and the fix, and an empty output. Both methods validate the points through Core. The inputs are
 * never modified.
 *
 * @sa vtkPolyDataAlgorithm, vtkWarpVector
 */

#ifndef vtkPointMorphFilter_h
#define vtkPointMorphFilter_h

#include "PointMorphFiltersModule.h" // for export macro
#include "vtkPolyDataAlgorithm.h"

#include <string> // for IdArrayName
#include <vector> // for TargetInSourceOrder

class vtkMultiProcessController;
class vtkPointSet;
namespace pointmorph
{
struct Frame;
struct Status;
}

class POINTMORPHFILTERS_EXPORT vtkPointMorphFilter : public vtkPolyDataAlgorithm
{
public:
  static vtkPointMorphFilter* New();
  vtkTypeMacro(vtkPointMorphFilter, vtkPolyDataAlgorithm);
  void PrintSelf(ostream& os, vtkIndent indent) override;

  /// How the in-between shapes are made.
  enum MethodType
  {
    PHYSICAL = 0, ///< thin-shell energy minimisation (the default)
    LINEAR = 1    ///< linear blend of positions (the baseline)
  };

  /// Polynomial basis of the moving least squares approximant.
  enum BasisType
  {
    QUADRATIC = 0,   ///< (1, x, y, x^2, xy, y^2): the default, carries bending
    LINEAR_PAPER = 1 ///< the paper's (1, x, y): cannot carry bending; for comparison only
  };

  ///@{
  /**
   * Connect the target point set (input port 1). SetSourceConnection would clash with the usual
   * meaning of "source" in VTK, so the second input is called the target.
   */
  void SetTargetConnection(vtkAlgorithmOutput* output);
  void SetTargetData(vtkDataObject* target);
  ///@}

  ///@{
  /**
   * Number of time steps reported to the pipeline, evenly spanning [0, 1] (default 101, in [2, 1001]: the
   * quarter times are among the steps; the paper shows 100 frames, and a frame costs about a millisecond).
   * Any time in [0, 1] can be requested, not only these.
   */
  vtkSetMacro(NumberOfFrames, int);
  vtkGetMacro(NumberOfFrames, int);
  ///@}

  ///@{
  /**
   * 0 (default): the automatic model, whose nodes and continuation steps are chosen for Tolerance; an
   * articulated pose (parts turn against each other while the surface stretches) gets 2048 nodes with
   * at most 16 neighbours and steps of 3 iterations (at least 2, one per 0.75 rad of the parts' turn, one
   * more where a state does not settle) instead, without EstimatedError. Above 0: the fixed model, that
   * many simulation nodes chosen by hierarchical clustering (every point when there are fewer; at least
   * NeighborhoodSize + 1), with IncrementalSteps fixed steps; only it spreads over MPI processes.
   */
  vtkSetMacro(NumberOfNodes, vtkIdType);
  vtkGetMacro(NumberOfNodes, vtkIdType);
  ///@}

  ///@{
  /**
   * With NumberOfNodes = 0 (the automatic model): the wanted distance of every frame to the converged
   * path, relative to the Input's bounding-box diagonal (default 1e-3, in (0, 0.1]). The plan chooses
   * the continuation steps and the node count to meet it; field data EstimatedError reports the
   * estimate of each frame in the same units. Unused with NumberOfNodes > 0.
   */
  vtkSetMacro(Tolerance, double);
  vtkGetMacro(Tolerance, double);
  ///@}

  ///@{
  /**
   * With NumberOfNodes = 0: whether the automatic model first measures the scene and gives an
   * articulated pose its articulated model (default on; no EstimatedError there). Off: it always
   * solves its node loop for Tolerance first, and takes the articulated model only where those steps
   * stall. (The articulated model's first step already sends a scene that the measure took for a
   * pose but whose interpolated forms are compatible, such as a bend that stretches only in part, to
   * that loop: docs/Design.md section 2.)
   */
  vtkSetMacro(DetectArticulation, vtkTypeBool);
  vtkGetMacro(DetectArticulation, vtkTypeBool);
  vtkBooleanMacro(DetectArticulation, vtkTypeBool);
  ///@}

  ///@{
  /**
   * Number of nearest nodes in each point's neighbourhood (default 24, in [3, 256]; at least 6 for the
   * quadratic basis; the Input needs at least NeighborhoodSize + 1 points).
   */
  vtkSetMacro(NeighborhoodSize, int);
  vtkGetMacro(NeighborhoodSize, int);
  ///@}

  ///@{
  /** Young's modulus E of the shell (default 1, in [1e-100, 1e100]; it only scales the energies). */
  vtkSetMacro(YoungsModulus, double);
  vtkGetMacro(YoungsModulus, double);
  ///@}

  ///@{
  /** Poisson ratio nu of the shell (default 0.3, in (-1, 0.5): an isotropic material). */
  vtkSetMacro(PoissonRatio, double);
  vtkGetMacro(PoissonRatio, double);
  ///@}

  ///@{
  /**
   * Shell thickness h in data units, in [0, 1e30]; 0 (default) uses 1% of the source's bounding-box
   * diagonal.
   * Thinner shells bend more easily than they stretch (alpha / beta = 12 / h^2).
   */
  vtkSetMacro(Thickness, double);
  vtkGetMacro(Thickness, double);
  ///@}

  ///@{
  /**
   * Per-point materials (soft and stiff regions of one surface): the names of one-component point
   * arrays of the Input holding, per point, a factor on YoungsModulus and an absolute thickness
   * (replacing Thickness there). Empty (default) or "(none)": uniform. Values must be positive and
   * finite; Core checks them.
   */
  vtkSetStringMacro(YoungsModulusScaleArrayName);
  vtkGetStringMacro(YoungsModulusScaleArrayName);
  vtkSetStringMacro(ThicknessArrayName);
  vtkGetStringMacro(ThicknessArrayName);
  ///@}

  ///@{
  /** Number of continuation steps N between t = 0 and t = 1 (default 5, in [1, 1000]). */
  vtkSetMacro(IncrementalSteps, int);
  vtkGetMacro(IncrementalSteps, int);
  ///@}

  ///@{
  /** Gauss-Newton iterations per continuation step (default 2, in [1, 50]). */
  vtkSetMacro(IterationsPerStep, int);
  vtkGetMacro(IterationsPerStep, int);
  ///@}

  ///@{
  /**
   * MiB the frame cache may take (default 256, in [0, 1e6]; 0 never keeps it): above, frames are
   * evaluated from the nodes instead of the cached per-point jets (the same frames to rounding).
   */
  vtkSetMacro(FrameCacheBudget, double);
  vtkGetMacro(FrameCacheBudget, double);
  ///@}

  ///@{
  /** Method: PHYSICAL (0, default) or LINEAR (1, blend of positions). */
  vtkSetMacro(Method, int);
  vtkGetMacro(Method, int);
  void SetMethodToPhysical() { this->SetMethod(PHYSICAL); }
  void SetMethodToLinear() { this->SetMethod(LINEAR); }
  ///@}

  ///@{
  /**
   * Name of a one-component point array on the target holding, for each target point, the index of
   * the source point it corresponds to. Empty (default) or "(by index)": correspondence by index.
   */
  vtkSetStringMacro(CorrespondenceArrayName);
  vtkGetStringMacro(CorrespondenceArrayName);
  ///@}

  ///@{
  /** Compute the energy density arrays and totals (default on). */
  vtkSetMacro(ComputeEnergies, bool);
  vtkGetMacro(ComputeEnergies, bool);
  vtkBooleanMacro(ComputeEnergies, bool);
  ///@}

  ///@{
  /**
   * Carry each point's offset from the node approximant in its local frame (default on), so fine
   * detail below the node spacing follows the surface.
   */
  vtkSetMacro(DetailOffsets, bool);
  vtkGetMacro(DetailOffsets, bool);
  vtkBooleanMacro(DetailOffsets, bool);
  ///@}

  ///@{
  /**
   * Refine every in-between frame at the scale of the point spacing (default on): each short edge
   * between neighbouring points takes its interpolated vector turned by the shell's local rotation, in
   * one sparse solve per cached continuation state, interpolated between them. Off: the shell's points
   * as they are.
   */
  vtkSetMacro(FineLevel, bool);
  vtkGetMacro(FineLevel, bool);
  vtkBooleanMacro(FineLevel, bool);
  ///@}

  ///@{
  /** MLS basis: QUADRATIC (0, default) or LINEAR_PAPER (1, the paper's; for comparison). */
  vtkSetMacro(Basis, int);
  vtkGetMacro(Basis, int);
  ///@}

  ///@{
  /**
   * Count the self-intersections of each frame, for both methods (default off: on cat-05, 14410
   * triangles, a count takes about 0.02 s of CPU, some 30 cached frames). Adds the field data
   * SelfIntersections (int: the number of intersecting pairs of triangles that share no point) and the cell
   * array SelfIntersecting (int: the number of such pairs each cell takes part in, 0 for none). A source
   * without polygons or strips (a point cloud) has no triangles: then neither array is added and a
   * warning is given once per source. See vtkPointMorphSelfIntersections.
   */
  vtkSetMacro(CountSelfIntersections, bool);
  vtkGetMacro(CountSelfIntersections, bool);
  vtkBooleanMacro(CountSelfIntersections, bool);
  ///@}

protected:
  vtkPointMorphFilter();
  ~vtkPointMorphFilter() override;

  int FillInputPortInformation(int port, vtkInformation* info) override;
  int RequestInformation(
    vtkInformation* request, vtkInformationVector** inputVector, vtkInformationVector* outputVector) override;
  int RequestUpdateExtent(
    vtkInformation* request, vtkInformationVector** inputVector, vtkInformationVector* outputVector) override;
  int RequestData(
    vtkInformation* request, vtkInformationVector** inputVector, vtkInformationVector* outputVector) override;

  int NumberOfFrames = 101;
  vtkIdType NumberOfNodes = 0;
  double Tolerance = 1e-3;
  vtkTypeBool DetectArticulation = 1;
  int NeighborhoodSize = 24;
  double YoungsModulus = 1.0;
  double PoissonRatio = 0.3;
  double Thickness = 0.0;
  int IncrementalSteps = 5;
  int IterationsPerStep = 2;
  double FrameCacheBudget = 256.0;
  int Method = PHYSICAL;
  char* CorrespondenceArrayName = nullptr;
  char* YoungsModulusScaleArrayName = nullptr;
  char* ThicknessArrayName = nullptr;
  bool ComputeEnergies = true;
  bool DetailOffsets = true;
  bool FineLevel = true;
  int Basis = QUADRATIC;
  bool CountSelfIntersections = false;

private:
  vtkPointMorphFilter(const vtkPointMorphFilter&) = delete;
  void operator=(const vtkPointMorphFilter&) = delete;

  /**
   * Report an error (vtkErrorMacro) or a warning once per change of the inputs or the properties: a
   * request for another time that fails the same way says nothing again (its output is empty all the
   * same), so that scrubbing a broken morph does not raise the message window at every frame.
   */
  void Say(bool error, const std::string& message);

  ///@{
  /**
   * The steps of RequestData, each reporting its own errors (false: the output stays empty).
   * MorphTime: the requested time, clamped to [0, 1] with a warning. CheckParameters: every value
   * against Core's rules. CheckInputs: both inputs are point sets. LinearFrame / PhysicalFrame: the
   * frame from Core; PhysicalFrame runs UpdatePlan (rebuilt when the source stamp or the geometry
   * options change), UpdateSolverOptions, UpdateTarget (set when the target stamp or the
   * correspondence array changes) and MorphPlan::frame. TargetInSourceOrder: the target points
   * reordered by the correspondence (by index, by the correspondence array, or by global point ids).
   * FillOutput: Core's arrays moved into the output; a mesh's normals are the frame mesh's own, and
   * with sumOver (a plan spread over processes, each outputting its piece) the pieces' polygon normal
   * sums are added by whole point before they are normalised, so a point where pieces meet gets the
   * normal of the whole mesh.
   */
  double MorphTime(vtkInformation* outInfo, vtkDataObject* output);
  /// The global controller when there are several processes (each holding a piece), else nullptr.
  static vtkMultiProcessController* Distributed();
  /// RequestData with several processes: gather the whole input positions (collective), spread the plan
  /// (each process builds and evaluates its own points; the node problem on every process alike; global
  /// sums by AllReduce) and output this process's points with its own cells (docs/Distributed.md). With
  /// CountSelfIntersections or the linear blend: the whole frame on every process, its own points output.
  void DistributedFrame(vtkMultiProcessController* controller, vtkPointSet* source, vtkPointSet* target,
    double t, vtkPolyData* output);
  bool CheckParameters();
  bool CheckInputs(vtkPointSet* source, vtkPointSet* target);
  bool LinearFrame(vtkPointSet* source, vtkPointSet* target, double t, pointmorph::Frame& frame);
  bool PhysicalFrame(vtkPointSet* source, vtkPointSet* target, double t, pointmorph::Frame& frame);
  bool UpdatePlan(vtkPointSet* source);
  bool UpdateSolverOptions(vtkPointSet* source);
  /// The values of the Input point array named by a per-point material property (empty for none).
  bool PerPointValues(
    vtkPointSet* source, const char* property, const char* name, std::vector<double>& values);
  bool UpdateTarget(vtkPointSet* source, vtkPointSet* target);
  bool TargetInSourceOrder(vtkPointSet* source, vtkPointSet* target, std::vector<double>& xyz);
  void FillOutput(vtkPointSet* source, double t, pointmorph::Frame& frame, vtkPolyData* output,
    vtkMultiProcessController* sumOver = nullptr);
  /// The SelfIntersections field value and SelfIntersecting cell array of the filled output.
  void AddSelfIntersections(vtkPolyData* output);
  ///@}
  /// The correspondence array's name, empty for correspondence by index.
  std::string IdArrayName() const;
  /// True if status is ok; otherwise reports it (an error naming the stage, or a cancellation warning).
  bool Succeeded(const pointmorph::Status& status, const char* stage);

  class vtkInternals;
  vtkInternals* Internals;
};

#endif
