// PointMorph speed-against-error benchmark: ONE configuration per process (so that ru_maxrss is the peak
// of that configuration alone), one JSON object on stdout. Driven by Benchmarks/run.sh and bench.py.
//
//   PointMorphBench case=bar|torus|sphere|horse|cat|human|scale [n=..] [nodes=..] [K=..] [quad=..]
//     [basis=quadratic|linear] [update=residual|naive] [solver=supernodal|simplicial|cg] [steps=..]
//     [iters=..] [final=..] [frameIters=..] [frames=100] [metrics=1] [lowerbound=0] [energies=1]
//
// Timings (seconds, wall clock): build, setTarget, first frame (t = 0: includes the whole continuation),
// each further frame t_i = i / (frames - 1); the linear blend of the same frames is timed and measured
// in the same process. Errors are measured outside the timed regions.
#include "MorphPlan.h"
#include <Eigen/Geometry>
#include "Geometry/Neighborhoods.h"
#include "Shapes.h"
#include "Numerics/SparseSystem.h"

#include "Numerics/Parallel.h"
#include <sys/resource.h>

#include <algorithm>
#include <array>
#include <chrono>
#include <cmath>
#include <cstdio>
#include <cstdlib>
#include <map>
#include <sstream>
#include <string>
#include <thread>
#include <vector>

using namespace pointmorph;
using Clock = std::chrono::steady_clock;

namespace
{
double seconds(Clock::time_point a, Clock::time_point b)
{
  return std::chrono::duration<double>(b - a).count();
}

double peakRssMb()
{
  rusage u{};
  getrusage(RUSAGE_SELF, &u);
  return double(u.ru_maxrss) / 1024.0; // Linux: kilobytes
}

double median(std::vector<double> v)
{
  if (v.empty())
  {
    return 0.0;
  }
  std::sort(v.begin(), v.end());
  const std::size_t m = v.size() / 2;
  return v.size() % 2 ? v[m] : 0.5 * (v[m - 1] + v[m]);
}

struct Args
{
  std::map<std::string, std::string> kv;
  std::string get(const std::string& k, const std::string& d) const
  {
    auto it = kv.find(k);
    return it == kv.end() ? d : it->second;
  }
  long long num(const std::string& k, long long d) const
  {
    return std::atoll(get(k, std::to_string(d)).c_str());
  }
  double real(const std::string& k, double d) const { return std::atof(get(k, std::to_string(d)).c_str()); }
};

std::string jsonEscape(const std::string& s)
{
  std::string o;
  for (char c : s)
  {
    if (c == '"' || c == '\\')
    {
      o += '\\';
    }
    o += c;
  }
  return o;
}

class Json
{
public:
  void add(const std::string& k, double v)
  {
    std::ostringstream o;
    o.precision(9);
    if (std::isfinite(v))
    {
      o << v;
    }
    else
    {
      o << "null";
    }
    items.push_back("\"" + k + "\": " + o.str());
  }
  void add(const std::string& k, const std::string& v)
  {
    items.push_back("\"" + k + "\": \"" + jsonEscape(v) + "\"");
  }
  void addList(const std::string& k, const std::vector<double>& v)
  {
    std::ostringstream o;
    o.precision(6);
    o << "[";
    for (std::size_t i = 0; i < v.size(); ++i)
    {
      o << (i ? ", " : "") << (std::isfinite(v[i]) ? v[i] : -1.0);
    }
    o << "]";
    items.push_back("\"" + k + "\": " + o.str());
  }
  std::string str() const
  {
    std::string s = "{";
    for (std::size_t i = 0; i < items.size(); ++i)
    {
      s += (i ? ", " : "") + items[i];
    }
    return s + "}";
  }

private:
  std::vector<std::string> items;
};
} // namespace

int main(int argc, char** argv)
{
  Args args;
  for (int i = 1; i < argc; ++i)
  {
    std::string a = argv[i];
    const auto eq = a.find('=');
    if (eq == std::string::npos)
    {
      std::fprintf(stderr, "argument without '=': %s\n", a.c_str());
      return 2;
    }
    args.kv[a.substr(0, eq)] = a.substr(eq + 1);
  }
  const std::string name = args.get("case", "bar");
  Json js;
  js.add("case", name);
  js.add("label", args.get("label", ""));
  js.add("threads", double(pointmorph::threadCount()));

  // ---- shapes
  shapes::Mesh src;
  shapes::Points tgt, flat;
  double barCurvature = 0.0;
  const auto tShape = Clock::now();
  // The synthetic cases are the shared test shapes (Testing/Cxx/Shapes.h), the real pairs OBJ files.
  double barStart = -1e300;
  if (name == "dent" || name == "rigid")
  {
    // Issue 10's "rigid motion plus a small local dent": the benchmark torus (12000 points) turned by 40
    // degrees about (1, 2, 3) and moved; with case=dent the points within 0.2 of the outer equator's
    // (1.4, 0, 0) are first pushed towards the tube's centre circle by up to 0.04 (a smooth bump
    // (1 - d^2 / 0.04)^2); case=rigid is the same motion without the dent (the rigid shortcut).
    shapes::MorphCase c = shapes::torusCase(args.num("n", 12000));
    src = std::move(c.source);
    tgt = src.points;
    const Eigen::Matrix3d R =
      Eigen::AngleAxisd(0.7, Eigen::Vector3d(1, 2, 3).normalized()).toRotationMatrix();
    for (std::size_t i = 0; i < tgt.size() / 3; ++i)
    {
      Eigen::Vector3d p(tgt[3 * i], tgt[3 * i + 1], tgt[3 * i + 2]);
      const double d2 = (p - Eigen::Vector3d(1.4, 0, 0)).squaredNorm();
      if (name == "dent" && d2 < 0.04)
      {
        const Eigen::Vector3d centre = Eigen::Vector3d(p.x(), p.y(), 0).normalized();
        const double w = (1.0 - d2 / 0.04) * (1.0 - d2 / 0.04);
        p += 0.04 * w * (centre - p).normalized();
      }
      p = R * p + Eigen::Vector3d(0.3, -0.2, 0.5);
      for (int k = 0; k < 3; ++k)
      {
        tgt[3 * i + k] = p[k];
      }
    }
  }
  else if (name == "elbow" || name == "finger" || name == "twist" || name == "pinch" || name == "sheet")
  {
    // Scenes that placed none of the automatic model's boundaries (issue 23), made by code, with their
    // triangles' edges: a tube (radius 0.25, length 4, 40 x 161 points) bent at its middle by angle=
    // degrees (default 90) over a joint of half-width 0.3; a finger, the same tube bent by 40 degrees at
    // two joints (z = 1.3 and 2.6, half-width 0.15); a bar 2 x 0.2 (101 x 11) twisted by 180 degrees end to
    // end; a cube sphere (m = 41) pinched to half its radius at the equator (a Gaussian of width 0.25 in
    // z); a square sheet (41 x 41) stretched by 1.3 along x.
    const double Pi = 3.14159265358979323846;
    if (name == "elbow" || name == "finger")
    {
      const int nt = 40, nz = 161;
      for (int j = 0; j < nz; ++j)
      {
        for (int i = 0; i < nt; ++i)
        {
          const double a = 2.0 * Pi * i / nt, z = 4.0 * j / (nz - 1);
          src.points.insert(src.points.end(), { 0.25 * std::cos(a), 0.25 * std::sin(a), z });
          const int q = j * nt + i, right = j * nt + (i + 1) % nt;
          if (j + 1 < nz)
          {
            src.triangles.push_back({ q, right, right + nt });
            src.triangles.push_back({ q, right + nt, q + nt });
          }
        }
      }
      src.edges = shapes::edgesOf(src.triangles);
      // A bend by `angle` about the x axis through (0, 0, at), spread over z in [at - w, at + w]: each
      // point turned by the part of the angle its z has passed.
      const auto joint = [](shapes::Points& p, double angle, double at, double w) {
        for (std::size_t q = 0; q < p.size(); q += 3)
        {
          const double share = std::min(1.0, std::max(0.0, (p[q + 2] - (at - w)) / (2.0 * w)));
          const double a = angle * share, y = p[q + 1], z = p[q + 2] - at;
          p[q + 1] = y * std::cos(a) - z * std::sin(a);
          p[q + 2] = y * std::sin(a) + z * std::cos(a) + at;
        }
      };
      tgt = src.points;
      if (name == "elbow")
      {
        joint(tgt, args.real("angle", 90.0) * Pi / 180.0, 2.0, 0.3);
      }
      else
      {
        joint(tgt, 40.0 * Pi / 180.0, 2.6, 0.15);
        joint(tgt, 40.0 * Pi / 180.0, 1.3, 0.15);
      }
    }
    else if (name == "twist")
    {
      src = shapes::barGrid(101, 11, 2.0, 0.2);
      tgt = shapes::twistBar(src.points, 2.0, Pi);
    }
    else if (name == "pinch")
    {
      src = shapes::cubeSphere(41);
      tgt = src.points;
      for (std::size_t q = 0; q < tgt.size(); q += 3)
      {
        const double z = tgt[q + 2], f = 1.0 - 0.5 * std::exp(-(z / 0.25) * (z / 0.25));
        tgt[q] *= f;
        tgt[q + 1] *= f;
      }
    }
    else
    {
      src = shapes::barGrid(41, 41, 1.0, 1.0);
      tgt = shapes::stretchX(src.points, 1.3);
    }
  }
  else if (name == "cap")
  {
    // A flat square (nx x nx grid of side 1) into a spherical cap of radius 0.8 over it, the points
    // moved along z only (TestPointMorphMaterials' scene): not developable, so every frame trades
    // stretching against bending, and it starts from a flat sheet, whose out-of-plane direction has no
    // membrane stiffness.
    const int nx = int(args.num("nx", 31));
    src = shapes::barGrid(nx, nx, 1.0, 1.0);
    tgt = src.points;
    for (std::size_t q = 0; q < tgt.size(); q += 3)
    {
      tgt[q + 2] = std::sqrt(0.64 - tgt[q] * tgt[q] - tgt[q + 1] * tgt[q + 1]) - 0.8;
    }
  }
  else if (name == "bar" || name == "torus" || name == "scale" || name == "sphere" || name == "strip")
  {
    const int nx = int(args.num("nx", 200)), ny = int(args.num("ny", 20));
    shapes::MorphCase c = name == "bar" ? shapes::barCase(nx, ny)
      : name == "strip"                 ? shapes::partialBendCase(nx, ny)
      : name == "sphere"                ? shapes::sphereCase(int(args.num("m", 41)))
                                        : shapes::torusCase(args.num("n", name == "torus" ? 12000 : 100000));
    src = std::move(c.source);
    tgt = std::move(c.target);
    barCurvature = c.barCurvature;
    barStart = c.barBendStart;
    if (barCurvature != 0.0)
    {
      flat = src.points;
    }
    // stretch=S (the bar): the target stretched by S along the bar before the bend, a morph whose
    // metric changes everywhere alike (no exact path: pathref=exact does not apply).
    const double stretch = args.real("stretch", 1.0);
    if (name == "bar" && stretch != 1.0)
    {
      // stretchFrom=X0: only the part beyond x = X0 is stretched (x -> X0 + S (x - X0)).
      const double from = args.real("stretchFrom", -1e300);
      std::vector<double> stretched = src.points;
      for (std::size_t q = 0; q < stretched.size(); q += 3)
      {
        stretched[q] = stretched[q] > from
          ? (from < -1e299 ? stretch * stretched[q] : from + stretch * (stretched[q] - from))
          : stretched[q];
      }
      tgt = shapes::bendBar(stretched, barCurvature);
      barCurvature = 0.0;
    }
  }
  else
  {
    // pose=NN picks another pose of the horse or cat (issue 10 measures horse-01 and cat-01).
    const std::string pose = args.get("pose", "");
    const std::map<std::string, std::pair<std::string, std::string>> real = {
      { "horse", { "horse/horse_ref.obj", "horse/horse-" + (pose.empty() ? "03" : pose) + ".obj" } },
      { "cat", { "cat/cat-reference.obj", "cat/cat-" + (pose.empty() ? "05" : pose) + ".obj" } },
      { "human", { "human/human_man.obj", "human/human_woman.obj" } },
    };
    auto it = real.find(name);
    shapes::Mesh t;
    if (it == real.end() || !shapes::readObj(shapes::dataPath(it->second.first), src) ||
      !shapes::readObj(shapes::dataPath(it->second.second), t) || t.points.size() != src.points.size())
    {
      std::printf("{\"case\": \"%s\", \"error\": \"cannot read the pair (../shared/data)\"}\n", name.c_str());
      return 1;
    }
    tgt = t.points;
  }
  if (src.edges.empty() && !src.triangles.empty())
  {
    src.edges = shapes::edgesOf(src.triangles);
  }
  const std::size_t n = src.points.size() / 3;
  const double diag = shapes::diagonal(src.points);
  js.add("surfels", double(n));
  js.add("shape_s", seconds(tShape, Clock::now()));
  js.add("rss_shapes_mb", peakRssMb());

  const int frames = int(std::max<long long>(2, args.num("frames", 100)));
  const bool metrics = args.num("metrics", 1) != 0;
  const bool hasVolume = !src.triangles.empty();
  const double v0 = hasVolume ? shapes::signedVolume(src.points, src.triangles) : 0.0;
  const double v1 = hasVolume ? shapes::signedVolume(tgt, src.triangles) : 0.0;

  struct Measures
  {
    std::vector<double> arc, edge, vol, resid, time;
  };
  auto measure = [&](const shapes::Points& p, double t, Measures& m) {
    if (!metrics && t != 1.0 && t != 0.5)
    {
      return;
    }
    if (barCurvature != 0.0)
    {
      const shapes::Points exact = barStart > -1e300 ? shapes::bendBarEnd(flat, barStart, t * barCurvature)
                                                     : shapes::bendBar(flat, t * barCurvature);
      m.arc.push_back(shapes::rmsAfterAlignment(p, exact) / diag);
    }
    if (!src.edges.empty())
    {
      m.edge.push_back(shapes::edgeLengthDeviation(p, src.points, tgt, t, src.edges));
    }
    if (hasVolume)
    {
      const double want = (1.0 - t) * v0 + t * v1;
      m.vol.push_back(std::abs(shapes::signedVolume(p, src.triangles) / want - 1.0));
    }
  };
  auto summarize = [&](const std::string& prefix, const Measures& m) {
    auto mx = [](const std::vector<double>& v) {
      return v.empty() ? NAN : *std::max_element(v.begin(), v.end());
    };
    auto mean = [](const std::vector<double>& v) {
      double s = 0;
      for (double x : v)
      {
        s += x;
      }
      return v.empty() ? NAN : s / double(v.size());
    };
    js.add(prefix + "arc_max", mx(m.arc));
    js.add(prefix + "arc_mid", m.arc.empty() ? NAN : m.arc[m.arc.size() / 2]);
    js.add(prefix + "edge_mean", mean(m.edge));
    js.add(prefix + "edge_max", mx(m.edge));
    js.add(prefix + "volume_max", mx(m.vol));
    if (!m.resid.empty())
    {
      js.add(prefix + "residual_energy_mean", mean(m.resid));
      js.add(prefix + "residual_energy_max", mx(m.resid));
    }
  };

  // ---- the linear blend of the same frames (the baseline), timed the same way
  {
    Measures m;
    double total = 0.0;
    shapes::Points p;
    for (int i = 0; i < frames; ++i)
    {
      const double t = double(i) / (frames - 1);
      const auto a = Clock::now();
      p = linearBlend(src.points, tgt, t);
      total += seconds(a, Clock::now());
      measure(p, t, m);
    }
    js.add("blend_total_s", total);
    js.add("blend_endpoint_aligned", shapes::rmsAfterAlignment(p, tgt) / diag);
    summarize("blend_", m);
  }
  if (args.get("blend", "0") == "1")
  {
    std::printf("%s\n", js.str().c_str());
    return 0;
  }

  // ---- options
  GeometryOptions geo;
  geo.numberOfNodes = std::size_t(args.num("nodes", 0));
  const std::string placement = args.get("placement", "shape");
  geo.placement = placement == "need" ? NodePlacement::Need
    : placement == "auto"             ? NodePlacement::Automatic
                                      : NodePlacement::Shape;
  geo.needFloor = args.real("floor", geo.needFloor);
  geo.needStop = args.real("stop", geo.needStop);
  geo.neighborhoodSize = int(args.num("K", geo.neighborhoodSize));
  geo.detectArticulation = args.get("articulation", "1") != "0";
  geo.numberOfQuadraturePoints = std::size_t(args.num("quad", 0));
  geo.basis = args.get("basis", "quadratic") == "linear" ? Basis::Linear : Basis::Quadratic;
  SolverOptions so;
  so.incrementalSteps = int(args.num("steps", so.incrementalSteps));
  so.tolerance = std::stod(args.get("tol", "0"));
  so.iterationsPerStep = int(args.num("iters", so.iterationsPerStep));
  so.finalIterations = int(args.num("final", so.finalIterations));
  so.frameIterations = int(args.num("frameIters", so.frameIterations));
  so.frameCache = args.num("frameCache", so.frameCache ? 1 : 0) != 0;
  so.update = args.get("update", "residual") == "naive" ? UpdateRule::NaiveIncrement : UpdateRule::Residual;
  const std::string solver = args.get("solver", "supernodal");
  so.solver = solver == "cg" ? LinearSolver::ConjugateGradient
    : solver == "simplicial" ? LinearSolver::CholmodSimplicial
                             : LinearSolver::CholmodSupernodal;
  so.computeEnergies = args.num("energies", 1) != 0;
  so.fineLevel = args.num("fine", 1) != 0;
  // The solver is chosen in the plan (symbolic analysis): GeometryOptions has no solver field, so the
  // SolverOptions are set right after build, before the target, as the public API orders it.
  for (const char* k : { "nodes", "K", "quad" })
  {
    js.add(std::string("opt_") + k, double(args.num(k, k[0] == 'K' ? geo.neighborhoodSize : 0)));
  }
  js.add("opt_basis", args.get("basis", "quadratic"));
  js.add("opt_placement", args.get("placement", "shape"));
  js.add("opt_floor", geo.needFloor);
  js.add("opt_stop", geo.needStop);
  js.add("opt_pose", args.get("pose", ""));
  js.add("opt_update", args.get("update", "residual"));
  js.add("opt_frameCache", double(so.frameCache ? 1 : 0));
  js.add("opt_solver", solver);
  js.add("opt_steps", double(so.incrementalSteps));
  js.add("opt_iters", double(so.iterationsPerStep));
  js.add("opt_final", double(so.finalIterations));
  js.add("opt_frameIters", double(so.frameIterations));

  // ---- setup
  Status st;
  const auto t0 = Clock::now();
  auto plan = MorphPlan::build(src.points, geo, st);
  const auto t1 = Clock::now();
  if (!plan)
  {
    js.add("error", "build: " + st.message);
    std::printf("%s\n", js.str().c_str());
    return 1;
  }
  if (Status s = plan->setSolverOptions(so); !s)
  {
    js.add("error", "setSolverOptions: " + s.message);
    std::printf("%s\n", js.str().c_str());
    return 1;
  }
  const auto t2 = Clock::now();
  if (Status s = plan->setTarget(tgt); !s)
  {
    js.add("error", "setTarget: " + s.message);
    std::printf("%s\n", js.str().c_str());
    return 1;
  }
  const auto t3 = Clock::now();
  js.add("build_s", seconds(t0, t1));
  js.add("solver_options_s", seconds(t1, t2));
  js.add("target_s", seconds(t2, t3));
  js.add("setup_s", seconds(t0, t3));
  js.add("rss_setup_mb", peakRssMb());
  const PlanStatistics& ps = plan->statistics();
  js.add("nodes", double(ps.nodes));
  js.add("neighbors", double(ps.neighbors));
  js.add("pseudo_inverse_charts", double(ps.pseudoInverseCharts));
  js.add("alpha_over_beta", ps.alphaOverBeta);

  if (args.num("setuponly", 0) != 0)
  {
    std::printf("%s\n", js.str().c_str());
    return 0;
  }

  // ---- frames
  Measures m;
  std::vector<double> frameTimes;
  int solves = 0;
  Frame f;
  for (int i = 0; i < frames; ++i)
  {
    const double t = double(i) / (frames - 1);
    const auto a = Clock::now();
    if (Status s = plan->frame(t, f); !s)
    {
      js.add("error", "frame: " + s.message);
      std::printf("%s\n", js.str().c_str());
      return 1;
    }
    frameTimes.push_back(seconds(a, Clock::now()));
    solves += f.diagnostics.solves;
    m.resid.push_back(f.totalResidualEnergy);
    measure(f.positions, t, m);
  }
  double further = 0.0;
  for (int i = 1; i < frames; ++i)
  {
    further += frameTimes[std::size_t(i)];
  }
  std::vector<double> rest(frameTimes.begin() + 1, frameTimes.end());
  js.add("frames", double(frames));
  js.add("first_frame_s", frameTimes[0]);
  js.add("further_frame_mean_s", further / (frames - 1));
  js.add("further_frame_median_s", median(rest));
  js.add("further_frame_max_s", *std::max_element(rest.begin(), rest.end()));
  js.add("frames_total_s", frameTimes[0] + further);
  js.add("total_s", seconds(t0, t3) + frameTimes[0] + further);
  js.add("frame_solves", double(solves));
  js.add("endpoint_aligned", shapes::rmsAfterAlignment(f.positions, tgt) / diag);
  js.add("endpoint_inplace", shapes::inPlaceRms(f.positions, tgt) / diag);
  js.add("endpoint_residual_energy", f.totalResidualEnergy);
  js.add("endpoint_residual_norm", f.diagnostics.residualNorm);
  summarize("", m);
  js.add("nodes_final", double(plan->statistics().nodes));
  {
    std::vector<double> levels(plan->statistics().modelLevels.begin(), plan->statistics().modelLevels.end());
    js.addList("model_levels", levels);
    js.add("metric_change", plan->statistics().metricChange);
    js.add("turn", plan->statistics().turn);
    js.add("metric_median", plan->statistics().metricMedian);
    js.add("articulated", plan->statistics().articulatedModel ? 1 : 0);
    js.add("fixed_model", plan->statistics().fixedModel ? 1 : 0);
    js.add("model_error", plan->statistics().modelError);
  }
  js.add("continuation_steps", double(plan->statistics().continuationSteps));
  js.add("rejected_steps", double(plan->statistics().rejectedSteps));
  if (args.num("pathcheck", 0) != 0)
  {
    // The distance of in-between frames to the converged path: the same plan's frames against frames
    // iterated to convergence at their own t (frameIterations), at t = 0.05, 0.15, ..., 0.95; with the
    // frames' EstimatedError beside it.
    Status rs;
    // refnodes=N: the reference on N nodes by shape (the automatic model against a finer model's
    // converged path); else the same model (the automatic one: the model it kept).
    GeometryOptions refGeo = geo;
    if (geo.placement == NodePlacement::Automatic || args.num("refnodes", 0) > 0)
    {
      refGeo.placement = NodePlacement::Shape;
      refGeo.numberOfNodes = std::size_t(args.num("refnodes", (long long)plan->statistics().nodes));
    }
    auto ref = args.get("pathref", "") == "exact" ? nullptr : MorphPlan::build(src.points, refGeo, rs);
    SolverOptions ro = so;
    ro.tolerance = 0.0;
    ro.frameIterations = int(args.num("pathIters", 6));
    // pathref=exact (the bar and the strip): the exact arcs instead, no reference plan.
    const bool exactPath = args.get("pathref", "") == "exact" && barCurvature != 0.0;
    if (exactPath || (ref && ref->setSolverOptions(ro) && ref->setTarget(tgt)))
    {
      double worst = 0.0, estAtWorst = 0.0, estMax = 0.0, ratioMin = INFINITY, ratioMax = 0.0;
      std::vector<double> errors, estimates;
      for (int i = 0; i < 10; ++i)
      {
        const double t = 0.05 + 0.1 * i;
        Frame a, b;
        plan->frame(t, a);
        if (!exactPath)
        {
          ref->frame(t, b);
        }
        double d = 0.0;
        if (exactPath)
        {
          // against the exact arc at t (largest point distance after alignment)
          const shapes::Points exact = barStart > -1e300
            ? shapes::bendBarEnd(flat, barStart, t * barCurvature)
            : shapes::bendBar(flat, t * barCurvature);
          errors.push_back(shapes::maxAfterAlignment(a.positions, exact) / diag);
          const double e = a.diagnostics.estimatedError;
          estimates.push_back(e);
          estMax = std::max(estMax, e);
          if (errors.back() > worst)
          {
            worst = errors.back();
            estAtWorst = e;
          }
          if (errors.back() > 0 && e > 0)
          {
            ratioMin = std::min(ratioMin, e / errors.back());
            ratioMax = std::max(ratioMax, e / errors.back());
          }
          continue;
        }
        for (std::size_t q = 0; q < n; ++q)
        {
          const double dx = a.positions[3 * q] - b.positions[3 * q],
                       dy = a.positions[3 * q + 1] - b.positions[3 * q + 1],
                       dz = a.positions[3 * q + 2] - b.positions[3 * q + 2];
          d = std::max(d, std::sqrt(dx * dx + dy * dy + dz * dz));
        }
        d /= diag;
        const double e = a.diagnostics.estimatedError;
        errors.push_back(d);
        estimates.push_back(e);
        estMax = std::max(estMax, e);
        if (d > worst)
        {
          worst = d;
          estAtWorst = e;
        }
        if (d > 0 && e > 0)
        {
          ratioMin = std::min(ratioMin, e / d);
          ratioMax = std::max(ratioMax, e / d);
        }
      }
      js.addList("path_errors", errors); // at t = 0.05, 0.15, ..., 0.95
      js.addList("path_estimates", estimates);
      js.add("path_error_max", worst);
      js.add("estimated_at_worst", estAtWorst);
      js.add("estimated_max", estMax);
      js.add("estimate_over_error_min", ratioMin);
      js.add("estimate_over_error_max", ratioMax);
    }
  }
  if (const std::string dump = args.get("dump", ""); !dump.empty())
  {
    // the frame at t = dumpT (0.5; untimed), raw little-endian doubles, for comparison with a reference run
    Frame mid;
    plan->frame(args.real("dumpT", 0.5), mid);
    if (FILE* fp = std::fopen(dump.c_str(), "wb"))
    {
      std::fwrite(mid.positions.data(), sizeof(double), mid.positions.size(), fp);
      std::fclose(fp);
    }
  }
  js.add("factor_nnz", double(ps.factorNonZeros));
  js.add("factorizations", double(plan->statistics().factorizations));
  js.add("factor_flops", plan->statistics().factorFlops);
  js.add("iterations_at_end", double(plan->statistics().iterationsAtEnd));
  js.add("rss_peak_mb", peakRssMb());

  // ---- lower bound pieces: a frame at a cached step (surfel evaluation and placement only), a frame
  // between steps, and one triangular solve pair on a system of the same pattern (timed directly).
  if (args.num("lowerbound", 0) != 0)
  {
    const int N = so.incrementalSteps;
    const int reps = int(args.num("reps", 7));
    std::vector<double> cached, between;
    const double tc = double(N / 2) / N, tb = (N / 2 + 0.3) / N;
    for (int r = 0; r < reps; ++r)
    {
      auto a = Clock::now();
      plan->frame(tc, f);
      cached.push_back(seconds(a, Clock::now()));
      a = Clock::now();
      plan->frame(tb, f);
      between.push_back(seconds(a, Clock::now()));
    }
    js.add("cached_frame_s", median(cached));
    js.add("between_frame_s", median(between));
    {
      std::vector<double> bl;
      for (int r = 0; r < reps; ++r)
      {
        const auto a = Clock::now();
        auto p = linearBlend(src.points, tgt, tb);
        bl.push_back(seconds(a, Clock::now()));
      }
      js.add("blend_frame_s", median(bl));
    }
    // Pattern: K nearest nodes of every surfel (a superset of the plan's quadrature lists).
    const auto& nodeIdx = plan->nodeIndices();
    std::vector<Eigen::Vector3d> nodes(nodeIdx.size());
    for (std::size_t i = 0; i < nodes.size(); ++i)
    {
      nodes[i] = Eigen::Vector3d(
        src.points[3 * nodeIdx[i]], src.points[3 * nodeIdx[i] + 1], src.points[3 * nodeIdx[i] + 2]);
    }
    PointIndex index(nodes);
    std::vector<std::vector<std::size_t>> lists(n);
    std::vector<double> d2;
    for (std::size_t q = 0; q < n; ++q)
    {
      index.nearest(Eigen::Vector3d(src.points[3 * q], src.points[3 * q + 1], src.points[3 * q + 2]),
        ps.neighbors, lists[q], d2);
      std::sort(lists[q].begin(), lists[q].end());
    }
    SparseSystem sys;
    if (sys.setPattern(nodes.size(), lists, so.solver))
    {
      sys.setZero();
      std::vector<double> degree(nodes.size(), 0.0);
      const Eigen::Matrix3d I3 = Eigen::Matrix3d::Identity();
      std::map<std::pair<std::size_t, std::size_t>, bool> seen;
      for (const auto& l : lists)
      {
        for (std::size_t a = 0; a < l.size(); ++a)
        {
          for (std::size_t b = a + 1; b < l.size(); ++b)
          {
            if (seen.emplace(std::make_pair(l[a], l[b]), true).second)
            {
              sys.addBlock(l[a], l[b], -I3);
              degree[l[a]] += 1;
              degree[l[b]] += 1;
            }
          }
        }
      }
      for (std::size_t i = 0; i < nodes.size(); ++i)
      {
        sys.addBlock(i, i, (degree[i] + 0.01) * I3); // diagonally dominant: SPD
      }
      std::shared_ptr<const Factorization> fac;
      const auto a = Clock::now();
      if (sys.factorize(fac))
      {
        js.add("lb_factorize_s", seconds(a, Clock::now()));
        js.add("lb_factor_nnz", double(sys.factorNonZeros(*fac)));
        Eigen::VectorXd b = Eigen::VectorXd::Ones(Eigen::Index(sys.dimension())), x;
        std::vector<double> ts;
        for (int r = 0; r < reps; ++r)
        {
          const auto s0 = Clock::now();
          sys.solve(*fac, b, x);
          ts.push_back(seconds(s0, Clock::now()));
        }
        // SparseSystem::solve is one solve pair plus one refinement step (a second pair + a multiply).
        js.add("lb_solve_with_refinement_s", median(ts));
      }
    }
    if (so.frameCache)
    {
      // The same in-between frame without the frame cache: the Hermite-interpolated node positions, then
      // the K-neighbour sums of every surfel (one more continuation to get there, untimed).
      SolverOptions direct = so;
      direct.frameCache = false;
      if (plan->setSolverOptions(direct) && plan->frame(tc, f))
      {
        std::vector<double> ts;
        for (int r = 0; r < reps; ++r)
        {
          const auto a = Clock::now();
          plan->frame(tb, f);
          ts.push_back(seconds(a, Clock::now()));
        }
        js.add("direct_between_frame_s", median(ts));
      }
    }
  }
  std::printf("%s\n", js.str().c_str());
  return 0;
}
