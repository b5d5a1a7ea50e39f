// PointMorph Core, stage 4c: what is kept of the path once the continuation has run, so that a frame
// costs no solve: the frame cache (the approximant jets of every cached state and tangent) and the
// energy ranges over the whole path (for colour maps that hold over all frames).
#include "Morph/MorphPlanImpl.h"

#include "Numerics/Parallel.h"

#include <algorithm>
#include <cmath>
#include <cstdint>
#include <cstring>

namespace pointmorph
{

// The frame cache. The jet (approximant and its derivatives) is linear in the node values, so the jet of
// the Hermite interpolant h00 x_k + h01 x_k+1 + h10 v_k + h11 v_k+1 is the same combination of the four
// cached jets: a frame costs 4 x 18 multiply-adds per surfel instead of 6 K x 3 (K = 24: 72 against 432)
// and reads 576 bytes per surfel instead of the 1248 bytes of its shape functions. Identical to the
// direct evaluation up to rounding. Skipped above SolverOptions::frameCacheBudget (256 MiB by default; 1M
// surfels at 5 steps would need 1.7 GB); frames are then evaluated from the interpolated node positions.
void MorphPlanImpl::cacheStateJets()
{
  path.stateJets.clear();
  stats.frameCacheBytes = 0;
  const std::size_t n = plan.output.size(); // the output points' jets: a frame evaluates only those
  const std::size_t bytes = path.states.size() * 2 * n * sizeof(ApproximantJet);
  if (!solver.frameCache || target.rigid || double(bytes) > solver.frameCacheBudget * double(1 << 20))
  {
    return;
  }
  path.stateJets.resize(path.states.size());
  for (std::size_t k = 0; k < path.states.size(); ++k)
  {
    const StepState& state = path.states[k];
    std::vector<ApproximantJet>& jets = path.stateJets[k];
    jets.resize(2 * n);
    parallelFor(n, ParallelWork / std::max<std::size_t>(plan.K, 1), [&](std::size_t begin, std::size_t end) {
      for (std::size_t j = begin; j < end; ++j)
      {
        const std::size_t q = plan.output[j];
        plan.jetAt(q, state.x, jets[2 * j]);
        if (state.v.empty())
        {
          jets[2 * j + 1].columns.setZero();
        }
        else
        {
          plan.jetAt(q, state.v, jets[2 * j + 1]);
        }
      }
    });
  }
  stats.frameCacheBytes = bytes;
}

namespace
{
// A double's bits as an unsigned key in the same order (negative values flipped), for radix selection.
std::uint64_t orderedKey(double v)
{
  std::uint64_t bits;
  std::memcpy(&bits, &v, sizeof bits);
  return (bits >> 63) ? ~bits : bits | (std::uint64_t(1) << 63);
}

// The smallest value and the 99th percentile (nearest rank) of values; reorders them. With reduce, of
// the values of all processes, exactly: the rank-th smallest key is found a byte at a time, each byte
// by one reduced 256-bin histogram (8 reductions), so the range equals the one-process range.
void minAndPercentile(std::vector<double>& values, double range[2], const ReduceCallback* reduce)
{
  range[0] = range[1] = 0.0;
  if (!(reduce && *reduce))
  {
    if (values.empty())
    {
      return;
    }
    range[0] = *std::min_element(values.begin(), values.end());
    const auto rank = std::ptrdiff_t(std::ceil(0.99 * double(values.size()))) - 1;
    std::nth_element(values.begin(), values.begin() + rank, values.end());
    range[1] = values[std::size_t(rank)];
    return;
  }
  double count = double(values.size()), smallest = HUGE_VAL;
  for (double v : values)
  {
    smallest = std::min(smallest, v);
  }
  reduceWith(reduce, &count, 1, ReduceOp::Sum);
  reduceWith(reduce, &smallest, 1, ReduceOp::Min);
  if (count == 0.0)
  {
    return;
  }
  range[0] = smallest;
  double rank = std::ceil(0.99 * count) - 1; // values below the wanted one
  std::uint64_t prefix = 0;
  std::vector<double> histogram(256);
  for (int byte = 7; byte >= 0; --byte)
  {
    const int shift = 8 * byte;
    const std::uint64_t high = byte == 7 ? 0 : ~std::uint64_t(0) << (shift + 8); // the bytes fixed so far
    std::fill(histogram.begin(), histogram.end(), 0.0);
    for (double v : values)
    {
      const std::uint64_t key = orderedKey(v);
      if ((key & high) == prefix)
      {
        histogram[(key >> shift) & 255] += 1.0;
      }
    }
    reduceWith(reduce, histogram.data(), histogram.size(), ReduceOp::Sum);
    std::size_t b = 0;
    while (b < 255 && rank >= histogram[b])
    {
      rank -= histogram[b++];
    }
    prefix |= std::uint64_t(b) << shift;
  }
  const std::uint64_t bits = (prefix >> 63) ? prefix & ~(std::uint64_t(1) << 63) : ~prefix;
  std::memcpy(&range[1], &bits, sizeof bits);
}
} // namespace

// The energy densities' range over the path, from the cached states (one surfel evaluation each, about a
// frame's cost): every frame reports it, so colours can be fixed once for the whole morph. Per point,
// not area-weighted: it is for colouring points. Frames between the states interpolate them, so their
// values stay near this range (the 99th percentile leaves the hottest 1% above it on purpose).
void MorphPlanImpl::computeEnergyRanges()
{
  path.stretchingRange[0] = path.stretchingRange[1] = 0.0;
  path.bendingRange[0] = path.bendingRange[1] = 0.0;
  if (!solver.computeEnergies)
  {
    return;
  }
  std::vector<double> stretching, bending;
  Frame state;
  for (std::size_t k = 0; k < path.states.size(); ++k)
  {
    evaluateFrame(path.states[k].x, path.times[k], state);
    if (distribution.counted.empty())
    {
      stretching.insert(stretching.end(), state.stretchingEnergy.begin(), state.stretchingEnergy.end());
      bending.insert(bending.end(), state.bendingEnergy.begin(), state.bendingEnergy.end());
      continue;
    }
    for (std::size_t j = 0; j < state.stretchingEnergy.size(); ++j)
    {
      if (distribution.counted[j]) // a point two pieces share is one value of the range
      {
        stretching.push_back(state.stretchingEnergy[j]);
        bending.push_back(state.bendingEnergy[j]);
      }
    }
  }
  minAndPercentile(stretching, path.stretchingRange, &distribution.reduce);
  minAndPercentile(bending, path.bendingRange, &distribution.reduce);
}

} // namespace pointmorph
