#include "Geometry/NodeSampling.h"

#include <Eigen/Eigenvalues>
#include <Eigen/SVD>

#include <algorithm>
#include <cmath>
#include <numeric>
#include <queue>
#include <utility>

namespace pointmorph
{

namespace
{
struct Cluster
{
  std::vector<std::size_t> members;
  double priority = 0.0;
};

Eigen::Vector3d centroidOf(const std::vector<Eigen::Vector3d>& pts, const std::vector<std::size_t>& m)
{
  Eigen::Vector3d c = Eigen::Vector3d::Zero();
  for (std::size_t i : m)
  {
    c += pts[i];
  }
  return c / double(m.size());
}

/// Pauly's split: the plane through the centroid normal to the largest covariance eigenvector.
void split(const std::vector<Eigen::Vector3d>& points, const std::vector<std::size_t>& members,
  std::vector<std::size_t>& left, std::vector<std::size_t>& right)
{
  const Eigen::Vector3d c = centroidOf(points, members);
  Eigen::Matrix3d cov = Eigen::Matrix3d::Zero();
  for (std::size_t i : members)
  {
    cov += (points[i] - c) * (points[i] - c).transpose();
  }
  Eigen::SelfAdjointEigenSolver<Eigen::Matrix3d> eig(cov);
  const Eigen::Vector3d axis = eig.eigenvectors().col(2);
  for (std::size_t i : members)
  {
    ((points[i] - c).dot(axis) < 0.0 ? left : right).push_back(i);
  }
  if (left.empty() || right.empty())
  {
    // Coincident points: split by index so that the count is still reached.
    left.assign(members.begin(), members.begin() + std::ptrdiff_t(members.size() / 2));
    right.assign(members.begin() + std::ptrdiff_t(members.size() / 2), members.end());
  }
}

/// Split the cluster of largest priority (ties: the one made first) until `count` clusters, or until
/// the largest priority is at most stopBelow once minCount clusters exist; a single point is never split.
template <class PriorityOf>
std::vector<Cluster> splitByPriority(const std::vector<Eigen::Vector3d>& points, std::size_t count,
  std::size_t minCount, double stopBelow, const PriorityOf& priorityOf, std::vector<Cluster> clusters = {})
{
  if (clusters.empty())
  {
    std::vector<std::size_t> all(points.size());
    std::iota(all.begin(), all.end(), std::size_t(0));
    clusters.push_back({ std::move(all), 0.0 });
  }
  auto cmp = [&](std::size_t a, std::size_t b) {
    const double pa = clusters[a].priority, pb = clusters[b].priority;
    return pa != pb ? pa < pb : a > b;
  };
  std::priority_queue<std::size_t, std::vector<std::size_t>, decltype(cmp)> heap(cmp);
  for (std::size_t id = 0; id < clusters.size(); ++id)
  {
    clusters[id].priority = priorityOf(clusters[id].members);
    heap.push(id);
  }
  std::size_t live = clusters.size();
  while (live < count && !heap.empty())
  {
    const std::size_t id = heap.top();
    if (live >= minCount && clusters[id].priority <= stopBelow)
    {
      break;
    }
    heap.pop();
    if (clusters[id].members.size() < 2)
    {
      continue; // a single point stays one cluster
    }
    std::vector<std::size_t> left, right;
    split(points, clusters[id].members, left, right);
    clusters[id].members = std::move(left);
    clusters[id].priority = priorityOf(clusters[id].members);
    clusters.push_back({ std::move(right), 0.0 });
    clusters.back().priority = priorityOf(clusters.back().members);
    heap.push(id);
    heap.push(clusters.size() - 1);
    ++live;
  }
  return clusters;
}

/// The member nearest each cluster's centroid (ties by index), sorted.
std::vector<std::size_t> representatives(
  const std::vector<Eigen::Vector3d>& points, const std::vector<Cluster>& clusters)
{
  std::vector<std::size_t> nodes;
  nodes.reserve(clusters.size());
  for (const Cluster& cl : clusters)
  {
    if (cl.members.empty())
    {
      continue;
    }
    const Eigen::Vector3d c = centroidOf(points, cl.members);
    std::size_t best = cl.members.front();
    double bestD = (points[best] - c).squaredNorm();
    for (std::size_t i : cl.members)
    {
      const double d = (points[i] - c).squaredNorm();
      if (d < bestD || (d == bestD && i < best))
      {
        best = i;
        bestD = d;
      }
    }
    nodes.push_back(best);
  }
  std::sort(nodes.begin(), nodes.end());
  return nodes;
}
} // namespace

std::vector<std::size_t> selectNodesByClustering(
  const std::vector<Eigen::Vector3d>& points, std::size_t count)
{
  const std::size_t n = points.size();
  if (count >= n || count == 0)
  {
    std::vector<std::size_t> all(n);
    std::iota(all.begin(), all.end(), std::size_t(0));
    return all;
  }
  // The largest cluster first: the nodes follow the source's shape alone.
  const auto clusters = splitByPriority(points, count, count, -1.0,
    [](const std::vector<std::size_t>& members) { return double(members.size()); });
  return representatives(points, clusters);
}

std::vector<std::size_t> selectNodesByNeed(const std::vector<Eigen::Vector3d>& source,
  const std::vector<Eigen::Vector3d>& target, const NeedClustering& rule)
{
  const std::size_t n = source.size();
  const std::size_t count = rule.maxCount == 0 ? n : std::min(rule.maxCount, n);
  auto need = [&](const std::vector<std::size_t>& members) {
    // min over rotations of sum |R x' - y'|^2 = sum |x'|^2 + |y'|^2 - 2 (s1 + s2 + d s3), with s the
    // singular values of H = sum x' y'^T and d the sign that keeps R proper: no rotation is formed.
    const double m = double(members.size());
    const Eigen::Vector3d cx = centroidOf(source, members), cy = centroidOf(target, members);
    Eigen::Matrix3d H = Eigen::Matrix3d::Zero();
    double xx = 0.0, yy = 0.0;
    for (std::size_t i : members)
    {
      const Eigen::Vector3d x = source[i] - cx, y = target[i] - cy;
      H += x * y.transpose();
      xx += x.squaredNorm();
      yy += y.squaredNorm();
    }
    Eigen::JacobiSVD<Eigen::Matrix3d> svd(H, Eigen::ComputeFullU | Eigen::ComputeFullV);
    const Eigen::Vector3d s = svd.singularValues();
    const double d = (svd.matrixV() * svd.matrixU().transpose()).determinant() < 0.0 ? -1.0 : 1.0;
    const double residual2 = std::max(0.0, (xx + yy - 2.0 * (s(0) + s(1) + d * s(2))) / m);
    const double radius = std::sqrt(xx / m);
    return m * (rule.floor + (radius > 0.0 ? std::sqrt(residual2) / radius : 0.0));
  };
  const auto clusters = splitByPriority(source, count, rule.minCount, rule.stopBelow, need);
  return representatives(source, clusters);
}

} // namespace pointmorph
