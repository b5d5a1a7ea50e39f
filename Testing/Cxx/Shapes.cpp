#include "Shapes.h"

#include <Eigen/Dense>
#include <Eigen/Geometry>

#include <algorithm>
#include <cmath>
#include <cstdlib>
#include <fstream>
#include <map>
#include <random>
#include <set>
#include <sstream>

namespace shapes
{

namespace
{
constexpr double Pi = 3.14159265358979323846;
Eigen::Vector3d at(const Points& p, std::size_t i)
{
  return { p[3 * i], p[3 * i + 1], p[3 * i + 2] };
}

// The quad a b c d (counter-clockwise) as the triangles a b c and a c d.
void addQuad(std::vector<std::array<int, 3>>& triangles, int a, int b, int c, int d)
{
  triangles.push_back({ a, b, c });
  triangles.push_back({ a, c, d });
}
} // namespace

Mesh barGrid(int nx, int ny, double length, double width)
{
  Mesh m;
  for (int j = 0; j < ny; ++j)
  {
    for (int i = 0; i < nx; ++i)
    {
      m.points.push_back(-0.5 * length + length * i / (nx - 1));
      m.points.push_back(-0.5 * width + width * j / (ny - 1));
      m.points.push_back(0.0);
    }
  }
  auto id = [nx](int i, int j) { return j * nx + i; };
  for (int j = 0; j < ny; ++j)
  {
    for (int i = 0; i < nx; ++i)
    {
      if (i + 1 < nx)
      {
        m.edges.emplace_back(id(i, j), id(i + 1, j));
      }
      if (j + 1 < ny)
      {
        m.edges.emplace_back(id(i, j), id(i, j + 1));
      }
      if (i + 1 < nx && j + 1 < ny)
      {
        addQuad(m.triangles, id(i, j), id(i + 1, j), id(i + 1, j + 1), id(i, j + 1));
      }
    }
  }
  return m;
}

Points bendBar(const Points& flat, double k)
{
  Points out(flat.size());
  for (std::size_t i = 0; i < flat.size() / 3; ++i)
  {
    const double s = flat[3 * i], y = flat[3 * i + 1];
    if (std::abs(k) < 1e-14)
    {
      out[3 * i] = s;
      out[3 * i + 1] = y;
      out[3 * i + 2] = 0.0;
      continue;
    }
    const double R = 1.0 / k, a = s * k;
    out[3 * i] = R * std::sin(a);
    out[3 * i + 1] = y;
    out[3 * i + 2] = R * (1.0 - std::cos(a));
  }
  return out;
}

Points stretchX(const Points& flat, double s)
{
  Points out = flat;
  for (std::size_t i = 0; i < flat.size() / 3; ++i)
  {
    out[3 * i] *= s;
  }
  return out;
}

Points twistBar(const Points& flat, double length, double angle)
{
  Points out = flat;
  for (std::size_t i = 0; i < flat.size() / 3; ++i)
  {
    const double x = flat[3 * i], y = flat[3 * i + 1], z = flat[3 * i + 2];
    const double a = angle * (x / length);
    out[3 * i + 1] = std::cos(a) * y - std::sin(a) * z;
    out[3 * i + 2] = std::sin(a) * y + std::cos(a) * z;
  }
  return out;
}

Points sphere(double radius, double spacing)
{
  const int n = std::max(20, int(std::lround(4.0 * Pi * radius * radius / (spacing * spacing))));
  Points out;
  const double golden = Pi * (3.0 - std::sqrt(5.0));
  for (int i = 0; i < n; ++i)
  {
    const double z = 1.0 - 2.0 * (i + 0.5) / n;
    const double r = std::sqrt(1.0 - z * z), a = golden * i;
    out.push_back(radius * r * std::cos(a));
    out.push_back(radius * r * std::sin(a));
    out.push_back(radius * z);
  }
  return out;
}

Points cylinder(double radius, double height, double spacing)
{
  const int nu = std::max(8, int(std::lround(2.0 * Pi * radius / spacing)));
  const int nz = std::max(2, int(std::lround(height / spacing)) + 1);
  Points out;
  for (int j = 0; j < nz; ++j)
  {
    for (int i = 0; i < nu; ++i)
    {
      const double a = 2.0 * Pi * (i + 0.5 * (j % 2)) / nu;
      out.push_back(radius * std::cos(a));
      out.push_back(radius * std::sin(a));
      out.push_back(-0.5 * height + height * j / (nz - 1));
    }
  }
  return out;
}

Mesh torus(double R, double r, int nu, int nv, double squeezeZ)
{
  Mesh m;
  for (int j = 0; j < nv; ++j)
  {
    for (int i = 0; i < nu; ++i)
    {
      const double u = 2.0 * Pi * i / nu, v = 2.0 * Pi * j / nv;
      m.points.push_back((R + r * std::cos(v)) * std::cos(u));
      m.points.push_back((R + r * std::cos(v)) * std::sin(u));
      m.points.push_back(squeezeZ * r * std::sin(v));
    }
  }
  auto id = [nu, nv](int i, int j) { return ((j + nv) % nv) * nu + ((i + nu) % nu); };
  for (int j = 0; j < nv; ++j)
  {
    for (int i = 0; i < nu; ++i)
    {
      addQuad(m.triangles, id(i, j), id(i + 1, j), id(i + 1, j + 1), id(i, j + 1));
    }
  }
  m.edges = edgesOf(m.triangles);
  return m;
}

Mesh cubeSphere(int m)
{
  Mesh mesh;
  std::map<std::array<long long, 3>, int> ids;
  const double axes[6][3][3] = { { { 1, 0, 0 }, { 0, 1, 0 }, { 0, 0, 1 } },
    { { -1, 0, 0 }, { 0, 0, 1 }, { 0, 1, 0 } }, { { 0, 1, 0 }, { 0, 0, 1 }, { 1, 0, 0 } },
    { { 0, -1, 0 }, { 1, 0, 0 }, { 0, 0, 1 } }, { { 0, 0, 1 }, { 1, 0, 0 }, { 0, 1, 0 } },
    { { 0, 0, -1 }, { 0, 1, 0 }, { 1, 0, 0 } } };
  for (const auto& f : axes)
  {
    std::vector<int> grid((m + 1) * (m + 1));
    for (int j = 0; j <= m; ++j)
    {
      for (int i = 0; i <= m; ++i)
      {
        const double a = std::tan(0.25 * Pi * (-1.0 + 2.0 * i / m));
        const double b = std::tan(0.25 * Pi * (-1.0 + 2.0 * j / m));
        double p[3];
        for (int c = 0; c < 3; ++c)
        {
          p[c] = f[0][c] + a * f[1][c] + b * f[2][c];
        }
        const double r = std::sqrt(p[0] * p[0] + p[1] * p[1] + p[2] * p[2]);
        // The cube's edges are shared by two faces: merge their points by position (to 1e-9).
        std::array<long long, 3> key;
        for (int c = 0; c < 3; ++c)
        {
          p[c] /= r;
          key[std::size_t(c)] = std::llround(p[c] * 1e9);
        }
        auto it = ids.find(key);
        if (it == ids.end())
        {
          it = ids.emplace(key, int(mesh.points.size() / 3)).first;
          mesh.points.insert(mesh.points.end(), p, p + 3);
        }
        grid[std::size_t(j * (m + 1) + i)] = it->second;
      }
    }
    auto id = [&](int i, int j) { return grid[std::size_t(j * (m + 1) + i)]; };
    for (int j = 0; j < m; ++j)
    {
      for (int i = 0; i < m; ++i)
      {
        addQuad(mesh.triangles, id(i, j), id(i + 1, j), id(i + 1, j + 1), id(i, j + 1));
      }
    }
  }
  mesh.edges = edgesOf(mesh.triangles);
  return mesh;
}

Points bumpyEllipsoid(const Points& s)
{
  Points out(s.size());
  for (std::size_t i = 0; i < s.size() / 3; ++i)
  {
    const double x = s[3 * i], y = s[3 * i + 1], z = s[3 * i + 2];
    const double bump = 1.0 + 0.12 * std::cos(6.0 * std::atan2(y, x)) * (1.0 - z * z);
    out[3 * i] = bump * x;
    out[3 * i + 1] = bump * y;
    out[3 * i + 2] = 1.6 * z;
  }
  return out;
}

MorphCase barCase(int nx, int ny)
{
  MorphCase c;
  c.source = barGrid(nx, ny, 1.0, 0.1);
  c.barCurvature = Pi / 1.0;
  c.target = bendBar(c.source.points, c.barCurvature);
  return c;
}

Points bendBarEnd(const Points& flat, double start, double k)
{
  Points out = flat;
  for (std::size_t i = 0; i < flat.size() / 3; ++i)
  {
    const double s = flat[3 * i] - start;
    if (s <= 0.0 || std::abs(k) < 1e-14)
    {
      continue;
    }
    out[3 * i] = start + std::sin(s * k) / k;
    out[3 * i + 2] = (1.0 - std::cos(s * k)) / k;
  }
  return out;
}

MorphCase partialBendCase(int nx, int ny)
{
  MorphCase c;
  c.source = barGrid(nx, ny, 1.0, 0.1);
  c.barBendStart = 0.25;
  c.barCurvature = Pi / 0.25;
  c.target = bendBarEnd(c.source.points, c.barBendStart, c.barCurvature);
  return c;
}

MorphCase torusCase(long long n)
{
  // nu : nv = 5 : 2 (R / r = 2.5 keeps the samples about square)
  int nv = std::max(8, int(std::lround(std::sqrt(double(n) / 2.5))));
  for (int d = 0; d < nv / 4; ++d) // prefer an exact count (12000 = 150 x 80)
  {
    if (n % (nv + d) == 0)
    {
      nv += d;
      break;
    }
  }
  const int nu = int(std::lround(double(n) / nv));
  MorphCase c;
  c.source = torus(1.0, 0.4, nu, nv, 1.0);
  c.target = torus(1.0, 0.4, nu, nv, 0.5).points;
  return c;
}

MorphCase sphereCase(int m)
{
  MorphCase c;
  c.source = cubeSphere(m);
  c.target = bumpyEllipsoid(c.source.points);
  return c;
}

bool readObj(const std::string& path, Mesh& mesh)
{
  std::ifstream in(path);
  if (!in)
  {
    return false;
  }
  mesh = Mesh();
  std::string line;
  while (std::getline(in, line))
  {
    std::istringstream ls(line);
    std::string tag;
    ls >> tag;
    if (tag == "v")
    {
      double x, y, z;
      ls >> x >> y >> z;
      mesh.points.insert(mesh.points.end(), { x, y, z });
    }
    else if (tag == "f")
    {
      std::array<int, 3> f{};
      std::string tok;
      for (int k = 0; k < 3 && (ls >> tok); ++k)
      {
        f[k] = std::stoi(tok.substr(0, tok.find('/'))) - 1;
      }
      mesh.triangles.push_back(f);
    }
  }
  mesh.edges = edgesOf(mesh.triangles);
  return !mesh.points.empty();
}

Edges edgesOf(const std::vector<std::array<int, 3>>& triangles)
{
  std::set<std::pair<int, int>> s;
  for (const auto& t : triangles)
  {
    for (int k = 0; k < 3; ++k)
    {
      int a = t[k], b = t[(k + 1) % 3];
      s.insert({ std::min(a, b), std::max(a, b) });
    }
  }
  return Edges(s.begin(), s.end());
}

double diagonal(const Points& p)
{
  Eigen::Vector3d lo = at(p, 0), hi = lo;
  for (std::size_t i = 0; i < p.size() / 3; ++i)
  {
    lo = lo.cwiseMin(at(p, i));
    hi = hi.cwiseMax(at(p, i));
  }
  return (hi - lo).norm();
}

namespace
{
struct Alignment
{
  Eigen::Matrix3d rotation;
  Eigen::Vector3d ca, cb;
};

// Kabsch: the proper rotation R and the centroids with R (a - ca) + cb closest to b.
Alignment alignment(const Points& a, const Points& b)
{
  const std::size_t n = a.size() / 3;
  Eigen::Vector3d ca = Eigen::Vector3d::Zero(), cb = Eigen::Vector3d::Zero();
  for (std::size_t i = 0; i < n; ++i)
  {
    ca += at(a, i);
    cb += at(b, i);
  }
  ca /= double(n);
  cb /= double(n);
  Eigen::Matrix3d H = Eigen::Matrix3d::Zero();
  for (std::size_t i = 0; i < n; ++i)
  {
    H += (at(a, i) - ca) * (at(b, i) - cb).transpose();
  }
  Eigen::JacobiSVD<Eigen::Matrix3d> svd(H, Eigen::ComputeFullU | Eigen::ComputeFullV);
  Eigen::Matrix3d V = svd.matrixV();
  if ((V * svd.matrixU().transpose()).determinant() < 0)
  {
    V.col(2) *= -1;
  }
  return { V * svd.matrixU().transpose(), ca, cb };
}
} // namespace

Eigen::Matrix3d bestRotation(const Points& a, const Points& b)
{
  return alignment(a, b).rotation;
}

double rmsAfterAlignment(const Points& a, const Points& b)
{
  const std::size_t n = a.size() / 3;
  const Alignment m = alignment(a, b);
  const Eigen::Matrix3d& R = m.rotation;
  const Eigen::Vector3d &ca = m.ca, &cb = m.cb;
  double sum = 0.0;
  for (std::size_t i = 0; i < n; ++i)
  {
    sum += (R * (at(a, i) - ca) + cb - at(b, i)).squaredNorm();
  }
  return std::sqrt(sum / double(n));
}

double maxAfterAlignment(const Points& a, const Points& b)
{
  const std::size_t n = a.size() / 3;
  const Alignment m = alignment(a, b);
  double worst = 0.0;
  for (std::size_t i = 0; i < n; ++i)
  {
    worst = std::max(worst, (m.rotation * (at(a, i) - m.ca) + m.cb - at(b, i)).norm());
  }
  return worst;
}

double edgeLengthRms(const Points& a, const Points& ref, const Edges& edges)
{
  double sum = 0.0;
  for (const auto& e : edges)
  {
    const double l = (at(a, e.first) - at(a, e.second)).norm();
    const double l0 = (at(ref, e.first) - at(ref, e.second)).norm();
    sum += std::pow((l - l0) / l0, 2);
  }
  return std::sqrt(sum / double(edges.size()));
}

double edgeLengthDeviation(const Points& a, const Points& p0, const Points& p1, double t, const Edges& edges)
{
  double sum = 0.0;
  for (const auto& e : edges)
  {
    const double l = (at(a, e.first) - at(a, e.second)).norm();
    const double l0 = (at(p0, e.first) - at(p0, e.second)).norm();
    const double l1 = (at(p1, e.first) - at(p1, e.second)).norm();
    const double want = (1.0 - t) * l0 + t * l1;
    sum += std::abs(l - want) / want;
  }
  return sum / double(edges.size());
}

double dihedralDeviation(const Points& a, const Points& p0, const Points& p1, double t, const Mesh& mesh)
{
  std::map<std::pair<int, int>, std::vector<std::size_t>> faces;
  for (std::size_t f = 0; f < mesh.triangles.size(); ++f)
  {
    for (std::size_t k = 0; k < 3; ++k)
    {
      const int u = mesh.triangles[f][k], v = mesh.triangles[f][(k + 1) % 3];
      faces[{ std::min(u, v), std::max(u, v) }].push_back(f);
    }
  }
  const auto normal = [&](const Points& p, std::size_t f) {
    const auto& c = mesh.triangles[f];
    return Eigen::Vector3d((at(p, c[1]) - at(p, c[0])).cross(at(p, c[2]) - at(p, c[0])).normalized());
  };
  constexpr double Pi = 3.14159265358979323846;
  double sum = 0.0;
  std::size_t count = 0;
  for (const auto& [edge, two] : faces)
  {
    if (two.size() != 2)
    {
      continue;
    }
    const auto angle = [&](const Points& p) {
      const Eigen::Vector3d n1 = normal(p, two[0]), n2 = normal(p, two[1]);
      const Eigen::Vector3d d = (at(p, edge.second) - at(p, edge.first)).normalized();
      return std::atan2(n1.cross(n2).dot(d), n1.dot(n2));
    };
    const double a0 = angle(p0);
    double a1 = angle(p1);
    a1 = a0 + std::remainder(a1 - a0, 2.0 * Pi);
    sum += std::abs(std::remainder(angle(a) - ((1.0 - t) * a0 + t * a1), 2.0 * Pi));
    ++count;
  }
  return count ? sum / double(count) : 0.0;
}

std::vector<std::uint32_t> triangleIds(const Mesh& mesh)
{
  std::vector<std::uint32_t> ids;
  for (const auto& c : mesh.triangles)
  {
    ids.insert(ids.end(), { std::uint32_t(c[0]), std::uint32_t(c[1]), std::uint32_t(c[2]) });
  }
  return ids;
}

double signedVolume(const Points& p, const std::vector<std::array<int, 3>>& triangles)
{
  double v = 0.0;
  for (const auto& t : triangles)
  {
    const double* a = &p[3 * std::size_t(t[0])];
    const double* b = &p[3 * std::size_t(t[1])];
    const double* c = &p[3 * std::size_t(t[2])];
    v += a[0] * (b[1] * c[2] - b[2] * c[1]) - a[1] * (b[0] * c[2] - b[2] * c[0]) +
      a[2] * (b[0] * c[1] - b[1] * c[0]);
  }
  return v / 6.0;
}

double inPlaceRms(const Points& a, const Points& b)
{
  double s = 0.0;
  for (std::size_t i = 0; i < a.size(); ++i)
  {
    s += (a[i] - b[i]) * (a[i] - b[i]);
  }
  return std::sqrt(s / double(a.size() / 3));
}

Points addNoise(const Points& p, double sigma, unsigned seed)
{
  std::mt19937 rng(seed);
  std::normal_distribution<double> N(0.0, sigma);
  Points out = p;
  for (double& v : out)
  {
    v += N(rng);
  }
  return out;
}

std::string dataDirectory()
{
  const char* env = std::getenv("POINTMORPH_DATA_DIR");
  return env && *env ? std::string(env) : std::string(POINTMORPH_DATA_DIR);
}

std::string dataPath(const std::string& relative)
{
  return dataDirectory() + "/" + relative;
}

Resampling resampleSurface(const Mesh& mesh, std::size_t count, unsigned seed)
{
  std::vector<double> cumulative;
  double total = 0.0;
  for (const auto& t : mesh.triangles)
  {
    const Eigen::Vector3d a(&mesh.points[3 * std::size_t(t[0])]), b(&mesh.points[3 * std::size_t(t[1])]),
      c(&mesh.points[3 * std::size_t(t[2])]);
    total += 0.5 * (b - a).cross(c - a).norm();
    cumulative.push_back(total);
  }
  std::mt19937 rng(seed);
  std::uniform_real_distribution<double> U(0.0, 1.0);
  Resampling out;
  for (std::size_t k = 0; k < count; ++k)
  {
    const std::size_t f = std::size_t(
      std::lower_bound(cumulative.begin(), cumulative.end(), U(rng) * total) - cumulative.begin());
    const auto& t = mesh.triangles[std::min(f, mesh.triangles.size() - 1)];
    const Eigen::Vector3d a(&mesh.points[3 * std::size_t(t[0])]), b(&mesh.points[3 * std::size_t(t[1])]),
      c(&mesh.points[3 * std::size_t(t[2])]);
    double u = U(rng), v = U(rng);
    if (u + v > 1.0) // fold the square onto the triangle: uniform in area
    {
      u = 1.0 - u;
      v = 1.0 - v;
    }
    const Eigen::Vector3d p = a + u * (b - a) + v * (c - a), n = (b - a).cross(c - a).normalized();
    for (int i = 0; i < 3; ++i)
    {
      out.points.push_back(p[i]);
      out.normals.push_back(n[i]);
    }
  }
  // Drawn triangle by triangle the points would still be in a random order; shuffle anyway so that no
  // order of the draw survives.
  std::vector<std::size_t> order(count);
  for (std::size_t i = 0; i < count; ++i)
  {
    order[i] = i;
  }
  std::shuffle(order.begin(), order.end(), rng);
  Resampling shuffled;
  for (std::size_t i : order)
  {
    for (int c = 0; c < 3; ++c)
    {
      shuffled.points.push_back(out.points[3 * i + std::size_t(c)]);
      shuffled.normals.push_back(out.normals[3 * i + std::size_t(c)]);
    }
  }
  return shuffled;
}

Points rotateAndMove(const Points& p, unsigned seed, const Eigen::Vector3d& shift, Eigen::Matrix3d* rotation)
{
  std::mt19937 rng(seed);
  std::normal_distribution<double> N(0.0, 1.0);
  Eigen::Quaterniond q(N(rng), N(rng), N(rng), N(rng)); // uniform on SO(3) once normalised
  q.normalize();
  const Eigen::Matrix3d R = q.toRotationMatrix();
  if (rotation)
  {
    *rotation = R;
  }
  Points out(p.size());
  for (std::size_t i = 0; i + 2 < p.size(); i += 3)
  {
    const Eigen::Vector3d x = R * Eigen::Vector3d(&p[i]) + shift;
    out[i] = x.x();
    out[i + 1] = x.y();
    out[i + 2] = x.z();
  }
  return out;
}

Points vertexNormals(const Mesh& mesh)
{
  Points n(mesh.points.size(), 0.0);
  for (const auto& t : mesh.triangles)
  {
    const Eigen::Vector3d a(&mesh.points[3 * std::size_t(t[0])]), b(&mesh.points[3 * std::size_t(t[1])]),
      c(&mesh.points[3 * std::size_t(t[2])]);
    const Eigen::Vector3d w = (b - a).cross(c - a);
    for (int v : t)
    {
      for (int i = 0; i < 3; ++i)
      {
        n[3 * std::size_t(v) + std::size_t(i)] += w[i];
      }
    }
  }
  for (std::size_t i = 0; i + 2 < n.size(); i += 3)
  {
    const double len = std::sqrt(n[i] * n[i] + n[i + 1] * n[i + 1] + n[i + 2] * n[i + 2]);
    for (int c = 0; c < 3; ++c)
    {
      n[i + std::size_t(c)] = len > 0 ? n[i + std::size_t(c)] / len : 0.0;
    }
  }
  return n;
}

std::vector<std::pair<long long, long long>> landmarkPairs(
  const std::vector<std::size_t>& ids, const Points& truth, const Points& samples)
{
  const std::size_t m = samples.size() / 3;
  std::vector<std::pair<long long, long long>> pairs;
  for (std::size_t i : ids)
  {
    std::size_t nearest = 0;
    double dmin = 1e300;
    for (std::size_t j = 0; j < m; ++j)
    {
      const double d = (Eigen::Vector3d(&samples[3 * j]) - Eigen::Vector3d(&truth[3 * i])).norm();
      if (d < dmin)
      {
        dmin = d;
        nearest = j;
      }
    }
    pairs.emplace_back((long long)i, (long long)nearest);
  }
  return pairs;
}

namespace
{
Eigen::Vector3d centroidOf(const Points& points)
{
  Eigen::Vector3d c = Eigen::Vector3d::Zero();
  for (std::size_t i = 0; i < points.size() / 3; ++i)
  {
    c += Eigen::Vector3d(&points[3 * i]);
  }
  return c / double(points.size() / 3);
}
} // namespace

std::vector<std::pair<long long, long long>> extremeLandmarks(
  const Points& source, const Points& truth, const Points& samples)
{
  // Farthest-point sampling from the point farthest from the centroid: on an animal the tips of the
  // paws, the tail and the head, the points a user would click.
  const std::size_t n = source.size() / 3;
  const Eigen::Vector3d c = centroidOf(source);
  std::vector<double> dist(n);
  for (std::size_t i = 0; i < n; ++i)
  {
    dist[i] = (Eigen::Vector3d(&source[3 * i]) - c).norm();
  }
  std::vector<std::size_t> ids;
  for (int k = 0; k < 6; ++k)
  {
    const std::size_t best = std::size_t(std::max_element(dist.begin(), dist.end()) - dist.begin());
    for (std::size_t i = 0; i < n; ++i)
    {
      const double d = (Eigen::Vector3d(&source[3 * i]) - Eigen::Vector3d(&source[3 * best])).norm();
      dist[i] = k == 0 ? d : std::min(dist[i], d);
    }
    ids.push_back(best);
  }
  return landmarkPairs(ids, truth, samples);
}

std::vector<std::pair<long long, long long>> pawLandmarks(
  const Points& source, const Points& truth, const Points& samples)
{
  const std::size_t n = source.size() / 3;
  const Eigen::Vector3d c = centroidOf(source);
  // Quadrant k: bit 0 the side (x above the centroid's), bit 1 the end (z above: the front legs).
  std::size_t paw[4] = { n, n, n, n }, tail = 0, nose = 0;
  for (std::size_t i = 0; i < n; ++i)
  {
    const Eigen::Vector3d p(&source[3 * i]);
    const int k = (p.x() > c.x() ? 1 : 0) + (p.z() > c.z() ? 2 : 0);
    if (paw[k] == n || p.y() < source[3 * paw[k] + 1])
    {
      paw[k] = i;
    }
    tail = p.z() < source[3 * tail + 2] ? i : tail;
    nose = p.z() > source[3 * nose + 2] ? i : nose;
  }
  return landmarkPairs({ paw[0], paw[1], paw[2], paw[3], tail, nose }, truth, samples);
}

double meanPointError(const Points& a, const Points& b)
{
  double s = 0.0;
  for (std::size_t i = 0; i + 2 < a.size(); i += 3)
  {
    s += (Eigen::Vector3d(&a[i]) - Eigen::Vector3d(&b[i])).norm();
  }
  return s / double(a.size() / 3) / diagonal(b);
}

} // namespace shapes
