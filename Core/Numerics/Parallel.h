// PointMorph Core: a minimal fork-join parallel loop on std::thread.
//
// Why not OpenMP: CHOLMOD's supernodal factorisation runs in (threaded) BLAS right after each assembly.
// OpenMP worker threads spin-wait after every parallel region and took the cores from BLAS: measured on
// the 12000-surfel torus, the continuation took 1.6-1.8 s with two spinning OpenMP threads against
// 1.25 s with one. Core's threads never spin: they are kept between loops (a thread start costs about
// 44 us, a frame's loop about 100 us) and sleep on a condition variable until the next loop.
#pragma once

#include <cstddef>
#include <functional>

namespace pointmorph
{

/// Worker threads for Core's loops: 0 (default) = std::thread::hardware_concurrency(), or the
/// POINTMORPH_THREADS / OMP_NUM_THREADS environment variable when set.
void setThreadCount(int threads);
int threadCount();

/// Run body(begin, end) over contiguous ranges of [0, n) on up to threadCount() threads (the calling
/// thread takes the first range). Loops with n < minimumPerThread * 2 run on the calling thread only.
/// Each index is handled by exactly one call, so results never depend on the thread count as long as
/// the body writes only to slots of its own indices.
void parallelFor(std::size_t n, std::size_t minimumPerThread,
  const std::function<void(std::size_t begin, std::size_t end)>& body);

/// Run body(worker, workers) once on each of `workers` threads (worker 0 on the calling thread).
/// An exception thrown by any worker is rethrown on the calling thread once all threads have joined.
void parallelWorkers(int workers, const std::function<void(int worker, int workers)>& body);

} // namespace pointmorph
