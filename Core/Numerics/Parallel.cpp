#include "Numerics/Parallel.h"

#include <algorithm>
#include <atomic>
#include <condition_variable>
#include <cstdint>
#include <cstdlib>
#include <exception>
#include <mutex>
#include <thread>
#include <vector>

#if defined(__unix__)
#include <unistd.h>
#endif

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

namespace
{
// Runs body(w, workers) for w in [0, workers) on the calling thread and fresh threads, joined at the end.
void runOnFreshThreads(int workers, const std::function<void(int, int)>& body)
{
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

thread_local bool insidePoolWorker = false;

/**
 * Threads kept between loops. Starting and joining a thread costs about 44 us here (2 shared EPYC
 * cores), and a frame between cached states runs several loops of about 0.1 ms over its points: a new
 * frame on the 12000-point torus spent a third of its Core time starting threads. The kept threads
 * sleep on a condition variable between loops, so they never spin and never take a core from BLAS
 * (what ruled out OpenMP, Parallel.h). One loop at a time: a loop started while another runs (a
 * nested loop, or a second caller thread) takes fresh threads instead.
 */
class KeptThreads
{
public:
  /// false when the threads are busy or cannot be had: the caller runs the loop itself.
  bool tryRun(int workers, const std::function<void(int, int)>& body)
  {
#if defined(__unix__)
    if (getpid() != Owner)
    {
      return false; // a forked child has none of the parent's threads
    }
#endif
    if (insidePoolWorker)
    {
      return false;
    }
    std::unique_lock<std::mutex> busy(Busy, std::try_to_lock);
    if (!busy.owns_lock() || !grow(workers - 1))
    {
      return false;
    }
    {
      const std::lock_guard<std::mutex> lock(Mutex);
      Body = &body;
      Workers = workers;
      Remaining = workers - 1;
      Failure = nullptr;
      ++Generation;
    }
    Wake.notify_all();
    std::exception_ptr mine;
    try
    {
      body(0, workers);
    }
    catch (...)
    {
      mine = std::current_exception();
    }
    std::unique_lock<std::mutex> lock(Mutex);
    Done.wait(lock, [&] { return Remaining == 0; });
    Body = nullptr;
    const std::exception_ptr failure = mine ? mine : Failure;
    lock.unlock();
    if (failure)
    {
      std::rethrow_exception(failure);
    }
    return true;
  }

private:
  bool grow(int count)
  {
    try
    {
      while (int(Threads.size()) < count)
      {
        const int index = int(Threads.size()) + 1; // worker 0 is the caller
        Threads.emplace_back([this, index] { serve(index); });
      }
    }
    catch (...)
    {
      return false; // no thread to be had: fresh threads report it
    }
    return true;
  }

  void serve(int index)
  {
    insidePoolWorker = true;
    std::uint64_t seen = 0;
    std::unique_lock<std::mutex> lock(Mutex);
    for (;;)
    {
      Wake.wait(lock, [&] { return Generation != seen; });
      seen = Generation;
      if (index >= Workers)
      {
        continue; // this loop needs fewer threads
      }
      const std::function<void(int, int)>* body = Body;
      const int workers = Workers;
      lock.unlock();
      std::exception_ptr failure;
      try
      {
        (*body)(index, workers);
      }
      catch (...)
      {
        failure = std::current_exception();
      }
      lock.lock();
      if (failure && !Failure)
      {
        Failure = failure;
      }
      if (--Remaining == 0)
      {
        Done.notify_all();
      }
    }
  }

  std::mutex Busy; // held for the whole of one loop
  std::mutex Mutex;
  std::condition_variable Wake, Done;
  std::vector<std::thread> Threads;
  const std::function<void(int, int)>* Body = nullptr;
  int Workers = 0;
  int Remaining = 0;
  std::uint64_t Generation = 0;
  std::exception_ptr Failure;
#if defined(__unix__)
  const pid_t Owner = getpid();
#endif
};

// Never destroyed: the threads sleep until the process ends (joining them from a static destructor
// would race with other libraries' destructors at exit).
KeptThreads& keptThreads()
{
  static KeptThreads* threads = new KeptThreads;
  return *threads;
}
} // namespace

void parallelWorkers(int workers, const std::function<void(int, int)>& body)
{
  workers = std::max(1, workers);
  if (workers == 1)
  {
    body(0, 1);
    return;
  }
  if (!keptThreads().tryRun(workers, body))
  {
    runOnFreshThreads(workers, body);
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
