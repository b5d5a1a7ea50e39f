#include "Geometry/Neighborhoods.h"

#include "Numerics/Parallel.h"

#include <nanoflann.hpp>

#include <algorithm>
#include <cmath>
#include <numeric>

namespace pointmorph
{

namespace
{
struct CloudAdaptor
{
  const std::vector<Eigen::Vector3d>& pts;
  std::size_t kdtree_get_point_count() const { return pts.size(); }
  double kdtree_get_pt(std::size_t i, std::size_t dim) const { return pts[i][int(dim)]; }
  template <class BBox>
  bool kdtree_get_bbox(BBox&) const
  {
    return false;
  }
};
using KdTree = nanoflann::KDTreeSingleIndexAdaptor<nanoflann::L2_Simple_Adaptor<double, CloudAdaptor>,
  CloudAdaptor, 3, std::size_t>;
} // namespace

struct PointIndex::Tree
{
  std::vector<Eigen::Vector3d> points;
  CloudAdaptor adaptor{ points };
  KdTree tree;
  explicit Tree(const std::vector<Eigen::Vector3d>& p)
    : points(p)
    , adaptor{ points }
    , tree(3, adaptor, nanoflann::KDTreeSingleIndexAdaptorParams(16))
  {
    tree.buildIndex();
  }
};

PointIndex::PointIndex(const std::vector<Eigen::Vector3d>& points)
  : Impl(std::make_unique<Tree>(points))
{
}

PointIndex::~PointIndex() = default;

void PointIndex::nearest(const Eigen::Vector3d& q, int k, std::vector<std::size_t>& indices,
  std::vector<double>& squaredDistances) const
{
  const std::size_t n = Impl->points.size();
  const std::size_t kk = std::min<std::size_t>(std::size_t(std::max(k, 0)), n);
  // Ask for a few more than k so that ties at the k-th distance are resolved by index.
  const std::size_t ask = std::min<std::size_t>(n, kk + 4);
  // Scratch per thread: a set-up asks millions of queries, and three allocations each were a fifth of
  // the 1M set-up's time.
  thread_local std::vector<std::size_t> idx, order;
  thread_local std::vector<double> d2;
  idx.resize(ask);
  d2.resize(ask);
  const std::size_t found = Impl->tree.knnSearch(q.data(), ask, idx.data(), d2.data());
  idx.resize(found);
  d2.resize(found);
  order.resize(found);
  std::iota(order.begin(), order.end(), std::size_t(0));
  std::sort(order.begin(), order.end(),
    [&](std::size_t a, std::size_t b) { return d2[a] != d2[b] ? d2[a] < d2[b] : idx[a] < idx[b]; });
  const std::size_t m = std::min(kk, found);
  indices.resize(m);
  squaredDistances.resize(m);
  for (std::size_t i = 0; i < m; ++i)
  {
    indices[i] = idx[order[i]];
    squaredDistances[i] = d2[order[i]];
  }
}

double PointIndex::kthDistance(const Eigen::Vector3d& q, int k) const
{
  const std::size_t kk = std::min<std::size_t>(std::size_t(std::max(k, 0)), Impl->points.size());
  if (kk == 0)
  {
    return 0.0;
  }
  thread_local std::vector<std::size_t> idx;
  thread_local std::vector<double> d2;
  idx.resize(kk);
  d2.resize(kk);
  const std::size_t found = Impl->tree.knnSearch(q.data(), kk, idx.data(), d2.data());
  return found > 0 ? std::sqrt(*std::max_element(d2.begin(), d2.begin() + std::ptrdiff_t(found))) : 0.0;
}

void nearestOthers(const std::vector<Eigen::Vector3d>& points, int k, std::vector<std::size_t>& indices,
  std::vector<double>& squaredDistances)
{
  const std::size_t n = points.size(), kk = std::size_t(std::max(k, 0));
  indices.assign(n * kk, 0);
  squaredDistances.assign(n * kk, 0.0);
  if (n == 0 || kk == 0)
  {
    return;
  }
  const PointIndex index(points);
  parallelFor(n, 256, [&](std::size_t begin, std::size_t end) {
    std::vector<std::size_t> idx;
    std::vector<double> d2;
    for (std::size_t i = begin; i < end; ++i)
    {
      index.nearest(points[i], k + 1, idx, d2);
      std::size_t c = 0;
      for (std::size_t m = 0; m < idx.size() && c < kk; ++m)
      {
        if (idx[m] != i)
        {
          indices[i * kk + c] = idx[m];
          squaredDistances[i * kk + c++] = d2[m];
        }
      }
      for (; c < kk; ++c)
      {
        indices[i * kk + c] = i;
      }
    }
  });
}

} // namespace pointmorph
