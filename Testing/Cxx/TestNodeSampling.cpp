// Hierarchical clustering of simulation nodes (Pauly et al. 2002).
#include "Geometry/Neighborhoods.h"
#include "Geometry/NodeSampling.h"
#include "Shapes.h"

#include <gtest/gtest.h>

#include <cmath>
#include <set>

using namespace pointmorph;

TEST(NodeSampling, ExactCountCoverageAndDeterminism)
{
  const auto grid = shapes::barGrid(60, 60, 1.0, 1.0);
  std::vector<Eigen::Vector3d> p(grid.points.size() / 3);
  for (std::size_t i = 0; i < p.size(); ++i)
  {
    p[i] = Eigen::Vector3d(grid.points[3 * i], grid.points[3 * i + 1], grid.points[3 * i + 2]);
  }
  for (std::size_t count : { 64u, 256u, 1000u })
  {
    const auto nodes = selectNodesByClustering(p, count);
    EXPECT_EQ(nodes.size(), count);
    EXPECT_EQ(std::set<std::size_t>(nodes.begin(), nodes.end()).size(), count);
    EXPECT_EQ(nodes, selectNodesByClustering(p, count));
    // Coverage: every point lies within 2 ideal node spacings of a node.
    std::vector<Eigen::Vector3d> np;
    for (std::size_t i : nodes)
    {
      np.push_back(p[i]);
    }
    PointIndex index(np);
    double worst = 0;
    for (const auto& x : p)
    {
      std::vector<std::size_t> idx;
      std::vector<double> d2;
      index.nearest(x, 1, idx, d2);
      worst = std::max(worst, std::sqrt(d2[0]));
    }
    const double spacing = 1.0 / std::sqrt(double(count));
    EXPECT_LT(worst, 2.0 * spacing) << count;
  }
}

TEST(NodeSampling, DuplicatesAndAllPoints)
{
  std::vector<Eigen::Vector3d> p(50, Eigen::Vector3d(1, 2, 3));
  const auto nodes = selectNodesByClustering(p, 10);
  EXPECT_EQ(nodes.size(), 10u);
  EXPECT_EQ(selectNodesByClustering(p, 0).size(), 50u);
  EXPECT_EQ(selectNodesByClustering(p, 80).size(), 50u);
}
