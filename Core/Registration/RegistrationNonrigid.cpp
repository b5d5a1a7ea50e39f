// PointMorph Core, registration stage 2: non-rigid ICP regularised by the morph's thin-shell energy.
//
// The unknowns are the simulation-node positions of a plan built on the rigidly placed source (the
// shell's rest shape); each quadrature surfel is evaluated through its MLS shape functions, X_q =
// sum_a phi_a x_a plus its detail offset. The energy is
//   E(x) = s E_shell(x) + sum_q w_q [ (n_q . r_q)^2 + mu |r_q|^2 ] + symmetric + landmarks,
// r_q = X_q - y_q with y_q the target point nearest X_q and n_q its normal (point-to-plane with a small
// point-to-point part); the symmetric term lets each target point pull the output point nearest it
// (point-to-point), so that no target region stays uncovered: it has no distance limit, since an
// uncovered region is by definition far from the output (cat-reference -> cat-01: a 3 x median limit
// left 44% of the target covered and a 7.3% error; no limit with weight 2: 97% and 3.9%); landmarks pull
// their surfel onto their target point. Matches farther than a multiple of the median distance, or whose
// normals differ by more than an angle, are dropped. The shell's weight s is annealed from stiff to soft
// (Amberg, Romdhani, Vetter 2007, "Optimal step nonrigid ICP"): a stiff shell first moves the source as a
// whole, a soft one last fits the details. A guided pass (the second for poses of one shape) ends with
// settling stages at the last stiffness without its guides: its error still falls in the last stage. Each
// iteration is one Gauss-Newton step: the shell's K(x) and f(x) from the morph's own assembly (Assembly.cpp,
// ShellEnergyKernel), the data term's blocks added into the same CHOLMOD pattern (every term couples only the
// nodes of one quadrature surfel), one factorisation. The data term fixes the rigid modes, so no rigid
// projection is needed.
#include "Shell/ShellModel.h"
#include "Registration/RegistrationImpl.h"

#include <Eigen/Dense>

#include <algorithm>
#include <cmath>
#include <string>

namespace pointmorph
{

namespace
{
// Simulation nodes of the regulariser by default: the knee measured on human_man -> human_woman (see
// docs/Correspondence.md).
constexpr std::size_t DefaultRegistrationNodes = 1024;
// A match is always kept within this fraction of the target diagonal, whatever the median says.
constexpr double MinimumRejectDistance = 0.01;
} // namespace

Status nonrigidRegistration(const Points& placed, const Points& placedNormals, const TargetSurface& target,
  const std::vector<LandmarkPair>& landmarks, const std::vector<Guide>& guides,
  const RegistrationOptions& options, Points& out, Points& outNormals, std::size_t& nodes,
  int& factorizations, const ProgressCallback& progress, const PassKind& kind)
{
  const std::size_t n = placed.size();
  const double buildShare = 0.15;
  auto buildProgress = [&](double f, const char*) {
    return report(progress, buildShare * f, "shell regulariser");
  };
  ShellModel impl; // the shell of the placed source, the rest shape of the regulariser
  impl.plan.geometry.singlePrecisionSurfels = false; // a registration's plan is small; keep it exact
  impl.plan.geometry.numberOfNodes =
    options.numberOfNodes > 0 ? std::min(options.numberOfNodes, n) : std::min(n, DefaultRegistrationNodes);
  impl.plan.source = placed;
  if (Status s = checkGeometryOptions(impl.plan.geometry, n); !s)
  {
    return s;
  }
  if (Status s = checkSpansSurface(placed, "source"); !s)
  {
    return s;
  }
  impl.measureSource();
  if (Status s = impl.buildByShape(impl.plan.geometry.neighborhoodSize, buildProgress); !s)
  {
    return s;
  }
  nodes = impl.plan.nodes0.size();
  const double diag = impl.stats.diagonal;
  impl.solver.material.direct = true;
  impl.solver.material.alpha = 1.0;
  impl.solver.material.beta = std::pow(options.thickness * diag, 2) / 12.0;
  impl.prepareMaterial();
  const std::vector<double> alpha0 = impl.material.alpha, beta0 = impl.material.beta;
  impl.target.gT.resize(n);
  impl.target.bT.resize(n);
  for (std::size_t q = 0; q < n; ++q)
  {
    impl.target.gT[q] = impl.plan.surfels[q].g0; // rest = the placed source: t = 0 measures from it
    impl.target.bT[q] = impl.plan.surfels[q].b0;
  }
  impl.target.diagonal = diag;

  // Orientation of each chart's normal against the given normals (0: unknown, the test is unsigned).
  std::vector<double> sign(n, 0.0);
  if (!placedNormals.empty())
  {
    for (std::size_t q = 0; q < n; ++q)
    {
      sign[q] = impl.plan.surfels[q].normal0.dot(placedNormals[q]) < 0.0 ? -1.0 : 1.0;
    }
  }
  const double cosLimit = std::cos(options.rejectAngle * 3.14159265358979323846 / 180.0);
  const std::vector<std::size_t>& quad = impl.plan.quadrature;
  const std::size_t nq = quad.size();
  double totalArea = 0.0;
  for (double w : impl.plan.quadratureWeight)
  {
    totalArea += w;
  }

  // Landmarks act on the quadrature surfel nearest their source point.
  Points quadRest(nq);
  for (std::size_t j = 0; j < nq; ++j)
  {
    quadRest[j] = placed[quad[j]];
  }
  std::vector<std::size_t> landmarkQuad(landmarks.size()), guideQuad(guides.size());
  {
    const PointIndex index(quadRest);
    std::vector<std::size_t> idx;
    std::vector<double> d2;
    for (std::size_t k = 0; k < landmarks.size(); ++k)
    {
      index.nearest(placed[landmarks[k].source], 1, idx, d2);
      landmarkQuad[k] = idx[0];
    }
    for (std::size_t k = 0; k < guides.size(); ++k)
    {
      index.nearest(placed[guides[k].source], 1, idx, d2);
      guideQuad[k] = idx[0];
    }
  }
  // Target samples for the symmetric term: about two per quadrature surfel, each standing for its share
  // of the area.
  std::vector<std::size_t> targetSamples;
  const std::size_t m = target.points.size(), wanted = std::min(m, 2 * nq);
  for (std::size_t i = 0; i < wanted; ++i)
  {
    targetSamples.push_back(i * m / wanted);
  }
  const double sampleArea = totalArea / double(targetSamples.size());

  std::vector<Eigen::Vector3d> x = impl.plan.nodes0;
  Points pos(nq), nrm(nq);
  std::vector<std::size_t> match(nq);
  std::vector<double> dist(nq);
  const int stages = std::max(1, options.stiffnessStages);
  // With guides, settling stages at the last stiffness follow, the guides let go (see Registration.h).
  const int settle = guides.empty() ? 0 : options.settleStages;
  const int total = (stages + settle) * options.iterationsPerStage;
  Eigen::VectorXd f, dx;
  std::shared_ptr<const Factorization> factor;
  factorizations = 0;
  for (int step = 0; step < stages + settle; ++step)
  {
    const int stage = std::min(step, stages - 1);
    const double s = stages == 1 ? options.stiffnessEnd
                                 : options.stiffnessStart *
        std::pow(options.stiffnessEnd / options.stiffnessStart, double(stage) / double(stages - 1));
    if (kind.restFollows)
    {
      for (std::size_t q = 0; q < n; ++q)
      {
        SurfaceGeometry geo;
        if (impl.plan.surfels[q].valid && impl.plan.geometryAt(q, x, geo))
        {
          impl.target.gT[q] = geo.g;
          impl.target.bT[q] = geo.b;
        }
      }
    }
    for (std::size_t q = 0; q < alpha0.size(); ++q) // one value for a uniform material
    {
      impl.material.alpha[q] = s * diag * diag * alpha0[q];
      impl.material.beta[q] = s * diag * diag * beta0[q];
    }
    const double sampleWeight = sampleArea *
      (stages == 1 ? options.symmetricWeightEnd
                   : options.symmetricWeight *
            std::pow(options.symmetricWeightEnd / std::max(options.symmetricWeight, 1e-300),
              double(stage) / double(stages - 1)));
    const double guideWeight = guides.empty() || step >= stages ? 0.0
                                                                : totalArea / double(guides.size()) *
        (stages == 1 ? options.guideWeightEnd
                     : options.guideWeight *
              std::pow(options.guideWeightEnd / std::max(options.guideWeight, 1e-300),
                double(stage) / double(stages - 1)));
    for (int it = 0; it < options.iterationsPerStage; ++it)
    {
      const int done = step * options.iterationsPerStage + it;
      if (!report(
            progress, buildShare + (1 - buildShare) * double(done) / double(total), "non-rigid registration"))
      {
        return Status::cancelled();
      }
      for (std::size_t j = 0; j < nq; ++j)
      {
        const std::size_t q = quad[j];
        SurfaceGeometry geo;
        impl.plan.geometryAt(q, x, geo);
        pos[j] = geo.position + detailFrame(geo) * impl.plan.surfels[q].detail0;
        nrm[j] = geo.normal;
        double d2;
        match[j] = target.nearest(pos[j], d2);
        dist[j] = std::sqrt(d2);
      }
      std::vector<double> sorted = dist;
      std::nth_element(sorted.begin(), sorted.begin() + std::ptrdiff_t(nq / 2), sorted.end());
      const double limit =
        std::max(options.rejectDistance * sorted[nq / 2], MinimumRejectDistance * target.diagonal);

      if (Status st = impl.assemble(x, kind.restFollows ? 1.0 : 0.0, 0.0, false, true, f); !st)
      {
        return st;
      }
      // Adds w H (and the load -w H r) for a term on quadrature surfel j.
      auto addTerm = [&](std::size_t j, const Eigen::Matrix3d& H, const Eigen::Vector3d& r) {
        const std::size_t q = quad[j];
        const double* c = impl.plan.coeffs(q);
        const std::uint32_t* nd = impl.plan.nodesOf(q);
        const std::uint32_t* offsets = impl.plan.blockOffsets.data() + impl.plan.blockOffsetStart[j];
        const Eigen::Vector3d Hr = H * r;
        for (std::size_t b = 0; b < impl.plan.K; ++b)
        {
          const double pb = c[6 * b];
          f.segment<3>(Eigen::Index(3 * nd[b])) -= pb * Hr;
          const std::uint32_t* pairOffsets = offsets + b * (b + 1) / 2;
          for (std::size_t a = 0; a <= b; ++a)
          {
            impl.plan.system.addBlockAt(pairOffsets[a], nd[a], nd[b], (c[6 * a] * pb) * H);
          }
        }
      };
      const Eigen::Matrix3d I3 = Eigen::Matrix3d::Identity();
      // Signed when both sides' normals are oriented, unsigned otherwise.
      auto normalsAgree = [&](std::size_t j, const Eigen::Vector3d& nt) {
        const double sq = sign[quad[j]];
        const bool signedTest = sq != 0.0 && target.oriented;
        const double cosine = nrm[j].dot(nt) * (signedTest ? sq : 1.0);
        return (signedTest ? cosine : std::abs(cosine)) >= cosLimit;
      };
      for (std::size_t j = 0; j < nq; ++j)
      {
        const std::size_t q = quad[j];
        if (dist[j] > limit || !impl.plan.surfels[q].valid)
        {
          continue;
        }
        const Eigen::Vector3d& nt = target.normals[match[j]];
        if (!normalsAgree(j, nt))
        {
          continue;
        }
        const Eigen::Matrix3d H =
          impl.plan.quadratureWeight[j] * (nt * nt.transpose() + options.pointToPoint * I3);
        addTerm(j, H, pos[j] - target.points[match[j]]);
      }
      if (options.symmetricWeight > 0.0)
      {
        const PointIndex outputIndex(pos);
        std::vector<std::size_t> idx, nearestOutput(targetSamples.size());
        std::vector<double> d2, back(targetSamples.size());
        for (std::size_t k = 0; k < targetSamples.size(); ++k)
        {
          outputIndex.nearest(target.points[targetSamples[k]], 1, idx, d2);
          nearestOutput[k] = idx[0];
          back[k] = d2[0];
        }
        double farther = 0.0; // squared: the samples nearer than this do not pull (PassKind::farPull)
        if (kind.farPull > 0.0 && !back.empty())
        {
          std::vector<double> sortedBack = back;
          const auto middle = sortedBack.begin() + std::ptrdiff_t(sortedBack.size() / 2);
          std::nth_element(sortedBack.begin(), middle, sortedBack.end());
          farther = kind.farPull * kind.farPull * *middle;
        }
        for (std::size_t k = 0; k < targetSamples.size(); ++k)
        {
          // No normal test here: it rejected the pulls that bring a turned limb over (cat-01: 3.9% ->
          // 7.4% mean error with it).
          if (back[k] >= farther)
          {
            const std::size_t j = nearestOutput[k];
            addTerm(j, sampleWeight * I3, pos[j] - target.points[targetSamples[k]]);
          }
        }
      }
      for (std::size_t k = 0; guideWeight > 0.0 && k < guides.size(); ++k)
      {
        const std::size_t j = guideQuad[k];
        addTerm(j, guideWeight * I3, pos[j] - guides[k].place);
      }
      // A landmark's misfit is its own point's (pulling the quadrature surfel nearest it instead left
      // three of cat-01's six landmark points 1.2-1.5% of the diagonal from their true places); its
      // Jacobian is that surfel's, whose nodes are in the pattern (the serial plan: surfel q is point q).
      for (std::size_t k = 0; k < landmarks.size(); ++k)
      {
        const std::size_t q = landmarks[k].source;
        SurfaceGeometry geo;
        impl.plan.geometryAt(q, x, geo);
        const Eigen::Vector3d p = geo.position + detailFrame(geo) * impl.plan.surfels[q].detail0;
        addTerm(
          landmarkQuad[k], options.landmarkWeight * totalArea * I3, p - target.points[landmarks[k].target]);
      }
      if (Status st = impl.plan.system.factorize(factor); !st)
      {
        return st;
      }
      ++factorizations;
      if (Status st = impl.plan.system.solve(*factor, f, dx); !st)
      {
        return st;
      }
      if (!dx.allFinite())
      {
        return Status::numerical("the non-rigid registration's update is not finite: raise the stiffness "
                                 "or give landmarks");
      }
      for (std::size_t I = 0; I < x.size(); ++I)
      {
        x[I] += dx.segment<3>(Eigen::Index(3 * I));
      }
    }
  }

  // Every surfel through the shape functions, then onto the target's tangent plane at its nearest point.
  out.resize(n);
  outNormals.assign(n, Eigen::Vector3d::Zero());
  for (std::size_t q = 0; q < n; ++q)
  {
    SurfaceGeometry geo;
    impl.plan.geometryAt(q, x, geo);
    outNormals[q] = sign[q] * geo.normal; // zero where the orientation is unknown
    const Eigen::Vector3d p = geo.position + detailFrame(geo) * impl.plan.surfels[q].detail0;
    double d2;
    const std::size_t k = target.nearest(p, d2);
    const Eigen::Vector3d& nt = target.normals[k];
    out[q] = p - nt * nt.dot(p - target.points[k]);
  }
  return report(progress, 1.0, "non-rigid registration") ? Status::success() : Status::cancelled();
}

} // namespace pointmorph
