// A plan spread over processes (Distribution, MorphPlan.h): each process builds and evaluates only its
// own points and the quadrature points, and global sums go through a reduce callback. Here the
// processes are threads of one test with an all-reduce of their own, so that Core's side is checked
// without MPI (the filter's MPI runs are Testing/Python/TestPointMorphPieces.py): the union of the
// pieces' frames must be the serial frame, and the totals, ranges and endpoint the serial ones.
#include "MorphPlan.h"
#include "MorphTesting.h"
#include "Shapes.h"

#include <Eigen/Geometry>
#include <gtest/gtest.h>

#include <algorithm>
#include <cstdio>
#include <cmath>
#include <condition_variable>
#include <mutex>
#include <numeric>
#include <random>
#include <thread>

using namespace pointmorph;

namespace
{
/// An all-reduce among P threads: every thread's values, combined in rank order (deterministic).
class ThreadAllReduce
{
public:
  explicit ThreadAllReduce(int processes)
    : Parts(std::size_t(processes))
  {
  }
  ReduceCallback callbackFor(int rank)
  {
    return [this, rank](double* values, std::size_t count, ReduceOp op) { reduce(rank, values, count, op); };
  }
  int calls = 0;

private:
  void reduce(int rank, double* values, std::size_t count, ReduceOp op)
  {
    std::unique_lock<std::mutex> lock(Mutex);
    const long generation = Generation;
    Parts[std::size_t(rank)].assign(values, values + count);
    if (++Arrived == int(Parts.size()))
    {
      Result = Parts[0];
      for (std::size_t r = 1; r < Parts.size(); ++r)
      {
        for (std::size_t i = 0; i < count; ++i)
        {
          const double v = Parts[r][i];
          Result[i] = op == ReduceOp::Sum ? Result[i] + v
            : op == ReduceOp::Min         ? std::min(Result[i], v)
                                          : std::max(Result[i], v);
        }
      }
      Arrived = 0;
      ++Generation;
      ++calls;
      Woken.notify_all();
    }
    else
    {
      Woken.wait(lock, [&] { return Generation != generation; });
    }
    std::copy(Result.begin(), Result.end(), values);
  }
  std::mutex Mutex;
  std::condition_variable Woken;
  std::vector<std::vector<double>> Parts;
  std::vector<double> Result;
  int Arrived = 0;
  long Generation = 0;
};

struct Piece
{
  Distribution distribution;
  std::vector<Frame> frames;
  PlanStatistics stats;
  Status status;
};

/// Build, set the target and evaluate the frames at times on every piece, one thread per piece.
void runPieces(const shapes::Points& source, const shapes::Points& target, const GeometryOptions& g,
  const SolverOptions& s, const std::vector<double>& times, std::vector<Piece>& pieces)
{
  ThreadAllReduce allReduce(int(pieces.size()));
  std::vector<std::thread> threads;
  for (std::size_t r = 0; r < pieces.size(); ++r)
  {
    threads.emplace_back([&, r] {
      Piece& piece = pieces[r];
      piece.distribution.reduce = allReduce.callbackFor(int(r));
      auto plan = MorphPlan::build(source, g, piece.status, {}, piece.distribution);
      if (!plan || !(piece.status = plan->setSolverOptions(s)) || !(piece.status = plan->setTarget(target)))
      {
        return; // the test fails on the status (a real process would then wait: see the filter)
      }
      for (double t : times)
      {
        piece.frames.emplace_back();
        piece.status = plan->frame(t, piece.frames.back());
        if (!piece.status)
        {
          return;
        }
      }
      piece.stats = plan->statistics();
    });
  }
  for (auto& th : threads)
  {
    th.join();
  }
}

/// The serial frame's values at point p against the piece's at its entry j.
double largestDifference(const Frame& serial, const Frame& piece, std::size_t p, std::size_t j)
{
  double d = 0.0;
  for (int c = 0; c < 3; ++c)
  {
    d = std::max(d, std::abs(serial.positions[3 * p + c] - piece.positions[3 * j + c]));
    d = std::max(d, std::abs(serial.normals[3 * p + c] - piece.normals[3 * j + c]));
    d = std::max(d, std::abs(serial.displacement[3 * p + c] - piece.displacement[3 * j + c]));
  }
  return d;
}

double relative(double a, double b)
{
  return std::abs(a - b) / std::max(std::abs(b), 1e-300);
}
} // namespace

// Three processes on the 4000-point bar bent into a half cylinder with 128 nodes (quadrature points a
// subset, so pieces store only some surfels): the points shuffled and dealt out unevenly, 200 points
// given to two pieces (counted by the first only), and one piece empty.
TEST(Distribution, PiecesTogetherAreTheSerialFrames)
{
  const shapes::MorphCase bar = shapes::barCase(200, 20);
  const shapes::Points& source = bar.source.points;
  const std::size_t n = source.size() / 3;
  GeometryOptions g;
  g.numberOfNodes = 128;
  SolverOptions s;
  const std::vector<double> times = { 0.0, 0.37, 1.0 };

  Status st;
  auto serialPlan = MorphPlan::build(source, g, st);
  ASSERT_TRUE(st.ok()) << st.message;
  ASSERT_TRUE(serialPlan->setSolverOptions(s).ok());
  ASSERT_TRUE(serialPlan->setTarget(bar.target).ok());
  std::vector<Frame> serial(times.size());
  for (std::size_t k = 0; k < times.size(); ++k)
  {
    ASSERT_TRUE(serialPlan->frame(times[k], serial[k]).ok());
  }

  std::vector<std::size_t> order(n);
  std::iota(order.begin(), order.end(), std::size_t(0));
  std::shuffle(order.begin(), order.end(), std::mt19937(7));
  std::vector<Piece> pieces(3);
  const std::size_t split = 1500; // piece 0: 1500 points, piece 1: the rest and 200 of piece 0's
  for (std::size_t i = 0; i < n; ++i)
  {
    Distribution& d = pieces[i < split ? 0 : 1].distribution;
    d.points.push_back(order[i]);
    d.counted.push_back(1);
  }
  for (std::size_t i = 0; i < 200; ++i)
  {
    pieces[1].distribution.points.push_back(order[i]);
    pieces[1].distribution.counted.push_back(0);
  }
  runPieces(source, bar.target, g, s, times, pieces);

  std::vector<int> seen(n, 0);
  for (const Piece& piece : pieces)
  {
    ASSERT_TRUE(piece.status.ok()) << piece.status.message;
    ASSERT_EQ(piece.frames.size(), times.size());
    EXPECT_EQ(piece.stats.nodes, serialPlan->statistics().nodes);
    EXPECT_LT(piece.stats.endpointError, morphtesting::ConvergedEndpoint);
    for (std::size_t k = 0; k < times.size(); ++k)
    {
      const Frame& f = piece.frames[k];
      ASSERT_EQ(f.positions.size(), 3 * piece.distribution.points.size());
      // Energies against the frame's largest (a density near zero has no relative precision).
      const double stretchingScale =
        *std::max_element(serial[k].stretchingEnergy.begin(), serial[k].stretchingEnergy.end()) + 1e-300;
      const double bendingScale =
        *std::max_element(serial[k].bendingEnergy.begin(), serial[k].bendingEnergy.end()) + 1e-300;
      double worst = 0.0, worstEnergy = 0.0;
      for (std::size_t j = 0; j < piece.distribution.points.size(); ++j)
      {
        const std::size_t p = piece.distribution.points[j];
        worst = std::max(worst, largestDifference(serial[k], f, p, j));
        worstEnergy = std::max(worstEnergy,
          std::abs(f.stretchingEnergy[j] - serial[k].stretchingEnergy[p]) / stretchingScale);
        worstEnergy =
          std::max(worstEnergy, std::abs(f.bendingEnergy[j] - serial[k].bendingEnergy[p]) / bendingScale);
        seen[p] += k == 0 ? 1 : 0;
      }
      // Measured: positions and normals at most 4.9e-13 (the unconverged 5 x 2 Gauss-Newton path carries
      // the sums' other order), energies 3.8e-12 of the frame's largest, totals 1.7e-12 relative.
      EXPECT_LT(worst, 5e-12) << "t = " << times[k];
      EXPECT_LT(worstEnergy, 4e-11) << "t = " << times[k];
      EXPECT_LT(relative(f.totalStretchingEnergy, serial[k].totalStretchingEnergy), 2e-11);
      EXPECT_LT(relative(f.totalBendingEnergy, serial[k].totalBendingEnergy), 2e-11);
      // The ranges: order statistics over all pieces of values that differ from the serial ones in the
      // last bits (sums in another order). Measured: 9.4e-13 and 4.6e-16.
      for (int c = 0; c < 2; ++c)
      {
        EXPECT_LT(relative(f.stretchingEnergyRange[c], serial[k].stretchingEnergyRange[c]), 1e-11);
        EXPECT_LT(relative(f.bendingEnergyRange[c], serial[k].bendingEnergyRange[c]), 1e-11);
      }
      std::printf("piece %zu t = %.2f: worst %.3g, energies %.3g, totals %.3g %.3g, ranges %.3g %.3g\n",
        std::size_t(&piece - pieces.data()), times[k], worst, worstEnergy,
        relative(f.totalStretchingEnergy, serial[k].totalStretchingEnergy),
        relative(f.totalBendingEnergy, serial[k].totalBendingEnergy), relative(f.stretchingEnergyRange[1], serial[k].stretchingEnergyRange[1]),
        relative(f.bendingEnergyRange[1], serial[k].bendingEnergyRange[1]));
    }
  }
  EXPECT_TRUE(pieces[2].frames[0].positions.empty());
  for (std::size_t p = 0; p < n; ++p)
  {
    ASSERT_GE(seen[p], 1) << "point " << p << " in no piece";
  }
}

// A rigid target takes the rigid shortcut in pieces too (the rigid test is a global fit).
TEST(Distribution, RigidTargetInPieces)
{
  const shapes::Mesh flat = shapes::barGrid(60, 10, 1.0, 0.2);
  const Eigen::AngleAxisd turn(0.7, Eigen::Vector3d(0.2, 1.0, 0.3).normalized());
  shapes::Points moved = flat.points;
  for (std::size_t p = 0; p < moved.size(); p += 3)
  {
    const Eigen::Vector3d x = turn * Eigen::Vector3d(moved[p], moved[p + 1], moved[p + 2]);
    for (int c = 0; c < 3; ++c)
    {
      moved[p + c] = x[c] + (c == 2 ? 2.0 : 0.3);
    }
  }
  GeometryOptions g;
  g.numberOfNodes = 64;
  std::vector<Piece> pieces(2);
  for (std::size_t p = 0; p < flat.points.size() / 3; ++p)
  {
    pieces[p % 2].distribution.points.push_back(p);
  }
  runPieces(flat.points, moved, g, SolverOptions(), { 0.5, 1.0 }, pieces);
  double worst = 0.0;
  for (const Piece& piece : pieces)
  {
    ASSERT_TRUE(piece.status.ok()) << piece.status.message;
    EXPECT_TRUE(piece.frames[1].diagnostics.rigidShortcut);
    for (std::size_t j = 0; j < piece.distribution.points.size(); ++j)
    {
      const std::size_t p = piece.distribution.points[j];
      for (int c = 0; c < 3; ++c)
      {
        worst = std::max(worst, std::abs(piece.frames[1].positions[3 * j + c] - moved[3 * p + c]));
      }
    }
  }
  std::printf("rigid pieces: worst %.3g\n", worst);
  EXPECT_LT(worst, morphtesting::ConvergedEndpoint); // the round-off floor; measured 8.4e-15
}

TEST(Distribution, BadDistributionIsAClearError)
{
  const shapes::Mesh flat = shapes::barGrid(20, 4, 1.0, 0.2);
  Status st;
  Distribution d;
  d.points = { 0, 1, 2 };
  EXPECT_FALSE(MorphPlan::build(flat.points, GeometryOptions(), st, {}, d));
  EXPECT_NE(st.message.find("no reduce callback"), std::string::npos) << st.message;
  d.reduce = [](double*, std::size_t, ReduceOp) {};
  d.points = { 0, 1, flat.points.size() / 3 };
  EXPECT_FALSE(MorphPlan::build(flat.points, GeometryOptions(), st, {}, d));
  EXPECT_NE(st.message.find("source has"), std::string::npos) << st.message;
  d.points = { 0, 1 };
  d.counted = { 1 };
  EXPECT_FALSE(MorphPlan::build(flat.points, GeometryOptions(), st, {}, d));
  EXPECT_NE(st.message.find("one flag per output point"), std::string::npos) << st.message;
}
