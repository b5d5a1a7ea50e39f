// The spectral start's pieces (Core/Spectral.h) against known answers: the Laplace-Beltrami spectrum of
// a sphere sampled as a point cloud (l (l + 1) / r^2, multiplicity 2 l + 1), and ZoomOut recovering the
// map of a shape onto a rotated, independently resampled copy of itself from a poor start.
#include "Shapes.h"
#include "Geometry/Spectral.h"

#include <Eigen/Geometry>
#include <gtest/gtest.h>

#include <cmath>
#include <cstdio>
#include <random>

using namespace pointmorph;

namespace
{
Points toPoints(const shapes::Points& flat)
{
  Points p(flat.size() / 3);
  for (std::size_t i = 0; i < p.size(); ++i)
  {
    p[i] = Eigen::Vector3d(flat[3 * i], flat[3 * i + 1], flat[3 * i + 2]);
  }
  return p;
}

// n points drawn uniformly on a sphere of radius r (not a grid: as irregular as a scan).
Points randomSphere(std::size_t n, double r, unsigned seed)
{
  std::mt19937 rng(seed);
  std::normal_distribution<double> g;
  Points p(n);
  for (auto& x : p)
  {
    x = r * Eigen::Vector3d(g(rng), g(rng), g(rng)).normalized();
  }
  return p;
}

// The unit sphere's points to an ellipsoid (1, 1.3, 1.7) with two bumps of different size at generic
// places: no symmetry left, so the map of the shape onto itself is unique.
shapes::Points lumpyEllipsoid(const shapes::Points& sphere)
{
  shapes::Points out(sphere.size());
  const Eigen::Vector3d c1 = Eigen::Vector3d(0.6, 0.5, 0.62).normalized(),
                        c2 = Eigen::Vector3d(-0.3, 0.8, -0.5).normalized();
  for (std::size_t i = 0; i < sphere.size(); i += 3)
  {
    const Eigen::Vector3d p = Eigen::Vector3d(&sphere[i]).normalized();
    const double r =
      1.0 + 0.4 * std::exp(-(p - c1).squaredNorm() / 0.2) + 0.25 * std::exp(-(p - c2).squaredNorm() / 0.1);
    const Eigen::Vector3d x = r * p.cwiseProduct(Eigen::Vector3d(1.0, 1.3, 1.7));
    out[i] = x.x();
    out[i + 1] = x.y();
    out[i + 2] = x.z();
  }
  return out;
}
} // namespace

TEST(Spectral, SphereSpectrumWithMultiplicities)
{
  const double r = 2.0;
  const Points p = randomSphere(4000, r, 7);
  Points normals(p.size());
  for (std::size_t i = 0; i < p.size(); ++i)
  {
    normals[i] = p[i] / r;
  }
  for (int withNormals = 1; withNormals >= 0; --withNormals)
  {
    LaplaceBeltrami lb;
    ASSERT_TRUE(pointCloudLaplacian(p, withNormals ? normals : Points(), 16, lb));
    EXPECT_EQ(lb.openCells, 0u);
    // The cells tile the sphere: their areas add up to 4 pi r^2.
    EXPECT_NEAR(lb.mass.sum() / (4.0 * M_PI * r * r), 1.0, 0.01);
    Eigen::VectorXd values;
    Eigen::MatrixXd phi;
    ASSERT_TRUE(laplaceEigenbasis(lb, 25, values, phi));
    // M-orthonormal.
    const Eigen::MatrixXd gram = phi.transpose() * lb.mass.asDiagonal() * phi;
    EXPECT_LT((gram - Eigen::MatrixXd::Identity(25, 25)).cwiseAbs().maxCoeff(), 1e-8);
    EXPECT_LT(std::abs(values[0]), 1e-8);
    int k = 1;
    double worst = 0.0;
    for (int l = 1; l <= 4; ++l)
    {
      const double exact = l * (l + 1) / (r * r);
      for (int m = 0; m < 2 * l + 1; ++m, ++k)
      {
        worst = std::max(worst, std::abs(values[k] / exact - 1.0));
      }
    }
    std::printf(
      "sphere r = %g, 4000 random points, %s normals: eigenvalues 1..24 within %.3g of l(l+1)/r^2\n", r,
      withNormals ? "given" : "PCA", worst);
    // Each band apart from the next: l = 4's 9 values are nowhere near l = 5's 30 / r^2.
    EXPECT_LT(worst, 0.03);
  }
}

TEST(Spectral, ZoomOutRecoversRotatedResampledCopy)
{
  // An asymmetric closed surface (the bumpy ellipsoid), its vertices against an independent resampling
  // of it turned by a random rotation.
  shapes::Mesh mesh = shapes::cubeSphere(30);
  mesh.points = lumpyEllipsoid(mesh.points);
  const shapes::Resampling sampled = shapes::resampleSurface(mesh, 7000, 3);
  const Points source = toPoints(mesh.points);
  const Points target = toPoints(shapes::rotateAndMove(sampled.points, 4, Eigen::Vector3d(1, 2, 3)));
  const Points targetNormals = toPoints(shapes::rotateAndMove(sampled.normals, 4, Eigen::Vector3d::Zero()));
  const Points truth = toPoints(shapes::rotateAndMove(mesh.points, 4, Eigen::Vector3d(1, 2, 3)));
  const double diag = shapes::diagonal(shapes::rotateAndMove(mesh.points, 4, Eigen::Vector3d(1, 2, 3)));
  LaplaceBeltrami lbS, lbT;
  ASSERT_TRUE(pointCloudLaplacian(source, toPoints(shapes::vertexNormals(mesh)), 16, lbS));
  ASSERT_TRUE(pointCloudLaplacian(target, targetNormals, 16, lbT));
  const int K = 40;
  Eigen::VectorXd vS, vT;
  Eigen::MatrixXd phiS, phiT;
  ASSERT_TRUE(laplaceEigenbasis(lbS, K, vS, phiS));
  ASSERT_TRUE(laplaceEigenbasis(lbT, K, vT, phiT));
  // The same surface: the same spectrum (resampling and rotation change neither).
  EXPECT_LT(((vS - vT).cwiseAbs().tail(K - 1).array() / vT.tail(K - 1).array()).maxCoeff(), 0.03);

  // A poor start: the true rotation spoilt by 20 degrees about a tilted axis, closest points from there.
  const Eigen::Matrix3d R =
    shapes::bestRotation(mesh.points, shapes::rotateAndMove(mesh.points, 4, Eigen::Vector3d::Zero()));
  const Eigen::Matrix3d spoil =
    Eigen::AngleAxisd(20.0 * M_PI / 180.0, Eigen::Vector3d(1, 1, 0).normalized()).matrix();
  const std::vector<std::size_t> samples = farthestPointSamples(source, 1500);
  const std::vector<std::size_t> targetSamples = farthestPointSamples(target, 2500);
  Eigen::MatrixXd A(Eigen::Index(samples.size()), K), B(Eigen::Index(targetSamples.size()), K);
  for (std::size_t i = 0; i < samples.size(); ++i)
  {
    A.row(Eigen::Index(i)) = phiS.row(Eigen::Index(samples[i]));
  }
  for (std::size_t j = 0; j < targetSamples.size(); ++j)
  {
    B.row(Eigen::Index(j)) = phiT.row(Eigen::Index(targetSamples[j]));
  }
  const Eigen::Vector3d cS = Eigen::Vector3d::Zero(), shift(1, 2, 3);
  std::vector<std::size_t> map(samples.size());
  auto error = [&]() {
    double sum = 0.0;
    for (std::size_t i = 0; i < samples.size(); ++i)
    {
      sum += (target[targetSamples[map[i]]] - truth[samples[i]]).norm();
    }
    return sum / double(samples.size()) / diag;
  };
  for (std::size_t i = 0; i < samples.size(); ++i)
  {
    const Eigen::Vector3d x = spoil * (R * source[samples[i]]) + shift;
    std::size_t best = 0;
    for (std::size_t j = 0; j < targetSamples.size(); ++j)
    {
      best = (target[targetSamples[j]] - x).squaredNorm() < (target[targetSamples[best]] - x).squaredNorm()
        ? j
        : best;
    }
    map[i] = best;
  }
  const double before = error();
  ZoomOutOptions zo;
  zo.startSize = 4; // the spoilt start is a smooth (low-frequency) error
  zo.endSize = K;
  Eigen::MatrixXd C;
  ASSERT_TRUE(zoomOut(A, B, zo, map, &C));
  const double after = error();
  // Near-isometric bases: the functional map is near-orthogonal.
  const double orth = (C.transpose() * C - Eigen::MatrixXd::Identity(K, K)).norm() / std::sqrt(double(K));
  std::printf(
    "ZoomOut on a turned resampled copy: mean error %.4g -> %.4g of the diagonal, |C^T C - I| %.3g\n", before,
    after, orth);
  // Measured 0.075 -> 0.016 (K = 40 bands resolve about that much on 2500 target samples).
  EXPECT_GT(before, 0.07);
  EXPECT_LT(after, 0.02);
  EXPECT_LT(orth, 0.2);
}

TEST(Spectral, BadInputAndAbort)
{
  const Points p = randomSphere(200, 1.0, 1);
  LaplaceBeltrami lb;
  EXPECT_FALSE(pointCloudLaplacian(Points(p.begin(), p.begin() + 10), {}, 16, lb));
  EXPECT_FALSE(pointCloudLaplacian(p, Points(3), 16, lb));
  ASSERT_TRUE(pointCloudLaplacian(p, {}, 16, lb));
  Eigen::VectorXd v;
  Eigen::MatrixXd phi;
  EXPECT_FALSE(laplaceEigenbasis(lb, 199, v, phi));
  const Status cancelled = laplaceEigenbasis(lb, 20, v, phi, [](double, const char*) { return false; });
  EXPECT_EQ(cancelled.code, Status::Code::Cancelled);
  std::vector<std::size_t> map(10, 500); // names a row that does not exist
  EXPECT_FALSE(
    zoomOut(Eigen::MatrixXd::Random(10, 8), Eigen::MatrixXd::Random(20, 8), ZoomOutOptions{ 2, 8, 2 }, map));
}
