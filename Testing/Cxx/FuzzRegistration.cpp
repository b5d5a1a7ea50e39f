// Seeded random fuzz driver for Core's correspondence (registerSurfaces, the Point Correspondence
// filter's core): random and degenerate sources and targets (same points deformed, resampled and shuffled,
// unrelated, tiny, turned by random rotations and scaled), normals of every kind (none, right, wrong
// length, zero, non-finite), landmarks in and out of range, repeated or negative, the rigid and spectral
// starts, the isometric pass, options at and beyond their bounds, and aborts from the progress callback.
// Every call must return ok or an error with a message, every ok result must be finite, of the right
// sizes and in range, the inputs must come back unmodified, and a repeated run must be bit-identical.
//
// Usage: FuzzRegistration [cases=300] [seed=1] [first=0]
//   Case i uses the random stream seeded with (seed, i): `FuzzRegistration 1 <seed> <i>` reproduces it.
// The short run is the ctest entry Core.FuzzRegistration; .ci/sanitized-fuzz runs it under
// POINTMORPH_SANITIZE; the long run as for FuzzCore (FuzzCore.cpp).
#include "FuzzInputs.h"
#include "Registration.h"
#include "Shapes.h"

#include <Eigen/Geometry>

#include <algorithm>
#include <chrono>
#include <cmath>
#include <cstdio>
#include <cstdlib>
#include <string>

using namespace pointmorph;
using namespace pointmorph::fuzz;

namespace
{
struct Case
{
  std::vector<double> source, target, sourceNormals, targetNormals;
  RegistrationOptions options;
  long abortAfter = -1; // the progress callback returns false at this call (-1: never)
};

// Registration is the heavier stage (a shell per stiffness stage): keep the sets small.
constexpr std::size_t MaxPoints = 160;

std::vector<double> capped(std::vector<double> p)
{
  if (p.size() > 3 * MaxPoints)
  {
    p.resize(3 * MaxPoints);
  }
  return p;
}

std::vector<double> turned(Rng& r, const std::vector<double>& p)
{
  const Eigen::Quaterniond q =
    Eigen::Quaterniond(uniform(r, -1, 1), uniform(r, -1, 1), uniform(r, -1, 1), uniform(r, -1, 1))
      .normalized();
  const double scale = chance(r, 0.3) ? logUniform(r, -1, 1) : 1.0;
  const Eigen::Vector3d shift(uniform(r, -5, 5), uniform(r, -5, 5), uniform(r, -5, 5));
  std::vector<double> out = p;
  for (std::size_t i = 0; i + 2 < p.size(); i += 3)
  {
    const Eigen::Vector3d y = scale * (q * Eigen::Vector3d(p[i], p[i + 1], p[i + 2])) + shift;
    out[i] = y(0);
    out[i + 1] = y(1);
    out[i + 2] = y(2);
  }
  return out;
}

std::vector<double> makeNormals(Rng& r, std::size_t values, bool valid)
{
  std::vector<double> n;
  switch (valid ? 4 * integer(r, 0, 1) : integer(r, 0, 5))
  {
    case 0:
    case 1: // none
      return n;
    case 2: // wrong length
      n.assign(std::size_t(std::max(0, int(values) + 3 * integer(r, -2, 2) + integer(r, 0, 2))), 0.3);
      return n;
    case 3: // zero, maybe with a NaN
      n.assign(values, 0.0);
      if (!n.empty() && chance(r, 0.5))
      {
        n[std::size_t(integer(r, 0, int(n.size()) - 1))] = std::nan("");
      }
      return n;
    default: // random directions, not unit
      n.resize(values);
      for (double& v : n)
      {
        v = uniform(r, -2, 2);
      }
      return n;
  }
}

Case makeCase(Rng& r)
{
  Case c;
  // Half the cases well formed (a surface, a valid deformation, valid normals and options), so that they
  // reach the rigid, non-rigid, spectral and fold stages; the other half from the degenerate generators.
  const bool clean = chance(r, 0.5);
  c.source = capped(clean ? makeSurface(r, integer(r, 40, int(MaxPoints))) : makeSource(r));
  const std::size_t n = c.source.size() / 3;
  switch (clean ? integer(r, 0, 2) : integer(r, 0, 5))
  {
    case 0:
    case 1: // the same points deformed (by index)
      c.target = clean ? makeValidTarget(r, c.source) : makeTarget(r, c.source);
      break;
    case 2: // deformed, then shuffled and thinned or thickened
    {
      std::vector<double> t = clean ? makeValidTarget(r, c.source) : makeTarget(r, c.source);
      const std::size_t m = t.size() / 3;
      std::vector<double> out;
      const int count = m == 0 ? 0 : integer(r, std::max(int(m / 2), clean ? 24 : 0), int(3 * m / 2) + 1);
      for (int i = 0; i < count; ++i)
      {
        const std::size_t k = std::size_t(integer(r, 0, int(m) - 1));
        out.insert(out.end(), { t[3 * k], t[3 * k + 1], t[3 * k + 2] });
      }
      c.target = capped(out);
      break;
    }
    case 3: // an unrelated shape
      c.target = capped(makeSource(r));
      break;
    case 4: // a few points
      c.target.resize(std::size_t(3 * integer(r, 0, 20)));
      for (double& v : c.target)
      {
        v = uniform(r, -1, 1);
      }
      break;
    default: // the source itself
      c.target = c.source;
      break;
  }
  if (chance(r, 0.4))
  {
    c.target = turned(r, c.target);
  }
  const std::size_t m = c.target.size() / 3;
  c.sourceNormals = makeNormals(r, c.source.size(), clean);
  c.targetNormals = makeNormals(r, c.target.size(), clean);
  RegistrationOptions& o = c.options;
  // Landmarks: none mostly; else ids in range, out of range, negative or repeated.
  if (chance(r, 0.3))
  {
    const int k = integer(r, 1, 8);
    for (int i = 0; i < k; ++i)
    {
      long long a = n > 0 ? integer(r, 0, int(n) - 1) : 0, b = m > 0 ? integer(r, 0, int(m) - 1) : 0;
      if (!clean && chance(r, 0.1))
      {
        a = chance(r, 0.5) ? -1 : (long long)(n) + integer(r, 0, 3);
      }
      if (!clean && chance(r, 0.1))
      {
        b = chance(r, 0.5) ? -7 : (long long)(m) + integer(r, 0, 3);
      }
      o.landmarks.emplace_back(a, b);
    }
    if (chance(r, 0.1))
    {
      o.landmarks.push_back(o.landmarks.front()); // repeated
    }
  }
  o.numberOfNodes =
    chance(r, 0.5) ? 0 : std::size_t(clean ? integer(r, 30, int(n)) : integer(r, 0, int(n) + 10));
  const double bad = clean ? 0.0 : 0.05; // chance of an option out of its range
  o.stiffnessStages = chance(r, bad) ? integer(r, -1, 0) : integer(r, 1, 3);
  o.poseStiffnessStages = chance(r, bad) ? integer(r, -1, 0) : integer(r, 1, 3);
  o.iterationsPerStage = chance(r, bad) ? integer(r, -1, 0) : integer(r, 1, 2);
  o.rigidIterations = chance(r, bad) ? -1 : integer(r, 0, 8);
  o.settleStages = chance(r, bad) ? -1 : integer(r, 0, 2);
  o.untangleIterations = chance(r, bad) ? -1 : integer(r, 0, 4);
  o.reachStages = chance(r, bad) ? -1 : integer(r, 0, 2);
  if (!clean && chance(r, 0.1))
  {
    o.stiffnessStart = wild(r, 1.0);
    o.stiffnessEnd = wild(r, 1e-4);
  }
  if (!clean && chance(r, 0.1))
  {
    o.thickness = wild(r, 0.05);
    o.pointToPoint = wild(r, 0.1);
    o.landmarkWeight = wild(r, 0.05);
  }
  if (!clean && chance(r, 0.1))
  {
    o.rejectAngle = chance(r, 0.5) ? wild(r, 60.0) : uniform(r, -10, 200);
    o.rejectDistance = wild(r, 3.0);
    o.coverageRadius = wild(r, 0.02);
  }
  o.scaleFromArea = chance(r, 0.2);
  o.isometric = chance(r, 0.2);
  o.skipRigidStart = chance(r, 0.1);
  o.mirrorMap = chance(r, 0.15);
  o.intrinsicStart = chance(r, 0.7);
  o.globalCandidates = chance(r, bad) ? integer(r, -1, 0) : integer(r, 1, 4);
  if (chance(r, 0.2))
  {
    o.spectralStart = true;
    o.spectralSize = chance(r, bad) ? integer(r, -1, 2) : integer(r, 4, 24);
    o.spectralStartSize = chance(r, bad) ? 0 : integer(r, 1, 8);
    o.spectralStep = chance(r, bad) ? 0 : integer(r, 1, 4);
    o.spectralSamples = std::size_t(chance(r, bad) ? integer(r, 0, 16) : integer(r, 16, 200));
    o.guideWeight = chance(r, bad) ? wild(r, 1.0) : 1.0;
  }
  if (chance(r, 0.1))
  {
    c.abortAfter = integer(r, 0, 30);
  }
  return c;
}

std::string runCase(const Case& c, std::string& log, std::vector<double>& bits)
{
  const std::size_t n = c.source.size() / 3, m = c.target.size() / 3;
  long calls = 0;
  const ProgressCallback progress = [&](double fraction, const char*) {
    if (!(fraction >= 0.0 && fraction <= 1.0))
    {
      log += "bad-fraction ";
    }
    return c.abortAfter < 0 || calls++ < c.abortAfter;
  };
  RegistrationResult r;
  const Status st =
    registerSurfaces(c.source, c.sourceNormals, c.target, c.targetNormals, c.options, r, progress);
  log += st.ok() ? "ok " : "err:" + st.message + " ";
  if (log.find("bad-fraction") != std::string::npos)
  {
    return "progress fraction outside [0, 1]";
  }
  if (!st.ok())
  {
    if (st.message.empty())
    {
      return "an error without a message";
    }
    if (c.abortAfter < 0 && st.code == Status::Code::Cancelled)
    {
      return "cancelled without an abort";
    }
    return {};
  }
  if (c.abortAfter >= 0 && calls > c.abortAfter)
  {
    return "ok after the progress callback asked to abort";
  }
  if (r.positions.size() != 3 * n || !allFinite(r.positions))
  {
    return "positions: wrong size or not finite on an ok status";
  }
  if (r.targetDistance.size() != n || !allFinite(r.targetDistance) || r.nearestTargetId.size() != n)
  {
    return "targetDistance / nearestTargetId: wrong size or not finite";
  }
  for (long long id : r.nearestTargetId)
  {
    if (id < 0 || std::size_t(id) >= m)
    {
      return "nearestTargetId out of range";
    }
  }
  if (!std::isfinite(r.meanResidual) || !(r.targetCoverage >= 0.0 && r.targetCoverage <= 1.0) ||
    !std::isfinite(r.meanTargetToOutput) || !std::isfinite(r.scale) || !r.rotation.allFinite() ||
    r.foldedPoints > n)
  {
    return "summary figures not finite or out of range";
  }
  for (const auto& [i, j] : r.spectralMap)
  {
    if (i >= n || j >= m)
    {
      return "spectral pair out of range";
    }
  }
  bits = r.positions;
  return {};
}
} // namespace

int main(int argc, char** argv)
{
  const long cases = argc > 1 ? std::atol(argv[1]) : 300;
  const unsigned long long seed = argc > 2 ? std::strtoull(argv[2], nullptr, 10) : 1;
  const long first = argc > 3 ? std::atol(argv[3]) : 0;
  installHangAlarm("FuzzRegistration");
  const bool verbose = std::getenv("FUZZ_VERBOSE") != nullptr;
  int failures = 0;
  long ok = 0, repeated = 0;
  double slowest = 0.0;
  long slowestCase = -1;
  const auto start = std::chrono::steady_clock::now();
  for (long i = first; i < first + cases; ++i)
  {
    startCase(i);
    Rng rng = caseStream(seed, i);
    const Case c = makeCase(rng);
    const Case copy = c;
    const auto t0 = std::chrono::steady_clock::now();
    std::string log;
    std::vector<double> bits;
    std::string error = runCase(c, log, bits);
    const double seconds = std::chrono::duration<double>(std::chrono::steady_clock::now() - t0).count();
    if (seconds > slowest)
    {
      slowest = seconds;
      slowestCase = i;
    }
    if (error.empty() &&
      (!sameBits(c.source, copy.source) || !sameBits(c.target, copy.target) ||
        !sameBits(c.sourceNormals, copy.sourceNormals) || !sameBits(c.targetNormals, copy.targetNormals)))
    {
      error = "an input was modified";
    }
    if (error.empty() && i % 10 == 0)
    {
      std::string again;
      std::vector<double> bitsAgain;
      error = runCase(c, again, bitsAgain);
      if (error.empty() && (again != log || !sameBits(bits, bitsAgain)))
      {
        error = "a repeated run differs: " + log + " vs " + again;
      }
      ++repeated;
    }
    endCase();
    ok += log.rfind("ok", 0) == 0 ? 1 : 0;
    if (verbose)
    {
      std::printf("case %ld: n %zu, m %zu: %s\n", i, c.source.size() / 3, c.target.size() / 3, log.c_str());
    }
    if (!error.empty())
    {
      ++failures;
      std::printf("FAIL case %ld (n = %zu, m = %zu): %s [%s]\n", i, c.source.size() / 3, c.target.size() / 3,
        error.c_str(), log.c_str());
    }
    if ((i - first + 1) % 1000 == 0)
    {
      std::printf("... %ld cases, %d failures\n", i - first + 1, failures);
      std::fflush(stdout);
    }
  }
  const double total = std::chrono::duration<double>(std::chrono::steady_clock::now() - start).count();
  std::printf("FuzzRegistration: %ld cases (seed %llu, from %ld): %ld registered, %ld repeated; %d failures; "
              "slowest case %ld took %.2f s; total %.1f s\n",
    cases, seed, first, ok, repeated, failures, slowestCase, slowest, total);
  return failures == 0 ? 0 : 1;
}
