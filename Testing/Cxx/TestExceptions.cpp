// Core never aborts: an exception in a worker thread reaches the calling thread (Parallel.cpp), and
// MorphPlan's API turns any exception into an error Status (MorphPlan.cpp), so that ParaView lives.
#include "MorphPlan.h"
#include "Numerics/Parallel.h"
#include "Shapes.h"

#include <gtest/gtest.h>

#include <atomic>
#include <new>
#include <stdexcept>
#include <thread>
#include <vector>

using namespace pointmorph;

TEST(Exceptions, WorkerExceptionReachesTheCaller)
{
  setThreadCount(2);
  std::atomic<int> finished{ 0 };
  bool caught = false;
  try
  {
    parallelWorkers(2, [&](int worker, int) {
      if (worker == 1)
      {
        throw std::bad_alloc();
      }
      ++finished;
    });
  }
  catch (const std::bad_alloc&)
  {
    caught = true;
  }
  EXPECT_TRUE(caught);
  EXPECT_EQ(finished.load(), 1); // worker 0 ran to its end and was joined before the rethrow
  // parallelFor: the same through its ranges; the first exception wins, the others are dropped.
  caught = false;
  try
  {
    parallelFor(1000, 10, [&](std::size_t begin, std::size_t) {
      throw std::runtime_error(begin == 0 ? "first range" : "second range");
    });
  }
  catch (const std::runtime_error&)
  {
    caught = true;
  }
  EXPECT_TRUE(caught);
  setThreadCount(0);
}

// The threads are kept between loops (Parallel.cpp): a loop inside a loop, two loops started at once
// from two threads, and a loop after one that threw each still run every index exactly once.
TEST(Exceptions, KeptThreadsServeNestedConcurrentAndLaterLoops)
{
  setThreadCount(3);
  const std::size_t n = 20000;
  const auto sumOfIndices = [&]() {
    std::vector<std::atomic<int>> hits(n);
    parallelFor(n, 100, [&](std::size_t b, std::size_t e) {
      for (std::size_t i = b; i < e; ++i)
      {
        ++hits[i];
      }
    });
    long long wrong = 0;
    for (const auto& h : hits)
    {
      wrong += h.load() != 1 ? 1 : 0;
    }
    return wrong;
  };
  // nested: each outer range runs a whole inner loop
  std::atomic<long long> nestedWrong{ 0 };
  parallelFor(8, 1, [&](std::size_t b, std::size_t e) {
    for (std::size_t k = b; k < e; ++k)
    {
      nestedWrong += sumOfIndices();
    }
  });
  EXPECT_EQ(nestedWrong.load(), 0);
  // two callers at once: one gets the kept threads, the other fresh ones
  long long a = -1, b = -1;
  std::thread other([&] { a = sumOfIndices(); });
  b = sumOfIndices();
  other.join();
  EXPECT_EQ(a, 0);
  EXPECT_EQ(b, 0);
  // after a loop that threw, the kept threads serve the next loop
  EXPECT_THROW(parallelFor(n, 100, [](std::size_t, std::size_t) { throw std::runtime_error("range"); }),
    std::runtime_error);
  EXPECT_EQ(sumOfIndices(), 0);
  setThreadCount(0);
}

TEST(Exceptions, ApiTurnsExceptionsIntoStatus)
{
  const shapes::Mesh bar = shapes::barGrid(20, 6, 1.0, 0.25);
  Status status;
  // The progress callback is the caller's code and runs inside every stage: make it throw.
  auto plan = MorphPlan::build(
    bar.points, GeometryOptions(), status, [](double, const char*) -> bool { throw std::bad_alloc(); });
  EXPECT_FALSE(plan);
  EXPECT_EQ(status.code, Status::Code::NumericalFailure);
  EXPECT_NE(status.message.find("out of memory while building the plan"), std::string::npos)
    << status.message;

  plan = MorphPlan::build(bar.points, GeometryOptions(), status);
  ASSERT_TRUE(plan) << status.message;
  ASSERT_TRUE(plan->setTarget(shapes::bendBar(bar.points, 2.0)));
  Frame f;
  status = plan->frame(0.5, f, [](double, const char*) -> bool { throw std::logic_error("boom"); });
  EXPECT_EQ(status.code, Status::Code::NumericalFailure);
  EXPECT_NE(status.message.find("internal error while computing the frame: boom"), std::string::npos)
    << status.message;
  EXPECT_TRUE(f.positions.empty());
  // The plan is still usable afterwards.
  ASSERT_TRUE(plan->frame(1.0, f));
  const shapes::Points arc = shapes::bendBar(bar.points, 2.0);
  EXPECT_LT(shapes::rmsAfterAlignment(f.positions, arc) / shapes::diagonal(arc), 1e-12);
}
