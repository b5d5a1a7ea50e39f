#include "FuzzInputs.h"
#include "Shapes.h"

#include <algorithm>
#include <cmath>
#include <csignal>
#include <cstdio>
#include <cstdlib>
#include <cstring>
#include <limits>
#include <unistd.h>

namespace pointmorph
{
namespace fuzz
{
namespace
{
volatile std::sig_atomic_t currentCase = -1;
const char* driverName = "fuzz";

void onAlarm(int)
{
  char msg[128];
  const int len = std::snprintf(
    msg, sizeof msg, "%s: case %d hangs (> %u s)\n", driverName, int(currentCase), hangSeconds());
  if (len > 0)
  {
    const ssize_t ignored = write(2, msg, std::size_t(len));
    (void)ignored;
  }
  std::_Exit(3);
}
} // namespace

unsigned hangSeconds()
{
  static const unsigned seconds = [] {
    const char* given = std::getenv("FUZZ_HANG_SECONDS");
    const long value = given ? std::atol(given) : 0;
    return value > 0 ? unsigned(value) : 120u;
  }();
  return seconds;
}

void installHangAlarm(const char* driver)
{
  driverName = driver;
  std::signal(SIGALRM, onAlarm);
}

void startCase(long i)
{
  currentCase = int(i);
  alarm(hangSeconds());
}

void endCase()
{
  alarm(0);
}

Rng caseStream(unsigned long long seed, long i)
{
  return Rng(seed * 0x9E3779B97F4A7C15ULL + std::uint64_t(i));
}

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

namespace
{
/// The points of p (xyz interleaved) in a random order (Fisher-Yates).
void shufflePoints(Rng& r, std::vector<double>& p)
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
} // namespace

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
  if (chance(r, 0.3))
  {
    shufflePoints(r, p);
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
  switch (integer(r, 0, 10))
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
    case 9: // articulated: the far part turns rigidly about a joint, blended over a tenth of the size
    {
      const double a = uniform(r, -Pi, Pi);
      double mid = 0.0;
      for (std::size_t i = 0; i < n; ++i)
      {
        mid += s[3 * i] / double(n);
      }
      const double band = 0.05 * diag;
      for (std::size_t i = 0; i < n; ++i)
      {
        const double u = std::clamp((s[3 * i] - mid + band) / (2.0 * band), 0.0, 1.0);
        const double b = a * u * u * (3.0 - 2.0 * u), x = s[3 * i] - mid, y = s[3 * i + 1];
        t[3 * i] = mid + std::cos(b) * x - std::sin(b) * y;
        t[3 * i + 1] = std::sin(b) * x + std::cos(b) * y;
      }
      break;
    }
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

std::vector<double> makeSurface(Rng& r, int points)
{
  const int n = std::max(points, 24);
  std::vector<double> p;
  switch (integer(r, 0, 3))
  {
    case 0:
    {
      const double radius = uniform(r, 0.2, 5.0);
      p = shapes::sphere(radius, radius * std::sqrt(4 * Pi / n));
      break;
    }
    case 1:
    {
      const int nu = integer(r, 6, 20), nv = std::max(4, n / nu);
      p = shapes::torus(1.0, uniform(r, 0.15, 0.6), nu, nv).points;
      break;
    }
    case 2:
    {
      const int ny = integer(r, 3, 10), nx = std::max(3, n / ny);
      p = shapes::barGrid(nx, ny, uniform(r, 0.5, 4.0), uniform(r, 0.1, 1.0)).points;
      break;
    }
    default:
    {
      const double radius = uniform(r, 0.2, 1.0), height = uniform(r, 0.5, 2.0);
      p = shapes::cylinder(radius, height, std::sqrt(2 * Pi * radius * height / n));
      break;
    }
  }
  if (p.size() > 3 * std::size_t(2 * n))
  {
    p.resize(3 * std::size_t(2 * n)); // a part of the surface, still a surface
  }
  if (chance(r, 0.3))
  {
    shufflePoints(r, p);
  }
  return p;
}

std::vector<double> makeValidTarget(Rng& r, const std::vector<double>& s)
{
  for (int attempt = 0; attempt < 8; ++attempt)
  {
    std::vector<double> t = makeTarget(r, s);
    // Not the collapsed (kind 4), random (5) or wrong-size / NaN (7, 8) kinds.
    if (t.size() == s.size() && allFinite(t) && !sameBits(t, s))
    {
      return t;
    }
  }
  return s;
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

} // namespace fuzz
} // namespace pointmorph
