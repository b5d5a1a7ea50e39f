// PointMorph Core, stage 5: a frame at any t. Cubic Hermite interpolation of the cached path (from the
// frame cache's jets when it is kept), every surfel evaluated from the nodes with its detail offset and
// its energy densities (ShellEnergy, the kernel the assembly uses), and the rigid placement (Kabsch +
// slerp, or an anchor region).
#include "Morph/MorphPlanImpl.h"

#include "Numerics/Parallel.h"
#include "Shell/ShellEnergy.h"

#include <Eigen/Dense>

#include <cmath>

namespace pointmorph
{

namespace
{
// The cubic Hermite weights at s in (0, 1) of a segment of length h (linear where the states have no
// tangents: the paper's naive increments).
struct HermiteWeights
{
  bool tangents;
  double h00, h01, h10, h11;
};
HermiteWeights hermiteWeights(bool tangents, double s, double h)
{
  const double h00 = tangents ? (2 * s - 3) * s * s + 1 : 1 - s;
  return { tangents, h00, 1 - h00, tangents ? ((s - 2) * s + 1) * s * h : 0.0,
    tangents ? (s - 1) * s * s * h : 0.0 };
}
// The path's nodes between two states.
void interpolateNodes(
  const StepState& A, const StepState& B, const HermiteWeights& w, std::vector<Eigen::Vector3d>& x)
{
  x.resize(A.x.size());
  for (std::size_t I = 0; I < x.size(); ++I)
  {
    x[I] = w.h00 * A.x[I] + w.h01 * B.x[I];
    if (w.tangents)
    {
      x[I] += w.h10 * A.v[I] + w.h11 * B.v[I];
    }
  }
}
} // namespace

// Unplaced surfel positions and energies of node configuration x (positions written to out.positions).
void MorphPlanImpl::evaluateFrame(const std::vector<Eigen::Vector3d>& x, double t, Frame& out) const
{
  evaluateSurfels([&](std::size_t, std::size_t q, ApproximantJet& jet) { plan.jetAt(q, x, jet); }, t, out);
}

// The same from any source of per-surfel jets: jetAt(j, q, jet) fills the jet of output point j, surfel q.
template <class JetAt>
void MorphPlanImpl::evaluateSurfels(const JetAt& jetAt, double t, Frame& out) const
{
  const std::size_t n = plan.output.size();
  out.positions.assign(3 * n, 0.0);
  out.normals.assign(3 * n, 0.0);
  const bool energies = solver.computeEnergies;
  out.stretchingEnergy.assign(energies ? n : 0, 0.0);
  out.bendingEnergy.assign(energies ? n : 0, 0.0);
  out.residualEnergy.assign(energies ? n : 0, 0.0);
  parallelFor(
    n, ParallelWork / std::max<std::size_t>(plan.K, 1), [&](std::size_t chunkBegin, std::size_t chunkEnd) {
      for (long long jj = (long long)chunkBegin; jj < (long long)chunkEnd; ++jj)
      {
        const std::size_t j = std::size_t(jj), q = plan.output[j];
        const Surfel& s = plan.surfels[q];
        ApproximantJet jet;
        jetAt(j, q, jet);
        SurfaceGeometry geo;
        const bool defined = geometryFromJet(jet, geo, false); // position is set even where degenerate
        const bool ok = defined && s.valid;
        // The chart normal with the surfel's fixed sign (where the shell is degenerate at t, the
        // source's), and the reference normal turned with it (OrientationData); placed with the frame
        // below. Every normal stays a unit vector.
        const Eigen::Vector3d chart0 = orientation.at(q) * s.normal0;
        const Eigen::Vector3d normal =
          orientation.follow(q, defined ? orientation.at(q) * geo.normal : chart0, chart0);
        for (int c = 0; c < 3; ++c)
        {
          out.normals[3 * j + c] = normal[c];
        }
        Eigen::Vector3d y;
        if (solver.detailOffsets && ok)
        {
          y = geo.position + detailFrame(geo) * ((1.0 - t) * s.detail0 + t * target.detailT[q]);
        }
        else
        {
          y = plan.source[plan.points[q]] + (geo.position - s.position0);
        }
        out.positions[3 * j] = y.x();
        out.positions[3 * j + 1] = y.y();
        out.positions[3 * j + 2] = y.z();
        if (energies && ok)
        {
          // Densities per unit area (weight 1): against the source forms, and against the target forms
          // interpolated to t (the energy the continuation minimised).
          const Eigen::Matrix3d D = constitutiveMatrix(s.g0, material.nu);
          const ShellEnergies strain = shellEnergies(
            strainsFromRest(geo.g, geo.b, s.g0, s.b0), D, material.alphaAt(q), material.betaAt(q));
          const ShellEnergies residual =
            shellEnergies(residualStrains(geo.g, geo.b, s.g0, s.b0, target.gT[q], target.bT[q], t), D,
              material.alphaAt(q), material.betaAt(q));
          out.stretchingEnergy[j] = strain.membrane;
          out.bendingEnergy[j] = strain.bending;
          out.residualEnergy[j] = residual.total();
        }
      }
    });
}

Status MorphPlanImpl::frame(double t, Frame& out, const ProgressCallback& progress)
{
  if (!target.set)
  {
    return Status::invalid("no target set: connect a target point set with the same number of points");
  }
  if (!std::isfinite(t))
  {
    return Status::invalid("the requested time is not finite");
  }
  t = std::min(1.0, std::max(0.0, t));
  out = Frame();
  out.t = t;
  if (target.rigid)
  {
    rigidFrame(t, out);
  }
  else
  {
    if (Status s = computeStates(progress); !s)
    {
      return s;
    }
    if (Status s = interpolatedFrame(t, out, progress); !s)
    {
      return s;
    }
    // The fine level before the placement: it is covariant under a rigid motion of the frame, and the
    // placement then fits the refined frame (an anchor region's centroid stays on its path).
    if (Status s = refineFrame(t, out, progress); !s)
    {
      return s;
    }
    placeRigidly(t, out);
    for (int c = 0; c < 2; ++c)
    {
      out.stretchingEnergyRange[c] = path.stretchingRange[c];
      out.bendingEnergyRange[c] = path.bendingRange[c];
    }
  }
  return finishFrame(out);
}

// A rigid motion of the source: no elastic solve at all, zero energies.
void MorphPlanImpl::rigidFrame(double t, Frame& out) const
{
  const std::size_t n = plan.output.size();
  const RigidMotion m = interpolate(target.rigidMotion, t);
  out.positions.resize(3 * n);
  out.normals.resize(3 * n);
  for (std::size_t j = 0; j < n; ++j)
  {
    const std::size_t q = plan.output[j];
    const Eigen::Vector3d y = m.apply(plan.source[plan.points[q]]);
    const Eigen::Vector3d chart0 = orientation.at(q) * plan.surfels[q].normal0;
    const Eigen::Vector3d normal = m.rotation * orientation.follow(q, chart0, chart0);
    for (int c = 0; c < 3; ++c)
    {
      out.positions[3 * j + c] = y[c];
      out.normals[3 * j + c] = normal[c];
    }
  }
  const bool energies = solver.computeEnergies;
  out.stretchingEnergy.assign(energies ? n : 0, 0.0);
  out.bendingEnergy.assign(energies ? n : 0, 0.0);
  out.residualEnergy.assign(energies ? n : 0, 0.0);
  out.diagnostics.rigidShortcut = true;
}

// The unplaced surfels at t: at a cached step its state, between steps the cubic Hermite interpolation
// of the path (third order in the step; linear for the paper's naive increments, which have no tangents),
// from the frame cache's jets when it is kept, else from interpolated node positions (and, with
// frameIterations, Gauss-Newton iterations at t from there).
Status MorphPlanImpl::interpolatedFrame(double t, Frame& out, const ProgressCallback& progress)
{
  const int N = int(path.states.size()) - 1;
  const bool naive = solver.update == UpdateRule::NaiveIncrement;
  int k = 0;
  bool between = false;
  double s = 0.0, dt = 1.0 / N;
  if (stepsByNeed())
  {
    // Steps by need: the segment [t_k, t_k+1] holding t, and the estimated distance to the converged path:
    // the segment's estimate (the Hermite error's at the midpoint) all along the segment, plus the states'
    // own convergence. Not shaped as the interpolation error, 16 s^2 (1 - s)^2: away from the midpoint the
    // frames are no closer (the bar bent by 180 degrees at 1e-5: 5.5e-6 from the converged path at
    // t = 0.15, where the shaped estimate said 4.2e-7).
    k = int(std::upper_bound(path.times.begin(), path.times.end(), t) - path.times.begin()) - 1;
    k = std::min(std::max(k, 0), N);
    between = k < N && t > path.times[std::size_t(k)];
    if (between)
    {
      dt = path.times[std::size_t(k) + 1] - path.times[std::size_t(k)];
      s = (t - path.times[std::size_t(k)]) / dt;
    }
    out.diagnostics.nearestCachedStep = s < 0.5 ? k : k + 1;
    const double converged =
      (1.0 - s) * path.stateError[std::size_t(k)] + (between ? s * path.stateError[std::size_t(k) + 1] : 0.0);
    out.diagnostics.estimatedError =
      ((between ? path.segmentError[std::size_t(k)] : 0.0) + converged + automatic.errorAt(t)) /
      stats.diagonal;
  }
  else
  {
    const double kt = t * N;
    k = int(std::floor(kt + 1e-12));
    k = std::min(std::max(k, 0), N);
    out.diagnostics.nearestCachedStep = int(std::lround(kt));
    between = k < N && kt - k > 1e-12;
    s = between ? kt - k : 0.0;
    if (plan.geometry.placement == NodePlacement::Automatic && !automatic.fixedSteps)
    {
      out.diagnostics.estimatedError = automatic.errorAt(t) / stats.diagonal; // the node part only
    }
  }
  const StepState& A = path.states[std::size_t(k)];
  const StepState& B = path.states[std::size_t(std::min(k + 1, N))];
  const HermiteWeights hw = hermiteWeights(between && !A.v.empty() && !B.v.empty(), s, dt);
  const int frameIterations = between && !naive ? solver.frameIterations : 0;
  if (!path.stateJets.empty() && frameIterations == 0)
  {
    const std::vector<ApproximantJet>& JA = path.stateJets[std::size_t(k)];
    const std::vector<ApproximantJet>& JB = path.stateJets[std::size_t(std::min(k + 1, N))];
    if (between)
    {
      evaluateSurfels(
        [&](std::size_t j, std::size_t, ApproximantJet& jet) {
          jet.columns = hw.h00 * JA[2 * j].columns + hw.h01 * JB[2 * j].columns +
            hw.h10 * JA[2 * j + 1].columns + hw.h11 * JB[2 * j + 1].columns;
        },
        t, out);
    }
    else
    {
      evaluateSurfels([&](std::size_t j, std::size_t, ApproximantJet& jet) { jet = JA[2 * j]; }, t, out);
    }
  }
  else
  {
    std::vector<Eigen::Vector3d> x = A.x;
    if (between)
    {
      interpolateNodes(A, B, hw, x);
    }
    for (int it = 0; it < frameIterations; ++it)
    {
      if (Status st = gaussNewtonStep(x, t, t, false, nullptr); !st)
      {
        return st;
      }
      ++out.diagnostics.solves;
      if (!report(progress, (it + 1.0) / frameIterations, "frame"))
      {
        return Status::cancelled();
      }
    }
    evaluateFrame(x, t, out);
  }
  return Status::success();
}

// The frame's rigid placement: R(t) = slerp(I, R1, t) about its centroid, or the anchor region following
// the interpolated rigid motion of its source and target positions.
RigidMotion MorphPlanImpl::placement(double t, const Frame& out) const
{
  const std::size_t n = plan.output.size();
  Points y(n);
  for (std::size_t j = 0; j < n; ++j)
  {
    y[j] = Eigen::Vector3d(out.positions[3 * j], out.positions[3 * j + 1], out.positions[3 * j + 2]);
  }
  RigidMotion place;
  if (solver.anchors.empty())
  {
    // R(t) = slerp(I, R1, t) about the frame's centroid; centroid moved linearly source -> target.
    const Eigen::Vector3d cy = weightedCentroid(y, plan.outputWeight, &distribution.reduce);
    const RigidMotion r = interpolate(path.endAlignment, t);
    place.rotation = r.rotation;
    place.from = cy;
    const Eigen::Vector3d c0 = target.rigidMotion.from, cT = target.rigidMotion.to;
    place.to = (1.0 - t) * c0 + t * cT;
  }
  else
  {
    // The anchor region follows the interpolated rigid motion of source anchors -> target anchors.
    // (Uniform weights over the anchors, each counted by one process.)
    Points a0, aT, ay;
    std::vector<double> w;
    for (std::size_t j = 0; j < n; ++j)
    {
      const std::size_t p = plan.outputPoint(j);
      if (solver.anchors[p])
      {
        a0.push_back(plan.source[p]);
        aT.push_back(target.points[p]);
        ay.push_back(y[j]);
        w.push_back(counts(j) ? 1.0 : 0.0);
      }
    }
    const ReduceCallback* all = &distribution.reduce;
    const RigidMotion pt = interpolate(kabsch(a0, aT, w, all), t);
    for (auto& p : a0)
    {
      p = pt.apply(p);
    }
    place = kabsch(ay, a0, w, all);
  }
  return place;
}

Eigen::Matrix3d MorphPlanImpl::placementTurn(double t, const Frame& out) const
{
  return solver.anchors.empty() ? interpolate(path.endAlignment, t).rotation : placement(t, out).rotation;
}

void MorphPlanImpl::placeRigidly(double t, Frame& out) const
{
  const RigidMotion place = placement(t, out);
  for (std::size_t j = 0; j < plan.output.size(); ++j)
  {
    const Eigen::Vector3d p =
      place.apply(Eigen::Vector3d(out.positions[3 * j], out.positions[3 * j + 1], out.positions[3 * j + 2]));
    const Eigen::Vector3d normal =
      place.rotation * Eigen::Vector3d(out.normals[3 * j], out.normals[3 * j + 1], out.normals[3 * j + 2]);
    for (int c = 0; c < 3; ++c)
    {
      out.positions[3 * j + c] = p[c];
      out.normals[3 * j + c] = normal[c];
    }
  }
}

namespace
{
// The fine level's part of a frame's progress: it follows the continuation's (which ends at 1), so it
// takes the last 5% (the frame's bar does not run back).
bool reportFine(const ProgressCallback& progress, double fraction)
{
  return report(progress, 0.95 + 0.05 * fraction, "fine level");
}
} // namespace

bool MorphPlanImpl::refines(double t) const
{
  // At the ends the surfels are the source and the target exactly, and so is the fine level's minimiser;
  // a frame without every point (and no processes to gather them from) has nothing to join them to.
  return solver.fineLevel && t > 0.0 && t < 1.0 &&
    (distribution.reduce || plan.output.size() == plan.source.size());
}

Status MorphPlanImpl::buildFineLevel(const ProgressCallback& progress)
{
  if (path.fine.ready())
  {
    return Status::success();
  }
  if (!reportFine(progress, 0.0))
  {
    return Status::cancelled();
  }
  // The edges weigh the material's membrane stiffness E h, as the shell's stretching does.
  const Material& m = solver.material;
  const std::size_t P = plan.source.size();
  std::vector<double> stiffness;
  if (!m.youngsModulusScale.empty() || !m.thicknessPerPoint.empty())
  {
    stiffness.assign(P, 1.0);
    for (std::size_t p = 0; p < P; ++p)
    {
      stiffness[p] = (m.youngsModulusScale.empty() ? 1.0 : m.youngsModulusScale[p]) *
        (m.thicknessPerPoint.empty() ? 1.0 : m.thicknessPerPoint[p]);
    }
  }
  if (Status s = path.fine.build(plan.source, target.points, stiffness, plan.geometry.triangles); !s)
  {
    return s;
  }
  return reportFine(progress, 0.5) ? Status::success() : Status::cancelled();
}

// The frame refined at its own t: one solve.
Status MorphPlanImpl::refineExactly(double t, Frame& out, const ProgressCallback& progress)
{
  if (!refines(t))
  {
    return Status::success();
  }
  if (Status s = buildFineLevel(progress); !s)
  {
    return s;
  }
  Points y;
  gatherFrame(out, y);
  const Points before = y;
  path.fine.refine(t, y, placementTurn(t, out));
  addCorrection(out, y, before);
  return Status::success();
}

MorphPlanImpl::CorrectionWeights MorphPlanImpl::correctionWeights(double t) const
{
  const int N = int(path.fineTimes.size()) - 1;
  const auto timeOf = [&](int k) { return path.fineTimes[std::size_t(k)]; };
  CorrectionWeights w;
  while (w.k + 1 < N && timeOf(w.k + 1) <= t)
  {
    ++w.k;
  }
  const double t0 = timeOf(w.k), h = timeOf(w.k + 1) - t0;
  w.s = (t - t0) / h;
  const double s = w.s;
  const auto slope = [&](int i, int& a, int& b, double& inv) {
    a = std::max(i - 1, 0);
    b = std::min(i + 1, N);
    inv = 1.0 / (timeOf(b) - timeOf(a));
  };
  slope(w.k, w.a0, w.a1, w.ia);
  slope(w.k + 1, w.b0, w.b1, w.ib);
  const HermiteWeights hw = hermiteWeights(true, s, h);
  w.h00 = hw.h00;
  w.h01 = hw.h01;
  w.h10 = hw.h10;
  w.h11 = hw.h11;
  return w;
}

Eigen::Vector3d MorphPlanImpl::correctionAt(const CorrectionWeights& w, std::size_t p) const
{
  const auto& C = path.fineCorrection;
  const Eigen::Vector3d m0 = w.ia * (C[std::size_t(w.a1)][p] - C[std::size_t(w.a0)][p]);
  const Eigen::Vector3d m1 = w.ib * (C[std::size_t(w.b1)][p] - C[std::size_t(w.b0)][p]);
  return w.h00 * C[std::size_t(w.k)][p] + w.h01 * C[std::size_t(w.k + 1)][p] + w.h10 * m0 + w.h11 * m1;
}

Status MorphPlanImpl::refineFrame(double t, Frame& out, const ProgressCallback& progress)
{
  if (!refines(t))
  {
    return Status::success();
  }
  const int N = int(path.states.size()) - 1;
  if ((solver.frameIterations > 0 && solver.update != UpdateRule::NaiveIncrement) || N < 1)
  {
    return refineExactly(t, out, progress); // frames iterated at their own t: no interpolation of the states
  }
  // The fine level's correction (refined minus unrefined frame) at every cached state, computed once
  // per path, and between the states its cubic Hermite interpolation with Catmull-Rom tangents: the
  // correction is as smooth in t as the path, and a frame then costs a blend instead of a solve.
  if (path.fineCorrection.empty())
  {
    if (Status s = buildFineLevel(progress); !s)
    {
      return s;
    }
    if (Status s = computeFineCorrections(progress); !s)
    {
      return s;
    }
  }
  const CorrectionWeights w = correctionWeights(t);
  for (std::size_t j = 0; j < plan.output.size(); ++j)
  {
    const Eigen::Vector3d d = correctionAt(w, plan.outputPoint(j));
    for (int c = 0; c < 3; ++c)
    {
      out.positions[3 * j + c] += d[c];
    }
  }
  if (!path.fineSegmentError.empty())
  {
    // The interpolated correction's own error, as the path's: its segment's at the midpoint.
    out.diagnostics.estimatedError += path.fineSegmentError[std::size_t(w.k)] / stats.diagonal;
  }
  if (path.refinedSegmentError.size() == path.segmentError.size() && !path.segmentError.empty())
  {
    // The path's part measured on the frames a user gets rather than on the shell's: the fine level's
    // edges and kinematic turns take out much of the shell path's interpolation error. Here and not in
    // interpolatedFrame's estimate: the first refined frame measures it (computeFineCorrections) after
    // its interpolation, so the shell's part is taken back out.
    const int segments = int(path.segmentError.size());
    const int k = std::min(segments - 1,
      std::max(0, int(std::upper_bound(path.times.begin(), path.times.end(), t) - path.times.begin()) - 1));
    const double ta = path.times[std::size_t(k)], tb = path.times[std::size_t(k) + 1];
    if (t > ta)
    {
      // Piecewise linear through the measured points, zero at the states (refined exactly there: what is
      // left at a state is its convergence and the model's, counted apart).
      const std::array<double, 3>& e = path.refinedSegmentError[std::size_t(k)];
      const double knots[5] = { 0.0, e[0] >= 0.0 ? e[0] : 0.5 * e[1], e[1], e[2] >= 0.0 ? e[2] : 0.5 * e[1],
        0.0 };
      const double u = std::min(4.0, std::max(0.0, 4.0 * (t - ta) / (tb - ta)));
      const int i = std::min(3, int(u));
      const double shaped = knots[i] + (u - i) * (knots[i + 1] - knots[i]);
      out.diagnostics.estimatedError += (shaped - path.segmentError[std::size_t(k)]) / stats.diagonal;
    }
  }
  return Status::success();
}

// Every point's unplaced position in a frame of this process's points: its own, summed over the
// processes when the plan is spread (each point counted once).
void MorphPlanImpl::gatherFrame(const Frame& out, Points& y) const
{
  const std::size_t n = plan.output.size(), P = plan.source.size();
  y.assign(P, Eigen::Vector3d::Zero());
  if (distribution.reduce)
  {
    std::vector<double> all(3 * P, 0.0);
    for (std::size_t j = 0; j < n; ++j)
    {
      if (counts(j))
      {
        std::copy_n(&out.positions[3 * j], 3, &all[3 * plan.outputPoint(j)]);
      }
    }
    reduce(all.data(), all.size(), ReduceOp::Sum);
    for (std::size_t p = 0; p < P; ++p)
    {
      y[p] = Eigen::Vector3d(all[3 * p], all[3 * p + 1], all[3 * p + 2]);
    }
    return;
  }
  for (std::size_t j = 0; j < n; ++j)
  {
    y[plan.outputPoint(j)] =
      Eigen::Vector3d(out.positions[3 * j], out.positions[3 * j + 1], out.positions[3 * j + 2]);
  }
}

// out.positions += after - before at this process's points.
void MorphPlanImpl::addCorrection(Frame& out, const Points& after, const Points& before) const
{
  for (std::size_t j = 0; j < plan.output.size(); ++j)
  {
    const std::size_t p = plan.outputPoint(j);
    const Eigen::Vector3d d = after[p] - before[p];
    for (int c = 0; c < 3; ++c)
    {
      out.positions[3 * j + c] += d[c];
    }
  }
}

// The fine level's correction of the unrefined frame at t (refined minus unrefined, every source point).
Status MorphPlanImpl::exactCorrection(double t, std::vector<Eigen::Vector3d>& correction)
{
  Frame frame;
  if (Status s = interpolatedFrame(t, frame, {}); !s)
  {
    return s;
  }
  Points y;
  gatherFrame(frame, y);
  Points refined = y;
  path.fine.refine(t, refined, placementTurn(t, frame));
  correction.resize(y.size());
  for (std::size_t p = 0; p < y.size(); ++p)
  {
    correction[p] = refined[p] - y[p];
  }
  return Status::success();
}

// The fine level's correction at the cached states and between them (zero at the ends, where the frames are
// exact).
Status MorphPlanImpl::computeFineCorrections(const ProgressCallback& progress)
{
  // The times: the states', with every segment longer than FineCorrectionStep split evenly (the
  // articulated model's two or three steps left the correction at a quarter of the path to the Hermite
  // curve between zero at an end and the state at its middle: horse-01's edge distortion 1.41x the
  // fixed model's against 0.98x with the split). On a path without an estimate (the articulated
  // model's, the fixed model's) FineCorrectionStepWithoutEstimate: a correction interpolated over 0.2
  // lost cat-01 0.05 of its bend against ARAP-c's (1.04 against 0.99 at 0.1 apart; Benchmarks/
  // FIDELITY.md, "The triangle term"), for 1.05x the time. Not on a path with an estimate: its fine part is
  // the interpolation error at the midpoints, and at 0.1 it fell below the bar's distance to its exact
  // arcs at three frames (TestAdaptiveContinuation). Both fixed-step paths alike, so that the articulated
  // model's frames stay those of the fixed model with its nodes, neighbours and steps.
  const double spacing = stepsByNeed() ? FineCorrectionStep : FineCorrectionStepWithoutEstimate;
  const int states = int(path.states.size()) - 1;
  const auto stateTime = [&](
                           int k) { return stepsByNeed() ? path.times[std::size_t(k)] : double(k) / states; };
  path.fineTimes.assign(1, 0.0);
  for (int k = 0; k < states; ++k)
  {
    const double a = stateTime(k), b = stateTime(k + 1);
    const int parts = std::max(1, int(std::ceil((b - a) / spacing - 1e-9)));
    for (int q = 1; q <= parts; ++q)
    {
      path.fineTimes.push_back(q == parts ? b : a + (b - a) * q / parts);
    }
  }
  const int N = int(path.fineTimes.size()) - 1;
  const std::size_t P = plan.source.size();
  std::vector<std::vector<Eigen::Vector3d>> corrections(
    std::size_t(N + 1), std::vector<Eigen::Vector3d>(P, Eigen::Vector3d::Zero()));
  // The states' positions only: no energies (restored however the loop ends).
  struct RestoreEnergies
  {
    bool& flag;
    const bool value;
    ~RestoreEnergies() { flag = value; }
  } restore{ solver.computeEnergies, solver.computeEnergies };
  solver.computeEnergies = false;
  for (int k = 1; k < N; ++k)
  {
    if (Status s = exactCorrection(path.fineTimes[std::size_t(k)], corrections[std::size_t(k)]); !s)
    {
      return s;
    }
    if (!reportFine(progress, 0.5 + 0.25 * k / N))
    {
      return Status::cancelled();
    }
  }
  path.fineCorrection = std::move(corrections);
  if (stepsByNeed())
  {
    // With an estimate to give: the correction refined exactly at each segment's midpoint against its
    // interpolation (where the Hermite error peaks), so that EstimatedError covers the fine level too.
    // (Kept only when complete: a cancel leaves no corrections, and the next frame computes them.)
    std::vector<double> segmentError(std::size_t(N), 0.0);
    for (int k = 0; k < N; ++k)
    {
      if (!reportFine(progress, 0.75 + 0.25 * k / N))
      {
        path.fineCorrection.clear();
        return Status::cancelled();
      }
      const double tm = 0.5 * (path.fineTimes[std::size_t(k)] + path.fineTimes[std::size_t(k) + 1]);
      std::vector<Eigen::Vector3d> exact;
      if (Status s = exactCorrection(tm, exact); !s)
      {
        path.fineCorrection.clear();
        return s;
      }
      const CorrectionWeights w = correctionWeights(tm);
      double worst = 0.0;
      for (std::size_t p = 0; p < P; ++p)
      {
        worst = std::max(worst, (exact[p] - correctionAt(w, p)).norm());
      }
      segmentError[std::size_t(k)] = worst;
    }
    path.fineSegmentError = std::move(segmentError);
    if (Status s = measureRefinedSegments(progress); !s)
    {
      path.fineCorrection.clear();
      return s;
    }
  }
  return Status::success();
}

// Per continuation segment, the frame a user gets at the midpoint (the interpolated path plus the
// interpolated correction) against the converged midpoint (path.midStates) refined exactly, and on a long
// segment at its quarter points as well, after the rigid motion that best fits the one onto the other (the
// placement follows the refinement).
Status MorphPlanImpl::measureRefinedSegments(const ProgressCallback& progress)
{
  path.refinedSegmentError.clear();
  const std::size_t segments = path.segmentError.size();
  if (path.midStates.size() != segments || path.times.size() != segments + 1)
  {
    return Status::success(); // no midpoints kept: the shell's segment errors stand
  }
  std::vector<std::array<double, 3>> errors(segments, { -1.0, 0.0, -1.0 });
  for (std::size_t k = 0; k < segments; ++k)
  {
    if (!reportFine(progress, 1.0))
    {
      return Status::cancelled();
    }
    const double ta = path.times[k], h = path.times[k + 1] - ta;
    // A segment longer than the corrections' spacing also at its quarter points (a Gauss-Newton update
    // from the interpolation there): the refined frames' error need not peak at the midpoint (the bar at
    // 1e-2 takes one segment, and its frame at t = 0.75 was 1.2e-4 off where the midpoint said 1.0e-4).
    for (const double s : { 0.5, 0.25, 0.75 })
    {
      if (s != 0.5 && h <= FineCorrectionStep)
      {
        continue;
      }
      const double tq = ta + s * h;
      std::vector<Eigen::Vector3d> x = path.midStates[k];
      if (s != 0.5)
      {
        const StepState &A = path.states[k], &B = path.states[k + 1];
        if (A.x.size() != x.size() || B.x.size() != x.size() || A.v.size() != x.size() ||
          B.v.size() != x.size())
        {
          continue;
        }
        interpolateNodes(A, B, hermiteWeights(true, s, h), x);
        double update = 0.0;
        if (Status st = gaussNewtonStep(x, tq, ta, false, nullptr, nullptr, &update); !st)
        {
          if (st.code == Status::Code::Cancelled)
          {
            return st;
          }
          continue; // no converged frame there: the quarter takes half the midpoint's, as a short segment's
        }
      }
      Frame shown, converged;
      if (Status st = interpolatedFrame(tq, shown, {}); !st)
      {
        return st;
      }
      Points a, b;
      gatherFrame(shown, a);
      const CorrectionWeights w = correctionWeights(tq);
      for (std::size_t p = 0; p < a.size(); ++p)
      {
        a[p] += correctionAt(w, p);
      }
      evaluateFrame(x, tq, converged);
      gatherFrame(converged, b);
      path.fine.refine(tq, b, placementTurn(tq, converged));
      const RigidMotion fit = kabsch(a, b);
      double worst = 0.0;
      for (std::size_t p = 0; p < a.size(); ++p)
      {
        worst = std::max(worst, (fit.apply(a[p]) - b[p]).norm());
      }
      errors[k][s == 0.25 ? 0 : s == 0.5 ? 1 : 2] = worst;
    }
  }
  path.refinedSegmentError = std::move(errors);
  return Status::success();
}

// Displacement, area-weighted totals and the finiteness check of a frame.
Status MorphPlanImpl::finishFrame(Frame& out) const
{
  const std::size_t n = plan.output.size();
  out.displacement.resize(3 * n);
  for (std::size_t j = 0; j < n; ++j)
  {
    const Eigen::Vector3d& p = plan.source[plan.outputPoint(j)];
    for (int c = 0; c < 3; ++c)
    {
      out.displacement[3 * j + c] = out.positions[3 * j + c] - p[c];
    }
  }
  // Totals over every point (each counted by one process), and whether every process's frame is finite.
  double sums[5] = { 0.0, 0.0, 0.0, 0.0, 0.0 }; // stretching, bending, residual, area, not finite
  for (std::size_t j = 0; j < out.stretchingEnergy.size(); ++j)
  {
    const double w = plan.outputWeight[j];
    sums[0] += w * out.stretchingEnergy[j];
    sums[1] += w * out.bendingEnergy[j];
    sums[2] += w * out.residualEnergy[j];
    sums[3] += w;
  }
  const auto finite = [](const std::vector<double>& v) {
    return std::all_of(v.begin(), v.end(), [](double d) { return std::isfinite(d); });
  };
  sums[4] = !finite(out.positions) || !finite(out.normals) || !finite(out.stretchingEnergy) ||
      !finite(out.bendingEnergy) || !std::isfinite(sums[2])
    ? 1.0
    : 0.0;
  reduce(sums, 5, ReduceOp::Sum);
  out.totalStretchingEnergy = sums[0];
  out.totalBendingEnergy = sums[1];
  out.totalResidualEnergy = sums[2];
  out.diagnostics.residualNorm = sums[3] > 0 ? std::sqrt(out.totalResidualEnergy / sums[3]) : 0.0;
  if (sums[4] > 0.0)
  {
    out = Frame();
    return Status::numerical("the frame is not finite (the solve broke down): raise IncrementalSteps or "
                             "Thickness, or check the correspondence");
  }
  return Status::success();
}

} // namespace pointmorph
