/**
 * @class vtkPhysicalTemporalInterpolator
 * @brief Physically based in-betweens of a keyframe series: a temporal point set played through
 * Point Morph's thin-shell path from keyframe to keyframe, with a velocity continuous at the keyframes.
 *
 * The one input is a temporal point set with K >= 2 time steps (the keyframes), the same points in the
 * same order at every step (a file series, a .pvd, a simulation's saved steps); its time values need
 * not be uniform. Segment k is a vtkPointMorphFilter from keyframe k to keyframe k+1 (its own plan and
 * continuation, cached), played through a time warp chosen so that the motion does not jump at the
 * keyframes (pointmorph::keyframeWarps, Core/Morph/KeyframeTiming.h says how and where it is exact).
 * At each input time the output is that keyframe exactly; any time in the input's range can be
 * requested; times outside are clamped to it.
 *
 * The output's time steps follow ParaView's Temporal Interpolator: DiscreteTimeStepInterval > 0 gives
 * steps at that interval from the first time; otherwise ResampleFactor > 0 gives that many steps per
 * keyframe interval; both 0 (the default) report the time range only, so any time can be shown.
 *
 * The output is what Point Morph outputs at the segment's parameter (points with the keyframes' cells,
 * Normals, Displacement, the energies when ComputeEnergies is on, relative to the segment's start
 * keyframe, and their field data), plus field data SeriesTime (the time shown), Keyframe (the segment's
 * first keyframe index) and MorphTime (the segment's parameter after the warp). Scrubbing costs a frame:
 * the keyframes are cached (vtkMultiTimeStepAlgorithm), each segment's path is solved once.
 *
 * The material and model properties are Point Morph's, applied to every segment. Spread over MPI
 * processes each segment's Point Morph is collective and each process outputs its own piece; every
 * early return is agreed by all processes and the warps come from global sums (no process waits in a
 * collective another left; TestPhysicalTemporalParallel).
 *
 * @sa vtkPointMorphFilter pointmorph::keyframeWarps
 */
#ifndef vtkPhysicalTemporalInterpolator_h
#define vtkPhysicalTemporalInterpolator_h

#include "vtkMultiTimeStepAlgorithm.h"
#include "PointMorphFiltersModule.h" // for export macro

#include <memory> // for std::unique_ptr

class POINTMORPHFILTERS_EXPORT vtkPhysicalTemporalInterpolator : public vtkMultiTimeStepAlgorithm
{
public:
  static vtkPhysicalTemporalInterpolator* New();
  vtkTypeMacro(vtkPhysicalTemporalInterpolator, vtkMultiTimeStepAlgorithm);
  void PrintSelf(ostream& os, vtkIndent indent) override;

  ///@{
  /// Output time steps at this interval from the first input time (0: see ResampleFactor).
  vtkSetMacro(DiscreteTimeStepInterval, double);
  vtkGetMacro(DiscreteTimeStepInterval, double);
  ///@}
  ///@{
  /// With DiscreteTimeStepInterval 0: this many output steps per keyframe interval (0: the time range
  /// only, any time).
  vtkSetMacro(ResampleFactor, int);
  vtkGetMacro(ResampleFactor, int);
  ///@}

  ///@{
  /// Point Morph's properties, applied to every segment (vtkPointMorphFilter documents them).
  vtkSetMacro(NumberOfNodes, vtkIdType);
  vtkGetMacro(NumberOfNodes, vtkIdType);
  vtkSetMacro(Tolerance, double);
  vtkGetMacro(Tolerance, double);
  vtkSetMacro(NeighborhoodSize, int);
  vtkGetMacro(NeighborhoodSize, int);
  vtkSetMacro(YoungsModulus, double);
  vtkGetMacro(YoungsModulus, double);
  vtkSetMacro(PoissonRatio, double);
  vtkGetMacro(PoissonRatio, double);
  vtkSetMacro(Thickness, double);
  vtkGetMacro(Thickness, double);
  vtkSetMacro(IncrementalSteps, int);
  vtkGetMacro(IncrementalSteps, int);
  vtkSetMacro(IterationsPerStep, int);
  vtkGetMacro(IterationsPerStep, int);
  vtkSetMacro(FineLevel, bool);
  vtkGetMacro(FineLevel, bool);
  vtkSetMacro(ComputeEnergies, bool);
  vtkGetMacro(ComputeEnergies, bool);
  ///@}

protected:
  vtkPhysicalTemporalInterpolator();
  ~vtkPhysicalTemporalInterpolator() override;

  int FillInputPortInformation(int port, vtkInformation* info) override;
  int FillOutputPortInformation(int port, vtkInformation* info) override;
  int RequestDataObject(vtkInformation*, vtkInformationVector**, vtkInformationVector*) override;
  int RequestInformation(vtkInformation*, vtkInformationVector**, vtkInformationVector*) override;
  int RequestUpdateExtent(vtkInformation*, vtkInformationVector**, vtkInformationVector*) override;
  int Execute(vtkInformation* request, const std::vector<vtkSmartPointer<vtkDataObject>>& inputs,
    vtkInformationVector* outputVector) override;

  double DiscreteTimeStepInterval = 0.0;
  int ResampleFactor = 0;
  // Point Morph's properties: its defaults, read from a vtkPointMorphFilter in the constructor.
  vtkIdType NumberOfNodes;
  double Tolerance;
  int NeighborhoodSize;
  double YoungsModulus;
  double PoissonRatio;
  double Thickness;
  int IncrementalSteps;
  int IterationsPerStep;
  bool FineLevel;
  bool ComputeEnergies;

private:
  vtkPhysicalTemporalInterpolator(const vtkPhysicalTemporalInterpolator&) = delete;
  void operator=(const vtkPhysicalTemporalInterpolator&) = delete;

  struct vtkInternals;
  std::unique_ptr<vtkInternals> Internals;
  bool BuildSegments(const std::vector<vtkSmartPointer<vtkDataObject>>& inputs);
  bool ComputeWarps();
};

#endif
