#include "Numerics/Parallel.h"

#include <algorithm>
#include <atomic>
#include <cstdlib>
#include <exception>
#include <mutex>
#include <thread>
#include <vector>

namespace pointmorph
{

namespace
{
std::atomic<int> requestedThreads{ 0 };

int fromEnvironment()
{
  for (const char* name : { "POINTMORPH_THREADS", "OMP_NUM_THREADS" })
  {
    if (const char* v = std::getenv(name))
    {
      const int n = std::atoi(v);
      if (n > 0)
      {
        return n;
      }
    }
  }
  return 0;
}
} // namespace

void setThreadCount(int threads)
{
  requestedThreads = std::max(0, threads);
}

int threadCount()
{
  if (const int n = requestedThreads.load(); n > 0)
  {
    return n;
  }
  static const int env = fromEnvironment();
  if (env > 0)
  {
    return env;
  }
  return std::max(1, int(std::thread::hardware_concurrency()));
}

void parallelWorkers(int workers, const std::function<void(int, int)>& body)
{
  workers = std::max(1, workers);
  // An exception in a worker (std::bad_alloc on a large input) would call std::terminate and take the
  // host application with it: the first one is kept, every thread is joined, and it is rethrown on the
  // calling thread, where MorphPlan's API turns it into a Status.
  std::exception_ptr failure;
  std::mutex failureMutex;
  const auto run = [&](int w) {
    try
    {
      body(w, workers);
    }
    catch (...)
    {
      const std::lock_guard<std::mutex> lock(failureMutex);
      if (!failure)
      {
        failure = std::current_exception();
      }
    }
  };
  std::vector<std::thread> pool;
  try
  {
    pool.reserve(std::size_t(workers - 1));
    for (int w = 1; w < workers; ++w)
    {
      pool.emplace_back(run, w);
    }
  }
  catch (...)
  {
    // No thread to be had (std::system_error) or no memory for one: the threads started so far run
    // their share; the rest of the work is not done, so report the failure.
    const std::lock_guard<std::mutex> lock(failureMutex);
    if (!failure)
    {
      failure = std::current_exception();
    }
  }
  if (pool.size() == std::size_t(workers - 1))
  {
    run(0);
  }
  for (auto& t : pool)
  {
    t.join();
  }
  if (failure)
  {
    std::rethrow_exception(failure);
  }
}

void parallelFor(
  std::size_t n, std::size_t minimumPerThread, const std::function<void(std::size_t, std::size_t)>& body)
{
  const std::size_t per = std::max<std::size_t>(1, minimumPerThread);
  const int workers =
    int(std::min<std::size_t>(std::size_t(threadCount()), std::max<std::size_t>(1, n / per)));
  if (workers <= 1)
  {
    if (n > 0)
    {
      body(0, n);
    }
    return;
  }
  parallelWorkers(workers, [&](int w, int count) {
    const std::size_t b = n * std::size_t(w) / std::size_t(count);
    const std::size_t e = n * std::size_t(w + 1) / std::size_t(count);
    if (b < e)
    {
      body(b, e);
    }
  });
}

} // namespace pointmorph
