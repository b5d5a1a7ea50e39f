// Seeded random fuzz driver for Core's morph: random point sets and random parameters through
// build(), setSolverOptions(), setTarget(), frame(t) and stepState(k), with every node placement (by
// shape, by need, the automatic model at random tolerances with and without the articulation measure),
// steps by need, per-point materials, anchors, and DeformationMeasure on its own. It must never crash or
// hang, every call must return either ok or an error with a message, every ok frame must be finite and of the
// right size, the inputs must come back unmodified, and a repeated run of a case must be bit-identical.
//
// Usage: FuzzCore [cases=300] [seed=1] [first=0]
//   Case i uses the random stream seeded with (seed, i), so a failure reported as "case i" reproduces
//   alone with `FuzzCore 1 <seed> <i>`.
//
// The short run (300 cases) is the ctest entry Core.FuzzCore, and .ci/sanitized-fuzz runs it again under
// the sanitizers in every CI run. The long run under the sanitizers:
//   cmake -S . -B /tmp/pm-asan -DPOINTMORPH_BUILD_PLUGIN=OFF -DCMAKE_BUILD_TYPE=RelWithDebInfo \
//     -DPOINTMORPH_SANITIZE=ON
//   cmake --build /tmp/pm-asan -j2 --target FuzzCore
//   POINTMORPH_THREADS=2 /tmp/pm-asan/Testing/Cxx/FuzzCore 10000 1
// or, faster, several processes on disjoint ranges (`FuzzCore 2000 1 0`, `FuzzCore 2000 1 2000`, ...): the
// 10^4 cases of seed 7 took about 0.7 s each under ASan + UBSan on one of 2 shared cores (a few steps-by-
// need cases take minutes: FUZZ_HANG_SECONDS raises the 120 s hang limit); FuzzRegistration's took 1703 s.
// (POINTMORPH_SANITIZE adds -fsanitize=address,undefined -fno-sanitize-recover=all to everything, so any
// finding aborts with a report and a non-zero exit code.)
#include "Geometry/DeformationMeasure.h"
#include "FuzzInputs.h"
#include "MorphPlan.h"
#include "Shapes.h"

#include <algorithm>
#include <chrono>
#include <cmath>
#include <csignal>
#include <cstdio>
#include <cstdlib>
#include <cstdint>
#include <cstring>
#include <limits>
#include <random>
#include <string>
#include <unistd.h>

using namespace pointmorph;
using namespace pointmorph::fuzz;

namespace
{
struct Case
{
  std::vector<double> source, target;
  GeometryOptions geometry;
  SolverOptions solver;
  std::vector<double> times;
  std::vector<int> steps;
  bool secondTarget = false;
  std::vector<double> target2;
  int measureNeighbours = 8; // DeformationMeasure's neighbourhood
};

Case makeCase(Rng& r)
{
  Case c;
  // A third of the sources well formed with a valid target, so that the solvers, the automatic model's
  // loop and its articulated model run far; the rest from the degenerate generators.
  const bool clean = chance(r, 0.33);
  c.source = clean ? makeSurface(r, integer(r, 30, 300)) : makeSource(r);
  c.target = clean ? makeValidTarget(r, c.source) : makeTarget(r, c.source);
  const std::size_t n = c.source.size() / 3;
  GeometryOptions& g = c.geometry;
  g.neighborhoodSize = chance(r, 0.1) ? integer(r, -2, 8) : integer(r, 6, chance(r, 0.2) ? 40 : 26);
  if (chance(r, 0.4))
  {
    g.numberOfNodes =
      chance(r, 0.2) ? std::size_t(integer(r, 0, 40)) : std::size_t(integer(r, 0, int(n) + 10));
  }
  // The node placements: by shape (the fixed model), by need, and the automatic model (which measures the
  // scene, may take the articulated model, and chooses the node count for the tolerance).
  const int placement = integer(r, 0, 9);
  if (placement < 3)
  {
    g.placement = NodePlacement::Automatic;
    g.numberOfNodes = chance(r, 0.7) ? 0 : std::size_t(integer(r, 0, int(n) + 10));
    g.detectArticulation = chance(r, 0.8);
  }
  else if (placement < 5)
  {
    g.placement = NodePlacement::Need;
    g.needFloor = chance(r, 0.1) ? wild(r, 1.0) : logUniform(r, -2, 2);
    g.needStop = chance(r, 0.1) ? wild(r, 5e-3) : logUniform(r, -4, 0);
  }
  g.basis = chance(r, 0.2) ? Basis::Linear : Basis::Quadratic;
  if (chance(r, 0.2))
  {
    g.conditionLimit = chance(r, 0.2) ? wild(r, 1.0) : logUniform(r, 0, 16);
  }
  if (chance(r, 0.15))
  {
    g.areas.resize(chance(r, 0.9) ? n : n + 1);
    for (double& a : g.areas)
    {
      a = chance(r, 0.02) ? wild(r, 1.0) : logUniform(r, -6, 0);
    }
  }
  if (chance(r, 0.3) && n >= 3)
  {
    // Triangles for the fine level: corners near each other in the point order (a grid's or a strip's
    // neighbours), some repeated (no area), now and then a count that is no multiple of 3 or an id past
    // the points (refused).
    const int count = integer(r, 1, int(2 * n));
    for (int f = 0; f < count; ++f)
    {
      const int a = integer(r, 0, int(n) - 1);
      for (int k = 0; k < 3; ++k)
      {
        const int v = chance(r, 0.05) ? a : std::min(int(n) - 1, a + integer(r, 0, 6));
        g.triangles.push_back(std::uint32_t(v));
      }
    }
    if (chance(r, 0.03))
    {
      g.triangles.push_back(std::uint32_t(n));
    }
    else if (chance(r, 0.03))
    {
      g.triangles.back() = std::uint32_t(n + std::size_t(integer(r, 0, 3)));
    }
  }
  SolverOptions& s = c.solver;
  Material& m = s.material;
  if (chance(r, 0.3))
  {
    m.direct = true;
    m.alpha = chance(r, 0.05) ? wild(r, 1.0) : logUniform(r, -10, 10);
    m.beta = chance(r, 0.05) ? wild(r, 1.0) : logUniform(r, -10, 10);
  }
  else
  {
    if (chance(r, 0.2))
    {
      m.youngsModulus = chance(r, 0.2) ? wild(r, 1.0) : logUniform(r, -10, 10);
    }
    if (chance(r, 0.3))
    {
      m.poissonRatio = uniform(r, -1.2, 0.6);
    }
    if (chance(r, 0.3))
    {
      m.thickness = chance(r, 0.1) ? wild(r, 0.01) : logUniform(r, -8, 2);
    }
  }
  if (chance(r, 0.1))
  {
    m.youngsModulusScale.resize(chance(r, 0.9) ? n : n / 2);
    for (double& v : m.youngsModulusScale)
    {
      v = chance(r, 0.02) ? wild(r, 1.0) : logUniform(r, -3, 3);
    }
  }
  if (chance(r, 0.1))
  {
    m.thicknessPerPoint.resize(chance(r, 0.9) ? n : n + 2);
    for (double& v : m.thicknessPerPoint)
    {
      v = chance(r, 0.02) ? wild(r, 0.01) : logUniform(r, -4, 0);
    }
  }
  s.incrementalSteps = chance(r, 0.05) ? integer(r, -1, 1) : integer(r, 1, 4);
  s.iterationsPerStep = chance(r, 0.05) ? integer(r, -1, 0) : integer(r, 1, chance(r, 0.2) ? 4 : 2);
  s.finalIterations = chance(r, 0.05) ? integer(r, -1, 51) : integer(r, 0, 3);
  s.frameIterations = chance(r, 0.05) ? integer(r, -1, 51) : integer(r, 0, 2);
  s.update = chance(r, 0.2) ? UpdateRule::NaiveIncrement : UpdateRule::Residual;
  const int solver = integer(r, 0, 9);
  s.solver = solver == 0 ? LinearSolver::ConjugateGradient
                         : (solver == 1 ? LinearSolver::CholmodSimplicial : LinearSolver::CholmodSupernodal);
  // CG never reaches its 1e-12 tolerance on K + rho I (rho = 1e-10 mean diagonal): it always runs its
  // 20 * 3N iterations, which is minutes per frame at 400 points (found by this driver, case 131 of seed 1,
  // reported to the SparseSystem owner). Keep it to small sets here so the run stays short.
  if (s.solver == LinearSolver::ConjugateGradient && n > 40)
  {
    s.solver = LinearSolver::CholmodSimplicial;
  }
  // A tolerance: the automatic model's node count and steps by need; sometimes out of (0, 0.1].
  if (g.placement == NodePlacement::Automatic || chance(r, 0.2))
  {
    s.tolerance = chance(r, 0.08) ? wild(r, 1e-3) : logUniform(r, -5, -1);
  }
  s.detailOffsets = chance(r, 0.8);
  s.computeEnergies = chance(r, 0.8);
  if (chance(r, 0.2))
  {
    s.anchors.assign(chance(r, 0.9) ? n : n + 1, 0);
    const double p = chance(r, 0.3) ? 0.01 : uniform(r, 0.0, 1.0);
    for (auto& a : s.anchors)
    {
      a = chance(r, p) ? 1 : 0;
    }
  }
  const int frames = integer(r, 1, 4);
  for (int i = 0; i < frames; ++i)
  {
    const int k = integer(r, 0, 9);
    c.times.push_back(k == 0 ? 0.0
        : k == 1             ? 1.0
        : k == 2             ? uniform(r, -1, 2)
        : k == 3             ? std::nan("")
                             : uniform(r, 0, 1));
  }
  if (chance(r, 0.2))
  {
    c.steps.push_back(integer(r, -1, 8));
  }
  c.measureNeighbours = chance(r, 0.8) ? 8 : integer(r, -2, 40);
  if (chance(r, 0.15))
  {
    c.secondTarget = true;
    c.target2 = makeTarget(r, c.source);
  }
  return c;
}

struct Outcome
{
  std::string log;               // what happened, for the repeat comparison
  std::vector<double> frameBits; // every frame's positions, concatenated
  int okFrames = 0;
  bool built = false;
};

// Runs one case; returns an empty string on success, otherwise what went wrong.
std::string runCase(const Case& c, Outcome& out)
{
  const std::size_t n = c.source.size() / 3;
  auto checkStatus = [&](const Status& st, const char* call) -> std::string {
    out.log += std::string(call) + (st.ok() ? ":ok " : ":err ");
    if (!st.ok() && st.message.empty())
    {
      return std::string(call) + " returned an error without a message";
    }
    if (st.ok() && st.code != Status::Code::Ok)
    {
      return std::string(call) + " status inconsistent";
    }
    return {};
  };
  // The automatic model's measure, on its own: finite and in range on finite corresponding points.
  if (n > 0 && c.source.size() == c.target.size() && c.source.size() % 3 == 0 && allFinite(c.source) &&
    allFinite(c.target))
  {
    std::vector<Eigen::Vector3d> a(n), b(n);
    for (std::size_t i = 0; i < n; ++i)
    {
      a[i] = Eigen::Vector3d(c.source[3 * i], c.source[3 * i + 1], c.source[3 * i + 2]);
      b[i] = Eigen::Vector3d(c.target[3 * i], c.target[3 * i + 1], c.target[3 * i + 2]);
    }
    const DeformationMeasure m = measureDeformation(a, b, c.measureNeighbours);
    out.log += "measure ";
    const bool finiteScene =
      std::isfinite(shapes::diagonal(c.source)) && std::isfinite(shapes::diagonal(c.target));
    if (finiteScene &&
      (!(m.metricChange >= 0.0) || !(m.metricMedian >= 0.0) || !(m.turn >= 0.0) || !(m.turn <= Pi + 1e-12) ||
        !std::isfinite(m.metricChange)))
    {
      return "measureDeformation: out of range (metric change " + std::to_string(m.metricChange) +
        ", median " + std::to_string(m.metricMedian) + ", turn " + std::to_string(m.turn) + ")";
    }
  }
  Status st;
  auto plan = MorphPlan::build(c.source, c.geometry, st);
  if (std::string e = checkStatus(st, "build"); !e.empty())
  {
    return e;
  }
  if (st.ok() != bool(plan))
  {
    return "build: status and plan disagree";
  }
  if (!plan)
  {
    return {};
  }
  out.built = true;
  const PlanStatistics& stats = plan->statistics();
  // Nodes by need and the automatic model choose their nodes at setTarget: none yet at build.
  const bool nodesAtBuild = c.geometry.placement == NodePlacement::Shape;
  if (stats.surfels != n || (nodesAtBuild && stats.nodes == 0) || stats.nodes > n ||
    !std::isfinite(stats.diagonal))
  {
    return "build: implausible statistics (surfels " + std::to_string(stats.surfels) + ", nodes " +
      std::to_string(stats.nodes) + ", diagonal " + std::to_string(stats.diagonal) + ")";
  }
  for (std::size_t i : plan->nodeIndices())
  {
    if (i >= n)
    {
      return "build: node index out of range";
    }
  }
  if (std::string e = checkStatus(plan->setSolverOptions(c.solver), "solver"); !e.empty())
  {
    return e;
  }
  if (std::string e = checkStatus(plan->setTarget(c.target), "target"); !e.empty())
  {
    return e;
  }
  auto frames = [&]() -> std::string {
    for (double t : c.times)
    {
      Frame f;
      const Status fs = plan->frame(t, f);
      if (std::string e = checkStatus(fs, "frame"); !e.empty())
      {
        return e;
      }
      if (!fs.ok())
      {
        continue;
      }
      ++out.okFrames;
      if (f.positions.size() != 3 * n || f.displacement.size() != 3 * n)
      {
        return "frame: wrong output size";
      }
      if (!allFinite(f.positions) || !allFinite(f.displacement))
      {
        return "frame: non-finite positions on an ok status";
      }
      if (c.solver.computeEnergies)
      {
        if (f.stretchingEnergy.size() != n || f.bendingEnergy.size() != n || f.residualEnergy.size() != n)
        {
          return "frame: wrong energy array size";
        }
        if (!allFinite(f.stretchingEnergy) || !allFinite(f.bendingEnergy) || !allFinite(f.residualEnergy) ||
          !std::isfinite(f.totalResidualEnergy) || !std::isfinite(f.diagnostics.residualNorm))
        {
          return "frame: non-finite energies on an ok status";
        }
      }
      out.frameBits.insert(out.frameBits.end(), f.positions.begin(), f.positions.end());
    }
    for (int k : c.steps)
    {
      std::vector<double> x;
      const Status ss = plan->stepState(k, x);
      if (std::string e = checkStatus(ss, "step"); !e.empty())
      {
        return e;
      }
      if (ss.ok() && (x.size() != 3 * stats.nodes || !allFinite(x)))
      {
        return "stepState: wrong size or non-finite on an ok status";
      }
    }
    return {};
  };
  if (std::string e = frames(); !e.empty())
  {
    return e;
  }
  if (c.secondTarget)
  {
    if (std::string e = checkStatus(plan->setTarget(c.target2), "target2"); !e.empty())
    {
      return e;
    }
    if (std::string e = frames(); !e.empty())
    {
      return e;
    }
  }
  return {};
}
void describe(long i, const Case& c)
{
  const GeometryOptions& g = c.geometry;
  const SolverOptions& s = c.solver;
  const Material& m = s.material;
  std::printf("case %ld: n %zu (%zu values), target %zu values; K %d nodes %zu basis %s cond %.3g areas %zu "
              "triangles %zu; "
              "direct %d alpha %.3g beta %.3g E %.3g nu %.3g h %.3g Escale %zu hpp %zu; steps %d its %d "
              "finalIts %d frameIts %d naive %d solver %d detail %d energies %d anchors %zu; times",
    i, c.source.size() / 3, c.source.size(), c.target.size(), g.neighborhoodSize, g.numberOfNodes,
    g.basis == Basis::Linear ? "linear" : "quadratic", g.conditionLimit, g.areas.size(),
    g.triangles.size() / 3, int(m.direct), m.alpha, m.beta, m.youngsModulus, m.poissonRatio, m.thickness,
    m.youngsModulusScale.size(), m.thicknessPerPoint.size(), s.incrementalSteps, s.iterationsPerStep,
    s.finalIterations, s.frameIterations, int(s.update == UpdateRule::NaiveIncrement), int(s.solver),
    int(s.detailOffsets), int(s.computeEnergies), s.anchors.size());
  for (double t : c.times)
  {
    std::printf(" %.3g", t);
  }
  std::printf("; placement %d tolerance %.3g articulation %d; second target %d\n", int(g.placement),
    s.tolerance, int(g.detectArticulation), int(c.secondTarget));
  std::fflush(stdout);
}
} // namespace

int main(int argc, char** argv)
{
  const long cases = argc > 1 ? std::atol(argv[1]) : 300;
  const unsigned long long seed = argc > 2 ? std::strtoull(argv[2], nullptr, 10) : 1;
  const long first = argc > 3 ? std::atol(argv[3]) : 0;
  installHangAlarm("FuzzCore");
  const bool verbose = std::getenv("FUZZCORE_VERBOSE") != nullptr;
  int failures = 0;
  long built = 0, okFrames = 0, repeated = 0;
  double slowest = 0.0;
  long slowestCase = -1;
  const auto start = std::chrono::steady_clock::now();
  for (long i = first; i < first + cases; ++i)
  {
    startCase(i);
    Rng rng = caseStream(seed, i);
    const Case c = makeCase(rng);
    const Case copy = c;
    if (verbose)
    {
      describe(i, c);
    }
    const auto t0 = std::chrono::steady_clock::now();
    Outcome out;
    std::string error = runCase(c, out);
    const double seconds = std::chrono::duration<double>(std::chrono::steady_clock::now() - t0).count();
    if (seconds > slowest)
    {
      slowest = seconds;
      slowestCase = i;
    }
    if (error.empty() &&
      (!sameBits(c.source, copy.source) || !sameBits(c.target, copy.target) ||
        !sameBits(c.geometry.areas, copy.geometry.areas) || c.geometry.triangles != copy.geometry.triangles))
    {
      error = "an input was modified";
    }
    // Every tenth case runs again: the same calls must give the same statuses and bit-identical frames.
    if (error.empty() && i % 10 == 0)
    {
      Outcome again;
      error = runCase(c, again);
      if (error.empty() && (again.log != out.log || !sameBits(again.frameBits, out.frameBits)))
      {
        error = "a repeated run differs: " + out.log + " vs " + again.log;
      }
      ++repeated;
    }
    endCase();
    built += out.built ? 1 : 0;
    okFrames += out.okFrames;
    if (!error.empty())
    {
      ++failures;
      std::printf("FAIL case %ld (n = %zu, K = %d, nodes = %zu): %s [%s]\n", i, c.source.size() / 3,
        c.geometry.neighborhoodSize, c.geometry.numberOfNodes, error.c_str(), out.log.c_str());
    }
    if ((i - first + 1) % 1000 == 0)
    {
      std::printf("... %ld cases, %d failures\n", i - first + 1, failures);
      std::fflush(stdout);
    }
  }
  const double total = std::chrono::duration<double>(std::chrono::steady_clock::now() - start).count();
  std::printf("FuzzCore: %ld cases (seed %llu, from %ld): %ld plans built, %ld ok frames, %ld repeated; "
              "%d failures; slowest case %ld took %.2f s; total %.1f s\n",
    cases, seed, first, built, okFrames, repeated, failures, slowestCase, slowest, total);
  return failures == 0 ? 0 : 1;
}
