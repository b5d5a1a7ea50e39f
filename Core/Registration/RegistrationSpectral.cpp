// PointMorph Core, registration stage 1b: the spectral start (Spectral.h). The Laplace-Beltrami
// eigenfunctions of the rigidly placed source and of the target, a ZoomOut functional map between them
// initialised from the rigid start's closest-point map, and the pointwise map it ends with, as pairs
// (source point, target point) that guide the non-rigid stage where closest points would lead it astray
// (a limb onto its neighbour).
#include "Registration/RegistrationImpl.h"
#include "Geometry/Spectral.h"

#include <algorithm>
#include <string>

namespace pointmorph
{

Status spectralStart(const Points& placed, const Points& placedNormals, const Points& initial,
  const TargetSurface& target, const RegistrationOptions& options, std::vector<Guide>& guides,
  std::vector<std::pair<std::size_t, std::size_t>>& pairs, const ProgressCallback& progress)
{
  guides.clear();
  pairs.clear();
  const int K = options.spectralSize;
  auto share = [&](double lo, double hi) { return progressShare(progress, lo, hi); };
  LaplaceBeltrami lbS, lbT;
  if (Status s = pointCloudLaplacian(placed, placedNormals, LaplacianNeighbours, lbS); !s)
  {
    return s;
  }
  if (Status s = pointCloudLaplacian(target.points, target.normals, LaplacianNeighbours, lbT); !s)
  {
    return s;
  }
  if (!report(progress, 0.05, "eigenfunctions"))
  {
    return Status::cancelled();
  }
  Eigen::VectorXd valuesS, valuesT;
  Eigen::MatrixXd phiS, phiT;
  if (Status s = laplaceEigenbasis(lbS, K, valuesS, phiS, share(0.05, 0.4)); !s)
  {
    return s;
  }
  if (Status s = laplaceEigenbasis(lbT, K, valuesT, phiT, share(0.4, 0.75)); !s)
  {
    return s;
  }
  // ZoomOut on samples of both sides (the map between all points costs n m K per band).
  const std::vector<std::size_t> sourceSamples = farthestPointSamples(placed, options.spectralSamples);
  const std::vector<std::size_t> targetSamples =
    farthestPointSamples(target.points, std::size_t(1.5 * double(options.spectralSamples)));
  Eigen::MatrixXd A(Eigen::Index(sourceSamples.size()), K), B(Eigen::Index(targetSamples.size()), K);
  for (std::size_t i = 0; i < sourceSamples.size(); ++i)
  {
    A.row(Eigen::Index(i)) = phiS.row(Eigen::Index(sourceSamples[i]));
  }
  Points targetSamplePoints(targetSamples.size());
  for (std::size_t j = 0; j < targetSamples.size(); ++j)
  {
    B.row(Eigen::Index(j)) = phiT.row(Eigen::Index(targetSamples[j]));
    targetSamplePoints[j] = target.points[targetSamples[j]];
  }
  // The initial map: each source sample to the target sample nearest its rigidly placed position.
  std::vector<std::size_t> map(sourceSamples.size());
  {
    const PointIndex index(targetSamplePoints);
    std::vector<std::size_t> idx;
    std::vector<double> d2;
    for (std::size_t i = 0; i < sourceSamples.size(); ++i)
    {
      index.nearest(initial[sourceSamples[i]], 1, idx, d2);
      map[i] = idx[0];
    }
  }
  ZoomOutOptions zo;
  zo.startSize = std::min(options.spectralStartSize, K);
  zo.endSize = K;
  zo.step = options.spectralStep;
  if (Status s = zoomOut(A, B, zo, map, nullptr, share(0.75, 1.0)); !s)
  {
    return s;
  }
  for (std::size_t i = 0; i < sourceSamples.size(); ++i)
  {
    guides.push_back({ sourceSamples[i], target.points[targetSamples[map[i]]] });
    pairs.emplace_back(sourceSamples[i], targetSamples[map[i]]);
  }
  return report(progress, 1.0, "ZoomOut") ? Status::success() : Status::cancelled();
}

} // namespace pointmorph
