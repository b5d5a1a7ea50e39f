// PointMorph Core: global reductions over the processes that share a plan (Distribution, MorphPlan.h).
// Core has no transport of its own: the caller passes one callback (the filter: ParaView's
// vtkMultiProcessController::AllReduce), and with none every sum is the process's own.
#pragma once

#include <cstddef>
#include <functional>

namespace pointmorph
{

/// How a global reduction combines the values of all processes.
enum class ReduceOp
{
  Sum,
  Min,
  Max
};

/// Replace values[0 .. count) in place by their sum (minimum, maximum) over all processes. Collective:
/// every process calls it with the same count and operation, in the same order.
using ReduceCallback = std::function<void(double* values, std::size_t count, ReduceOp op)>;

/// reduce(values) when there is a callback; nothing with one process (nullptr or an empty callback).
inline void reduceWith(const ReduceCallback* reduce, double* values, std::size_t count, ReduceOp op)
{
  if (reduce && *reduce)
  {
    (*reduce)(values, count, op);
  }
}

} // namespace pointmorph
