// Seeded random fuzz driver for Core (issue 5): random point sets and random parameters through
// build(), setSolverOptions(), setTarget(), frame(t) and stepState(k). It must never crash or hang, every
// call must return either ok or an error with a message, every ok frame must be finite and of the right
// size, the inputs must come back unmodified, and a repeated run of a case must be bit-identical.
//
// Usage: FuzzCore [cases=300] [seed=1] [first=0]
//   Case i uses the random stream seeded with (seed, i), so a failure reported as "case i" reproduces
//   alone with `FuzzCore 1 <seed> <i>`.
//
// The short run (300 cases) is the ctest entry Core.FuzzCore. The long run under the sanitizers:
//   cmake -S . -B /tmp/pm-asan -DPOINTMORPH_BUILD_PLUGIN=OFF -DCMAKE_BUILD_TYPE=RelWithDebInfo \
//     -DPOINTMORPH_SANITIZE=ON
//   cmake --build /tmp/pm-asan -j2 --target FuzzCore
//   POINTMORPH_THREADS=2 /tmp/pm-asan/Testing/Cxx/FuzzCore 10000 1
// (or two processes on disjoint ranges: `FuzzCore 5000 1 0` and `FuzzCore 5000 1 5000`; about 4 + 11 min on
// 2 shared cores)
// (POINTMORPH_SANITIZE adds -fsanitize=address,undefined -fno-sanitize-recover=all to everything, so any
// finding aborts with a report and a non-zero exit code.)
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

namespace
{
constexpr double Pi = 3.14159265358979323846;

// A case that runs longer than this is reported as a hang (SIGALRM), with its index.
constexpr unsigned HangSeconds = 120;
volatile std::sig_atomic_t currentCase = -1;

void onAlarm(int)
{
  char msg[96];
  const int len =
    std::snprintf(msg, sizeof msg, "FuzzCore: case %d hangs (> %u s)\n", int(currentCase), HangSeconds);
  if (len > 0)
  {
    const ssize_t ignored = write(2, msg, std::size_t(len));
    (void)ignored;
  }
  std::_Exit(3);
}

using Rng = std::mt19937_64;

double uniform(Rng& r, double lo, double hi)
{
  return std::uniform_real_distribution<double>(lo, hi)(r);
}
int integer(Rng& r, int lo, int hi)
{
  return std::uniform_int_distribution<int>(lo, hi)(r);
}
bool chance(Rng& r, double p)
{
  return uniform(r, 0.0, 1.0) < p;
}
double logUniform(Rng& r, double lo, double hi)
{
  return std::pow(10.0, uniform(r, lo, hi));
}

// A random "special" double: zero, negative, NaN, Inf, huge, tiny or an ordinary value.
double wild(Rng& r, double ordinary)
{
  switch (integer(r, 0, 9))
  {
    case 0:
      return 0.0;
    case 1:
      return -ordinary;
    case 2:
      return std::numeric_limits<double>::quiet_NaN();
    case 3:
      return std::numeric_limits<double>::infinity();
    case 4:
      return 1e300;
    case 5:
      return 1e-300;
    default:
      return ordinary;
  }
}

struct Case
{
  std::vector<double> source, target;
  GeometryOptions geometry;
  SolverOptions solver;
  std::vector<double> times;
  std::vector<int> steps;
  bool secondTarget = false;
  std::vector<double> target2;
};

// Base point sets: surfaces and the degenerate configurations Core must reject or survive.
std::vector<double> makeSource(Rng& r)
{
  // Sizes 0..400, mostly small so that 10^4 cases under the sanitizers stay within an hour or two.
  const int n = chance(r, 0.25) ? integer(r, 0, 400) : integer(r, 0, 120);
  std::vector<double> p;
  const int kind = integer(r, 0, 11);
  auto push = [&](double x, double y, double z) { p.insert(p.end(), { x, y, z }); };
  switch (kind)
  {
    case 0: // grid of random aspect (may be 1, 2 or 3 points wide)
    {
      const int ny = chance(r, 0.4) ? integer(r, 1, 3) : integer(r, 2, 20);
      const int nx = std::max(1, n / std::max(ny, 1));
      p =
        shapes::barGrid(std::max(nx, 2), std::max(ny, 2), uniform(r, 0.1, 3.0), uniform(r, 0.01, 1.0)).points;
      if (ny == 1)
      {
        p.resize(p.size() / 2); // one row only: a line
      }
      break;
    }
    case 1: // random points in a plane
      for (int i = 0; i < n; ++i)
      {
        push(uniform(r, -1, 1), uniform(r, -1, 1), 0.0);
      }
      break;
    case 2: // random points in a cube (not a surface)
      for (int i = 0; i < n; ++i)
      {
        push(uniform(r, -1, 1), uniform(r, -1, 1), uniform(r, -1, 1));
      }
      break;
    case 3: // points on a line, maybe with a tiny transverse jitter
    {
      const double jitter = chance(r, 0.5) ? 0.0 : logUniform(r, -14, -3);
      for (int i = 0; i < n; ++i)
      {
        const double s = uniform(r, -1, 1);
        push(s, 2 * s + jitter * uniform(r, -1, 1), -s + jitter * uniform(r, -1, 1));
      }
      break;
    }
    case 4: // all points coincide (or nearly)
    {
      const double eps = chance(r, 0.5) ? 0.0 : logUniform(r, -15, -8);
      for (int i = 0; i < n; ++i)
      {
        push(1 + eps * uniform(r, -1, 1), 2 + eps * uniform(r, -1, 1), 3 + eps * uniform(r, -1, 1));
      }
      break;
    }
    case 5: // sphere
      p = shapes::sphere(1.0, std::sqrt(4 * Pi / std::max(n, 1)));
      break;
    case 6: // two separate patches
      for (int i = 0; i < n; ++i)
      {
        const double off = (i % 2) ? 100.0 : 0.0;
        push(off + uniform(r, 0, 1), uniform(r, 0, 1), 0.01 * uniform(r, -1, 1));
      }
      break;
    case 7: // cylinder
      p = shapes::cylinder(uniform(r, 0.1, 1.0), uniform(r, 0.1, 2.0), uniform(r, 0.05, 0.3));
      break;
    case 8: // density varying strongly across a plane
      for (int i = 0; i < n; ++i)
      {
        const double u = uniform(r, 0, 1);
        push(std::pow(u, 4.0), uniform(r, 0, 1), 0.0);
      }
      break;
    case 9: // a few distinct points, each repeated many times
    {
      const int distinct = integer(r, 1, 30);
      std::vector<double> base;
      for (int i = 0; i < distinct; ++i)
      {
        base.insert(base.end(), { uniform(r, -1, 1), uniform(r, -1, 1), 0.1 * uniform(r, -1, 1) });
      }
      for (int i = 0; i < n; ++i)
      {
        const int k = integer(r, 0, distinct - 1);
        push(base[3 * k], base[3 * k + 1], base[3 * k + 2]);
      }
      break;
    }
    case 10: // torus
      p = shapes::torus(1.0, uniform(r, 0.05, 0.5), integer(r, 3, 30), integer(r, 3, 14)).points;
      break;
    default: // wrong length or tiny
      for (int i = 0; i < integer(r, 0, 10); ++i)
      {
        p.push_back(uniform(r, -1, 1));
      }
      break;
  }
  if (p.size() > 3 * 400)
  {
    p.resize(3 * 400);
  }
  const std::size_t m = p.size() / 3;
  // Modifiers.
  if (m > 0 && chance(r, 0.25)) // exact duplicates
  {
    const int d = integer(r, 1, int(m));
    for (int i = 0; i < d && p.size() < 3 * 420; ++i)
    {
      const std::size_t k = std::size_t(integer(r, 0, int(m) - 1));
      p.insert(p.end(), { p[3 * k], p[3 * k + 1], p[3 * k + 2] });
    }
  }
  if (m > 0 && chance(r, 0.15)) // near duplicates
  {
    const double eps = logUniform(r, -16, -6);
    const int d = integer(r, 1, int(m));
    for (int i = 0; i < d && p.size() < 3 * 420; ++i)
    {
      const std::size_t k = std::size_t(integer(r, 0, int(m) - 1));
      p.insert(p.end(),
        { p[3 * k] + eps * uniform(r, -1, 1), p[3 * k + 1] + eps * uniform(r, -1, 1), p[3 * k + 2] });
    }
  }
  if (chance(r, 0.3)) // scale (tiny or huge coordinates)
  {
    const double s = logUniform(r, -150, 150);
    for (double& v : p)
    {
      v *= s;
    }
  }
  if (chance(r, 0.15)) // far from the origin
  {
    const double o = logUniform(r, 0, 12);
    for (std::size_t i = 0; i < p.size(); ++i)
    {
      p[i] += (i % 3 == 0) ? o : -o;
    }
  }
  if (m > 0 && chance(r, 0.08)) // outlier
  {
    p[std::size_t(integer(r, 0, int(p.size()) - 1))] = logUniform(r, 0, 200);
  }
  if (!p.empty() && chance(r, 0.05)) // NaN / Inf
  {
    p[std::size_t(integer(r, 0, int(p.size()) - 1))] = chance(r, 0.5) ? std::nan("") : -INFINITY;
  }
  if (chance(r, 0.3)) // shuffle the points
  {
    const std::size_t k = p.size() / 3;
    for (std::size_t i = k; i > 1; --i)
    {
      const std::size_t j = std::size_t(integer(r, 0, int(i) - 1));
      for (int c = 0; c < 3; ++c)
      {
        std::swap(p[3 * (i - 1) + std::size_t(c)], p[3 * j + std::size_t(c)]);
      }
    }
  }
  return p;
}

std::vector<double> makeTarget(Rng& r, const std::vector<double>& s)
{
  std::vector<double> t = s;
  const std::size_t n = s.size() / 3;
  double diag = 1.0;
  if (n > 0)
  {
    double lo[3] = { INFINITY, INFINITY, INFINITY }, hi[3] = { -INFINITY, -INFINITY, -INFINITY };
    for (std::size_t i = 0; i < n; ++i)
    {
      for (int c = 0; c < 3; ++c)
      {
        lo[c] = std::min(lo[c], s[3 * i + std::size_t(c)]);
        hi[c] = std::max(hi[c], s[3 * i + std::size_t(c)]);
      }
    }
    diag = std::sqrt((hi[0] - lo[0]) * (hi[0] - lo[0]) + (hi[1] - lo[1]) * (hi[1] - lo[1]) +
      (hi[2] - lo[2]) * (hi[2] - lo[2]));
    if (!std::isfinite(diag) || diag <= 0.0)
    {
      diag = 1.0;
    }
  }
  switch (integer(r, 0, 9))
  {
    case 0: // identical
      break;
    case 1: // rigid motion
    {
      const double a = uniform(r, -Pi, Pi);
      for (std::size_t i = 0; i < n; ++i)
      {
        const double x = s[3 * i], y = s[3 * i + 1];
        t[3 * i] = std::cos(a) * x - std::sin(a) * y + 0.3 * diag;
        t[3 * i + 1] = std::sin(a) * x + std::cos(a) * y;
      }
      break;
    }
    case 2: // bend about y, relative to the size
    {
      const double k = uniform(r, -2 * Pi, 2 * Pi) / diag;
      for (std::size_t i = 0; i < n; ++i)
      {
        const double x = s[3 * i], z = s[3 * i + 2];
        if (std::abs(k) > 0)
        {
          const double R = 1.0 / k - z;
          t[3 * i] = R * std::sin(k * x);
          t[3 * i + 2] = 1.0 / k - R * std::cos(k * x);
        }
      }
      break;
    }
    case 3: // noise
    {
      const double sigma = logUniform(r, -6, 0) * diag;
      std::normal_distribution<double> N(0.0, sigma);
      for (double& v : t)
      {
        v += N(r);
      }
      break;
    }
    case 4: // collapse to a point or a plane
    {
      const bool all = chance(r, 0.5);
      for (std::size_t i = 0; i < n; ++i)
      {
        t[3 * i + 2] = 0.0;
        if (all)
        {
          t[3 * i] = t[3 * i + 1] = 0.0;
        }
      }
      break;
    }
    case 5: // random positions (wrong correspondence)
      for (double& v : t)
      {
        v = uniform(r, -1, 1) * diag;
      }
      break;
    case 6: // anisotropic scale, maybe a mirror
      for (std::size_t i = 0; i < n; ++i)
      {
        t[3 * i] *= chance(r, 0.1) ? -1.0 : 1.5;
        t[3 * i + 1] *= 0.7;
      }
      break;
    case 7: // wrong size
      t.resize(std::size_t(std::max(0, int(t.size()) + 3 * integer(r, -3, 3))), 0.5);
      break;
    case 8: // NaN
      if (!t.empty())
      {
        t[std::size_t(integer(r, 0, int(t.size()) - 1))] = std::nan("");
      }
      break;
    default: // twist about x
    {
      const double a = uniform(r, -2 * Pi, 2 * Pi);
      for (std::size_t i = 0; i < n; ++i)
      {
        const double b = a * s[3 * i] / diag, y = s[3 * i + 1], z = s[3 * i + 2];
        t[3 * i + 1] = std::cos(b) * y - std::sin(b) * z;
        t[3 * i + 2] = std::sin(b) * y + std::cos(b) * z;
      }
      break;
    }
  }
  return t;
}

Case makeCase(Rng& r)
{
  Case c;
  c.source = makeSource(r);
  c.target = makeTarget(r, c.source);
  const std::size_t n = c.source.size() / 3;
  GeometryOptions& g = c.geometry;
  g.neighborhoodSize = chance(r, 0.1) ? integer(r, -2, 8) : integer(r, 6, chance(r, 0.2) ? 40 : 26);
  if (chance(r, 0.4))
  {
    g.numberOfNodes =
      chance(r, 0.2) ? std::size_t(integer(r, 0, 40)) : std::size_t(integer(r, 0, int(n) + 10));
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
  if (chance(r, 0.15))
  {
    c.secondTarget = true;
    c.target2 = makeTarget(r, c.source);
  }
  return c;
}

bool allFinite(const std::vector<double>& v)
{
  for (double x : v)
  {
    if (!std::isfinite(x))
    {
      return false;
    }
  }
  return true;
}

bool sameBits(const std::vector<double>& a, const std::vector<double>& b)
{
  return a.size() == b.size() &&
    (a.empty() || std::memcmp(a.data(), b.data(), a.size() * sizeof(double)) == 0);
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
  if (stats.surfels != n || stats.nodes == 0 || stats.nodes > n || !std::isfinite(stats.diagonal))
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
  std::printf("case %ld: n %zu (%zu values), target %zu values; K %d nodes %zu basis %s cond %.3g areas %zu; "
              "direct %d alpha %.3g beta %.3g E %.3g nu %.3g h %.3g Escale %zu hpp %zu; steps %d its %d "
              "finalIts %d frameIts %d naive %d solver %d detail %d energies %d anchors %zu; times",
    i, c.source.size() / 3, c.source.size(), c.target.size(), g.neighborhoodSize, g.numberOfNodes,
    g.basis == Basis::Linear ? "linear" : "quadratic", g.conditionLimit, g.areas.size(), int(m.direct),
    m.alpha, m.beta, m.youngsModulus, m.poissonRatio, m.thickness, m.youngsModulusScale.size(),
    m.thicknessPerPoint.size(), s.incrementalSteps, s.iterationsPerStep, s.finalIterations, s.frameIterations,
    int(s.update == UpdateRule::NaiveIncrement), int(s.solver), int(s.detailOffsets), int(s.computeEnergies),
    s.anchors.size());
  for (double t : c.times)
  {
    std::printf(" %.3g", t);
  }
  std::printf("; second target %d\n", int(c.secondTarget));
  std::fflush(stdout);
}
} // namespace

int main(int argc, char** argv)
{
  const long cases = argc > 1 ? std::atol(argv[1]) : 300;
  const unsigned long long seed = argc > 2 ? std::strtoull(argv[2], nullptr, 10) : 1;
  const long first = argc > 3 ? std::atol(argv[3]) : 0;
  std::signal(SIGALRM, onAlarm);
  const bool verbose = std::getenv("FUZZCORE_VERBOSE") != nullptr;
  int failures = 0;
  long built = 0, okFrames = 0, repeated = 0;
  double slowest = 0.0;
  long slowestCase = -1;
  const auto start = std::chrono::steady_clock::now();
  for (long i = first; i < first + cases; ++i)
  {
    currentCase = int(i);
    alarm(HangSeconds);
    Rng rng(seed * 0x9E3779B97F4A7C15ULL + std::uint64_t(i));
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
        !sameBits(c.geometry.areas, copy.geometry.areas)))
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
    alarm(0);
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
