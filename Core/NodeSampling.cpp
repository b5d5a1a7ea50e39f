#include "NodeSampling.h"

#include <Eigen/Eigenvalues>

#include <algorithm>
#include <numeric>
#include <queue>

namespace pointmorph
{

namespace
{
struct Cluster
{
  std::vector<std::size_t> members;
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
} // namespace

std::vector<std::size_t> selectNodesByClustering(
  const std::vector<Eigen::Vector3d>& points, std::size_t count)
{
  const std::size_t n = points.size();
  std::vector<std::size_t> all(n);
  std::iota(all.begin(), all.end(), std::size_t(0));
  if (count >= n || count == 0)
  {
    return all;
  }
  std::vector<Cluster> clusters;
  clusters.push_back({ all });
  // Max-heap on (size, -id) so that the order is deterministic.
  auto cmp = [&](std::size_t a, std::size_t b) {
    const auto sa = clusters[a].members.size(), sb = clusters[b].members.size();
    return sa != sb ? sa < sb : a > b;
  };
  std::priority_queue<std::size_t, std::vector<std::size_t>, decltype(cmp)> heap(cmp);
  heap.push(0);
  std::size_t live = 1;
  while (live < count && !heap.empty())
  {
    const std::size_t id = heap.top();
    heap.pop();
    std::vector<std::size_t> members = std::move(clusters[id].members);
    if (members.size() < 2)
    {
      clusters[id].members = std::move(members);
      break; // every remaining cluster is a single point
    }
    const Eigen::Vector3d c = centroidOf(points, members);
    Eigen::Matrix3d cov = Eigen::Matrix3d::Zero();
    for (std::size_t i : members)
    {
      cov += (points[i] - c) * (points[i] - c).transpose();
    }
    Eigen::SelfAdjointEigenSolver<Eigen::Matrix3d> eig(cov);
    const Eigen::Vector3d axis = eig.eigenvectors().col(2);
    std::vector<std::size_t> left, right;
    for (std::size_t i : members)
    {
      ((points[i] - c).dot(axis) < 0.0 ? left : right).push_back(i);
    }
    if (left.empty() || right.empty())
    {
      // Coincident points: split by index so that the count is still reached.
      left.assign(members.begin(), members.begin() + members.size() / 2);
      right.assign(members.begin() + members.size() / 2, members.end());
    }
    clusters[id].members = std::move(left);
    clusters.push_back({ std::move(right) });
    heap.push(id);
    heap.push(clusters.size() - 1);
    ++live;
  }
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

} // namespace pointmorph
