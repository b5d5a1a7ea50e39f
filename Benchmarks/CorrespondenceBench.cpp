// Speed against error of the point correspondence (issue 11): one case per run, one line of
// key=value results. Usage: CorrespondenceBench case=human|cat|cat05|cat07|horse01|horse03|horse08|spot|bunny
// [turn=1] [seed=S] [landmarks=1|paws] [ids=i,j,..] [count=N] [nodes=N] [stages=N] [poseStages=N]
// [iterations=N] [stiff=S] [soft=S] [thickness=H] [symmetric=W] [landmarkWeight=W] [reject=R] [angle=A]
// [nonormals=1] [area=1] [isometric=1] [untangle=N] [settle=N] [candidates=N] [intrinsic=0|1] [out=file.obj].
// Ground truth as in TestRegistration: the target resampled independently, the true place of source vertex i
// is target vertex i.
#include "Registration.h"
#include "Shapes.h"

#include <algorithm>
#include <chrono>
#include <cmath>
#include <cstdio>
#include <cstdlib>
#include <map>
#include <string>
#include <vector>

using namespace pointmorph;

int main(int argc, char** argv)
{
  std::map<std::string, std::string> args;
  for (int i = 1; i < argc; ++i)
  {
    const std::string a = argv[i];
    const auto eq = a.find('=');
    args[a.substr(0, eq)] = eq == std::string::npos ? "1" : a.substr(eq + 1);
  }
  auto num = [&](const char* key, double fallback) {
    return args.count(key) ? std::atof(args[key].c_str()) : fallback;
  };
  const std::string name = args.count("case") ? args["case"] : "human";
  shapes::Mesh src, tgt;
  bool truthKnown = true;
  if (name == "human")
  {
    shapes::readObj(shapes::dataPath("human/human_man.obj"), src);
    shapes::readObj(shapes::dataPath("human/human_woman.obj"), tgt);
  }
  else if (name == "cat" || name == "cat05")
  {
    shapes::readObj(shapes::dataPath("cat/cat-reference.obj"), src);
    shapes::readObj(shapes::dataPath(name == "cat" ? "cat/cat-01.obj" : "cat/cat-05.obj"), tgt);
  }
  else if (name == "horse01" || name == "horse03" || name == "horse08" || name == "cat07")
  {
    const bool horse = name.compare(0, 5, "horse") == 0;
    shapes::readObj(shapes::dataPath(horse ? "horse/horse_ref.obj" : "cat/cat-reference.obj"), src);
    shapes::readObj(
      shapes::dataPath(horse ? "horse/horse-" + name.substr(5) + ".obj" : "cat/cat-07.obj"), tgt);
  }
  else if (name == "spot" || name == "bunny")
  {
    src = shapes::cubeSphere(int(num("m", 30)));
    shapes::readObj(shapes::dataPath("single/" + name + ".obj"), tgt);
    truthKnown = false;
  }
  if (src.points.empty() || tgt.points.empty())
  {
    std::fprintf(stderr, "case %s: data not found in %s\n", name.c_str(), shapes::dataDirectory().c_str());
    return 1;
  }
  const std::size_t count = std::size_t(num("count", 9000));
  const unsigned seed = unsigned(num("seed", 21));
  const shapes::Resampling sampled = shapes::resampleSurface(tgt, count, seed);
  shapes::Points targetPoints = sampled.points, targetNormals = sampled.normals, truth = tgt.points;
  if (num("turn", 0) != 0)
  {
    const Eigen::Vector3d shift = shapes::diagonal(tgt.points) * Eigen::Vector3d(0.7, -1.3, 2.1);
    targetPoints = shapes::rotateAndMove(sampled.points, seed + 1, shift);
    targetNormals = shapes::rotateAndMove(sampled.normals, seed + 1, Eigen::Vector3d::Zero());
    truth = shapes::rotateAndMove(tgt.points, seed + 1, shift);
  }
  RegistrationOptions o;
  std::string placement = "none";
  if (args.count("landmarks") && args["landmarks"] == "paws" && truthKnown)
  {
    o.landmarks = shapes::pawLandmarks(src.points, tgt.points, sampled.points);
    placement = "paws";
  }
  else if (num("landmarks", 0) != 0 && truthKnown)
  {
    o.landmarks = shapes::extremeLandmarks(src.points, tgt.points, sampled.points);
    placement = "extreme";
  }
  if (args.count("ids") && truthKnown)
  {
    // Source ids (comma-separated), each with the sample nearest its true place.
    std::vector<std::size_t> ids;
    const std::string list = args["ids"];
    for (std::size_t b = 0; b < list.size();)
    {
      const std::size_t e = std::min(list.find(',', b), list.size());
      const long id = std::atol(list.substr(b, e - b).c_str());
      if (id < 0 || std::size_t(id) >= src.points.size() / 3)
      {
        std::fprintf(stderr, "ids: %ld is not a source point id (0 .. %zu)\n", id, src.points.size() / 3 - 1);
        return 1;
      }
      ids.push_back(std::size_t(id));
      b = e + 1;
    }
    o.landmarks = shapes::landmarkPairs(ids, tgt.points, sampled.points);
    placement = "ids";
  }
  o.numberOfNodes = std::size_t(num("nodes", 0));
  o.stiffnessStages = int(num("stages", o.stiffnessStages));
  o.poseStiffnessStages = int(num("poseStages", o.poseStiffnessStages));
  o.iterationsPerStage = int(num("iterations", o.iterationsPerStage));
  o.stiffnessStart = num("stiff", o.stiffnessStart);
  o.stiffnessEnd = num("soft", o.stiffnessEnd);
  o.thickness = num("thickness", o.thickness);
  o.symmetricWeight = num("symmetric", o.symmetricWeight);
  o.symmetricWeightEnd = num("symmetricEnd", o.symmetricWeightEnd);
  o.landmarkWeight = num("landmarkWeight", o.landmarkWeight);
  o.rejectDistance = num("reject", o.rejectDistance);
  o.rejectAngle = num("angle", o.rejectAngle);
  o.pointToPoint = num("p2p", o.pointToPoint);
  o.scaleFromArea = num("area", 0) != 0;
  o.spectralStart = num("spectral", 0) != 0;
  o.isometric = num("isometric", 0) != 0;
  o.spectralSize = int(num("k", o.spectralSize));
  o.spectralStartSize = int(num("k0", o.spectralStartSize));
  o.spectralStep = int(num("kstep", o.spectralStep));
  o.spectralSamples = std::size_t(num("samples", double(o.spectralSamples)));
  o.guideWeight = num("guide", o.guideWeight);
  o.guideWeightEnd = num("guideEnd", o.guideWeightEnd);
  o.untangleIterations = int(num("untangle", o.untangleIterations));
  o.settleStages = int(num("settle", o.settleStages));
  o.globalCandidates = int(num("candidates", o.globalCandidates));
  o.intrinsicStart = num("intrinsic", 1) != 0;
  o.reachStages = int(num("reach", o.reachStages));
  RegistrationResult r;
  const auto t0 = std::chrono::steady_clock::now();
  // nonormals=1: neither side's normals (a point cloud: Core estimates unoriented ones).
  const bool normals = num("nonormals", 0) == 0;
  const Status st = registerSurfaces(src.points, normals ? shapes::vertexNormals(src) : shapes::Points(),
    targetPoints, normals ? targetNormals : shapes::Points(), o, r);
  const double seconds = std::chrono::duration<double>(std::chrono::steady_clock::now() - t0).count();
  if (!st)
  {
    std::printf("case=%s error=\"%s\"\n", name.c_str(), st.message.c_str());
    return 1;
  }
  // The rigid start alone, against the truth: what the non-rigid stage starts from.
  shapes::Points placed(src.points.size());
  for (std::size_t i = 0; i < placed.size(); i += 3)
  {
    const Eigen::Vector3d x =
      r.scale * (r.rotation * (Eigen::Vector3d(&src.points[i]) - r.sourceCentre)) + r.translation;
    placed[i] = x.x();
    placed[i + 1] = x.y();
    placed[i + 2] = x.z();
  }
  const double rigidError = truthKnown ? shapes::meanPointError(placed, truth) : -1.0;
  // Normals of the output mesh against the target's at the nearest target sample (folds flip them).
  const shapes::Mesh out{ r.positions, src.triangles, {} };
  const shapes::Points outNormals = shapes::vertexNormals(out);
  std::size_t agree = 0;
  for (std::size_t i = 0; i < r.nearestTargetId.size(); ++i)
  {
    const std::size_t j = std::size_t(r.nearestTargetId[i]);
    double dot = 0;
    for (int c = 0; c < 3; ++c)
    {
      dot += outNormals[3 * i + std::size_t(c)] * targetNormals[3 * j + std::size_t(c)];
    }
    agree += dot > 0 ? 1 : 0;
  }
  // The spectral start's own pointwise map against the truth (mean over the diagonal).
  double spectralError = -1.0;
  if (truthKnown && !r.spectralMap.empty())
  {
    double sum = 0.0;
    for (const auto& [i, j] : r.spectralMap)
    {
      sum += (Eigen::Vector3d(&targetPoints[3 * j]) - Eigen::Vector3d(&truth[3 * i])).norm();
    }
    spectralError = sum / double(r.spectralMap.size()) / shapes::diagonal(truth);
  }
  std::size_t far = 0;
  for (std::size_t i = 0; truthKnown && i < r.positions.size(); i += 3)
  {
    far +=
      (Eigen::Vector3d(&r.positions[i]) - Eigen::Vector3d(&truth[i])).norm() > 0.1 * shapes::diagonal(truth);
  }
  if (args.count("out"))
  {
    FILE* f = std::fopen(args["out"].c_str(), "w");
    for (std::size_t i = 0; i < r.positions.size(); i += 3)
    {
      std::fprintf(f, "v %.9g %.9g %.9g\n", r.positions[i], r.positions[i + 1], r.positions[i + 2]);
    }
    for (const auto& t : src.triangles)
    {
      std::fprintf(f, "f %d %d %d\n", t[0] + 1, t[1] + 1, t[2] + 1);
    }
    std::fclose(f);
  }
  std::printf("case=%s points=%zu targetPoints=%zu turn=%d landmarks=%zu nodes=%zu stages=%d iterations=%d "
              "seconds=%.3f error=%.5f residual=%.2e coverage=%.4f targetToOutput=%.2e normalsAgree=%.4f "
              "far=%.4f rigidResidual=%.4f rigidError=%.4f scale=%.4f candidates=%d factorizations=%d "
              "spectral=%d isometric=%d spectralError=%.5f untangle=%d folded=%zu placement=%s choice=%d/%d "
              "intrinsic=%.3f stretch=%.3f far99=%.4f farMax=%.4f reached=%d far99Before=%.4f\n",
    name.c_str(), src.points.size() / 3, count, int(num("turn", 0)), o.landmarks.size(), r.nodes,
    o.stiffnessStages, o.iterationsPerStage, seconds,
    truthKnown ? shapes::meanPointError(r.positions, truth) : -1.0, r.meanResidual, r.targetCoverage,
    r.meanTargetToOutput, double(agree) / double(r.nearestTargetId.size()),
    double(far) / double(r.nearestTargetId.size()), r.rigidResidual, rigidError, r.scale, r.rigidCandidates,
    r.factorizations, o.spectralStart ? 1 : 0, o.isometric ? 1 : 0, spectralError, o.untangleIterations,
    r.foldedPoints, placement.c_str(), r.globalChoice, r.globalCandidates, r.intrinsicAgreement,
    r.mapStretchMedian, r.targetToOutput99, r.targetToOutputMax, r.reached ? 1 : 0,
    r.targetToOutput99BeforeReach);
  return 0;
}
