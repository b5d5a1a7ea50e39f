// The fine level alone (Core/Morph/FineLevel.h) on frames given from outside, so that its own floor can be
// told from the shell's: Benchmarks/fine_level_floor.py feeds it ARAP-c's frames and the shell's.
//
//   FineLevelBench N SOURCE TARGET [--triangles FILE] [T FRAME OUT]...
//
// SOURCE, TARGET, FRAME: N x 3 doubles, raw, in point order; FILE: 3 point ids per triangle, raw 32-bit
// unsigned (the triangle term; without it the level of a point cloud); each FRAME at its T is refined
// (the placed frame, as the filter's output is: no placement turn) and written to OUT. Prints the set-up
// and refine times.
#include "Morph/FineLevel.h"

#include <chrono>
#include <cstdint>
#include <cstdio>
#include <string>
#include <vector>

using namespace pointmorph;

namespace
{
bool readPointsFile(const char* path, std::size_t n, Points& out)
{
  std::vector<double> xyz(3 * n);
  FILE* f = std::fopen(path, "rb");
  const bool ok = f && std::fread(xyz.data(), sizeof(double), xyz.size(), f) == xyz.size();
  if (f)
  {
    std::fclose(f);
  }
  out.resize(n);
  for (std::size_t i = 0; ok && i < n; ++i)
  {
    out[i] = Eigen::Vector3d(xyz[3 * i], xyz[3 * i + 1], xyz[3 * i + 2]);
  }
  return ok;
}
} // namespace

int main(int argc, char** argv)
{
  std::vector<std::uint32_t> triangles;
  int first = 4;
  if (argc > 5 && std::string(argv[4]) == "--triangles")
  {
    FILE* f = std::fopen(argv[5], "rb");
    std::uint32_t id;
    while (f && std::fread(&id, sizeof id, 1, f) == 1)
    {
      triangles.push_back(id);
    }
    if (f)
    {
      std::fclose(f);
    }
    first = 6;
  }
  if (argc < 4 || (argc - first) % 3 != 0)
  {
    std::fprintf(stderr, "usage: FineLevelBench N SOURCE TARGET [--triangles FILE] [T FRAME OUT]...\n");
    return 2;
  }
  const std::size_t n = std::stoul(argv[1]);
  Points source, target;
  if (!readPointsFile(argv[2], n, source) || !readPointsFile(argv[3], n, target))
  {
    std::fprintf(stderr, "cannot read %zu points from %s or %s\n", n, argv[2], argv[3]);
    return 1;
  }
  using Clock = std::chrono::steady_clock;
  const auto start = Clock::now();
  FineLevel level;
  if (Status s = level.build(source, target, {}, triangles); !s)
  {
    std::fprintf(stderr, "FineLevel::build: %s\n", s.message.c_str());
    return 1;
  }
  const auto built = Clock::now();
  for (int a = first; a + 2 < argc; a += 3)
  {
    Points y;
    if (!readPointsFile(argv[a + 1], n, y))
    {
      std::fprintf(stderr, "cannot read %s\n", argv[a + 1]);
      return 1;
    }
    level.refine(std::stod(argv[a]), y);
    FILE* f = std::fopen(argv[a + 2], "wb");
    for (const Eigen::Vector3d& p : y)
    {
      std::fwrite(p.data(), sizeof(double), 3, f);
    }
    std::fclose(f);
  }
  const auto done = Clock::now();
  std::printf("build %.3f s, refine %.3f s\n", std::chrono::duration<double>(built - start).count(),
    std::chrono::duration<double>(done - built).count());
  return 0;
}
