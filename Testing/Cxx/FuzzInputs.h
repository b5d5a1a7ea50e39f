// Random inputs shared by the fuzz drivers (FuzzCore: the morph; FuzzRegistration: the correspondence):
// point sets, targets, special doubles, the hang alarm and the checks every driver makes.
#pragma once

#include <cstdint>
#include <random>
#include <vector>

namespace pointmorph
{
namespace fuzz
{
constexpr double Pi = 3.14159265358979323846;

using Rng = std::mt19937_64;

/// The random stream of case i of a run with the given seed: each case reproduces alone.
Rng caseStream(unsigned long long seed, long i);

double uniform(Rng& r, double lo, double hi);
int integer(Rng& r, int lo, int hi);
bool chance(Rng& r, double p);
double logUniform(Rng& r, double lo, double hi);
/// A random "special" double: zero, negative, NaN, Inf, huge, tiny or the ordinary value.
double wild(Rng& r, double ordinary);

/// Surfaces and the degenerate configurations Core must reject or survive (3n doubles, n <= 420; may
/// have a length that is not a multiple of 3, NaN, duplicates, huge or tiny coordinates).
std::vector<double> makeSource(Rng& r);
/// A well-formed surface of `points` points or about that many (a sphere, a torus, a bar or a cylinder of
/// random proportions, maybe shuffled): the cases that get past validation into the solvers.
std::vector<double> makeSurface(Rng& r, int points);
/// A deformation of s by index that keeps it valid (rigid, bent, slightly noisy, articulated, twisted or
/// scaled): makeTarget without its invalid kinds.
std::vector<double> makeValidTarget(Rng& r, const std::vector<double>& s);
/// A deformation of s by index: identical, rigid, bent, noisy, collapsed, random, scaled or mirrored,
/// of the wrong size, with a NaN, articulated at a joint, or twisted.
std::vector<double> makeTarget(Rng& r, const std::vector<double>& s);

bool allFinite(const std::vector<double>& v);
bool sameBits(const std::vector<double>& a, const std::vector<double>& b);

/// SIGALRM after hangSeconds() reports "<driver>: case i hangs" and exits with 3.
/// 120 s, or FUZZ_HANG_SECONDS: the sanitizers slow a case about tenfold, and a loaded machine more (the
/// slowest case of the 300 of seed 1 takes 0.9 s plain, 29 s under ASan + UBSan beside another run).
unsigned hangSeconds();
void installHangAlarm(const char* driver);
void startCase(long i); ///< arms the alarm for case i
void endCase();         ///< disarms it
} // namespace fuzz
} // namespace pointmorph
