#include "bench/frontend_bench.h"

#include <algorithm>
#include <chrono>
#include <cmath>
#include <filesystem>
#include <fstream>
#include <iomanip>
#include <iostream>
#include <map>
#include <nlohmann/json.hpp>
#include <random>
#include <sstream>
#include <unordered_map>

#include "bench/figures.h"
#include "bench/ideal_bounds.h"
#include "bench/wall_thickness.h"
#include "cli/arguments.h"
#include "cli/option_table.h"
#include "cli/json.h"
#include "cli/output_file.h"
#include "fcgrasp/exact_checker.h"
#include "fcgrasp/friction_cone.h"
#include "fcgrasp/frontend/cloud_pipeline.h"
#include "fcgrasp/frontend/mesh.h"
#include "fcgrasp/frontend/point_grid.h"
#include "fcgrasp/frontend/surface.h"
#include "fcgrasp/lp_closure_test.h"
#include "fcgrasp/synthesis.h"

namespace fcgrasp::bench {
namespace {

using cli::UsageError;
using nlohmann::ordered_json;
using Clock = std::chrono::steady_clock;

double MsSince(Clock::time_point t0) {
  return std::chrono::duration<double, std::milli>(Clock::now() - t0).count();
}

// Noisy samples of a mesh and their true normals.
struct NoisySamples {
  frontend::Surface cloud;      // the noisy points, no normals
  Eigen::Matrix3Xd true_normals;
};

NoisySamples Sample(const frontend::Surface& mesh, int count, double noise, std::uint64_t seed) {
  const frontend::SurfaceSamples s =
      frontend::SampleSurface(mesh.points, mesh.triangles, count, seed);
  std::mt19937_64 gen(seed ^ 0x9e3779b97f4a7c15ULL);
  std::normal_distribution<double> normal(0.0, noise);
  NoisySamples out;
  out.cloud.points = s.points;
  for (Eigen::Index i = 0; i < s.points.cols(); ++i) {
    for (int r = 0; r < 3; ++r) out.cloud.points(r, i) += normal(gen);
  }
  out.true_normals = s.normals;
  return out;
}

// The best any estimator can do at orienting a point from positions alone: where the surface's
// other side (a sample with an opposite normal) is t away, Gaussian noise of sigma along the
// normal puts the point past the mid-plane between the two sheets with probability
// Phi(-t / (2 sigma)), and no method can tell it from a point of the other sheet. The mean of
// Phi(t_i / (2 sigma)) over the clean samples bounds the outward rate from above.
// `other_side`: each clean sample's distance to the other side (OtherSideDistance, up to
// 10 sigma: farther sheets are separable, Phi(5) = 1 - 3e-7).
double OrientationCeiling(const std::vector<double>& other_side, double sigma) {
  double sum = 0.0;
  for (double t : other_side) sum += OwnSideChance(t, sigma);
  return other_side.empty() ? 0.0 : sum / static_cast<double>(other_side.size());
}

// One way of planning on estimated normals.
struct RobustnessSetting {
  std::string name;
  bool confidence = true;         // per-point bounds and orientation confidence (the default)
  double normal_error_deg = 0.0;  // --normal-error: every cone narrowed by this angle
  double flat_fraction = 1.0;
};

constexpr double kBenchNoise = 0.001;  // 1 mm, the YCB meshes are in metres

// What a setting gave, over some objects.
struct Tally {
  int planned = 0;
  int closing = 0;       // with the true normals, m = 3 as planned
  int closing_fine = 0;  // with the true normals, m = 32 (near the true cone)
  int points = 0, excluded_orientation = 0, excluded_normal_error = 0;
  long covered = 0, bounded = 0;  // points whose true error is within the bound
  // Points excluded (either reason) although their true error is below the friction angle
  // less the margin; the bounds and true errors (degrees) for the tightness.
  long false_excluded = 0;
  std::vector<double> bound_deg, error_deg;
  // The same against the surface's normal at the finest scale the noise lets any estimator
  // resolve (ResolvedNormal), and each face normal's angle to it (the facets' roughness).
  long covered_resolved = 0;
  std::vector<double> resolved_error_deg, roughness_deg;
  // What an ideal estimator would reach on this object (ideal_bounds.h); one object's only.
  IdealBounds ideal;
  double usable_share = 0.0;  // of the points on their own side, those below the usable angle
  double seconds = 0.0;           // prepare + plan, wall
  std::vector<double> tolerance_deg;
  void Add(const Tally& t) {
    planned += t.planned;
    closing += t.closing;
    closing_fine += t.closing_fine;
    points += t.points;
    excluded_orientation += t.excluded_orientation;
    excluded_normal_error += t.excluded_normal_error;
    covered += t.covered;
    bounded += t.bounded;
    false_excluded += t.false_excluded;
    covered_resolved += t.covered_resolved;
    resolved_error_deg.insert(resolved_error_deg.end(), t.resolved_error_deg.begin(),
                              t.resolved_error_deg.end());
    roughness_deg.insert(roughness_deg.end(), t.roughness_deg.begin(), t.roughness_deg.end());
    bound_deg.insert(bound_deg.end(), t.bound_deg.begin(), t.bound_deg.end());
    error_deg.insert(error_deg.end(), t.error_deg.begin(), t.error_deg.end());
    seconds += t.seconds;
    tolerance_deg.insert(tolerance_deg.end(), t.tolerance_deg.begin(), t.tolerance_deg.end());
  }
  double Rate() const { return planned ? static_cast<double>(closing) / planned : 0.0; }
  double RateFine() const { return planned ? static_cast<double>(closing_fine) / planned : 0.0; }
  double PerSecond() const { return seconds > 0 ? planned / seconds : 0.0; }
  double Coverage() const { return bounded ? 1.0 * covered / bounded : 0.0; }
  // The median bound over the median true error.
  double Tightness() const {
    const double e = Median(error_deg);
    return e > 0 ? Median(bound_deg) / e : 0.0;
  }
  double FalseExclusions() const { return bounded ? 1.0 * false_excluded / bounded : 0.0; }
  double ResolvedCoverage() const { return bounded ? 1.0 * covered_resolved / bounded : 0.0; }
  double ResolvedTightness() const {
    const double e = Median(resolved_error_deg);
    return e > 0 ? Median(bound_deg) / e : 0.0;
  }
};

// The samples' mean true normal within `radius` of `q` on the side `side` faces (not a thin
// wall's other side): the surface's normal at that scale.
// Three noise widths is the finest scale at which 1 mm of noise lets any estimator resolve the
// surface (a neighbourhood's plane is uncertain by about the noise over its radius); a mesh's
// facets may turn within it, which no estimator from the noisy points can follow.
Eigen::Vector3d ResolvedNormal(const frontend::PointGrid& grid, const Eigen::Matrix3Xd& points,
                               const Eigen::Matrix3Xd& normals, const Eigen::Vector3d& q,
                               const Eigen::Vector3d& side, double radius) {
  Eigen::Vector3d sum = Eigen::Vector3d::Zero();
  grid.ForEachNear(q, [&](int j) {
    if ((points.col(j) - q).squaredNorm() <= radius * radius && normals.col(j).dot(side) > 0) {
      sum += normals.col(j);
    }
  });
  return sum.norm() > 0 ? Eigen::Vector3d(sum.normalized()) : Eigen::Vector3d::Zero();
}

// The wrenches of grasp `g` at the same contacts of `real` (the true normals), each contact's
// edges rebuilt with `cone` around its true normal.
WrenchMatrix RebuiltWrenches(const ObjectModel& real, Grasp g, const FrictionCone& cone) {
  for (size_t c = 0; c < g.contacts.size(); ++c) g.edges[c] = cone.Edges(real.normals().col(g.contacts[c]));
  return GraspWrenches(real, g);
}

// Plans `grasps` grasps on `cloud` with setting `s` and judges each with the true normals.
Tally PlanAndJudge(const frontend::Surface& cloud, const Eigen::Matrix3Xd& true_normals,
                   frontend::PipelineOptions po, const RobustnessSetting& s, int grasps,
                   std::uint64_t seed, const ExactClosureChecker& checker) {
  Tally t;
  const auto t0 = Clock::now();
  po.target_points = 3000;
  po.flat_fraction = s.flat_fraction;
  po.normal_confidence = s.confidence;
  const frontend::PreparedObject obj = frontend::PrepareObject(cloud, po);
  ObjectModelOptions mo;
  mo.torque_reference = obj.torque_reference;
  mo.torque_scale = obj.torque_scale;
  Eigen::Matrix3Xd truth(3, obj.points.cols());
  for (Eigen::Index k = 0; k < obj.points.cols(); ++k) {
    truth.col(k) = true_normals.col(obj.source_index[k]);
  }
  const ObjectModel real(obj.points, truth, mo);
  const ObjectModel planned(obj.points, obj.normals, mo, obj.uncertainty);
  SynthesisOptions so;
  so.grasps = grasps;
  so.seed = seed;
  so.time_limit_s = 20;
  so.normal_margin = Radians(s.normal_error_deg);
  const SynthesisResult r = PlanGrasps(planned, so);
  t.seconds = MsSince(t0) / 1000;
  t.points = static_cast<int>(obj.points.cols());
  t.excluded_orientation = static_cast<int>(r.stats.excluded_orientation);
  t.excluded_normal_error = static_cast<int>(r.stats.excluded_normal_error);
  const double usable = std::atan(so.mu) - so.normal_margin;  // the friction angle less the margin
  const double resolution = 3 * kBenchNoise;
  const frontend::PointGrid grid(s.confidence ? cloud.points : Eigen::Matrix3Xd(3, 0), resolution);
  const auto angle_between = [](const Eigen::Vector3d& a, const Eigen::Vector3d& b) {
    return std::acos(std::clamp(a.dot(b), -1.0, 1.0));
  };
  for (Eigen::Index k = 0; k < obj.points.cols(); ++k) {
    if (!s.confidence) break;
    const Eigen::Vector3d resolved =
        ResolvedNormal(grid, cloud.points, true_normals, obj.points.col(k), truth.col(k),
                       resolution);
    const double resolved_angle = angle_between(obj.normals.col(k), resolved);
    t.covered_resolved += resolved_angle <= obj.uncertainty.error(k) ? 1 : 0;
    t.resolved_error_deg.push_back(Degrees(resolved_angle));
    t.roughness_deg.push_back(Degrees(angle_between(truth.col(k), resolved)));
    const double angle = angle_between(obj.normals.col(k), truth.col(k));
    const double bound = obj.uncertainty.error(k);
    t.covered += angle <= bound ? 1 : 0;
    ++t.bounded;
    t.bound_deg.push_back(Degrees(bound));
    t.error_deg.push_back(Degrees(angle));
    const bool excluded = obj.uncertainty.orientation_confidence(k) < so.min_orientation_confidence ||
                          !(NarrowedMu(so.mu, bound + so.normal_margin) > 0);
    t.false_excluded += excluded && angle < usable ? 1 : 0;
  }
  if (s.confidence) {
    long on_side = 0, usable_on_side = 0;
    for (double e : t.error_deg) {
      on_side += e < 90 ? 1 : 0;
      usable_on_side += e < Degrees(usable) ? 1 : 0;
    }
    t.usable_share = on_side ? static_cast<double>(usable_on_side) / on_side : 0.0;
    t.ideal = IdealEstimatorBounds(obj.points, t.resolved_error_deg, t.error_deg, t.roughness_deg,
                                   Degrees(usable));
  }
  const FrictionCone cone(so.mu, so.cone_edges);
  const FrictionCone fine(so.mu, 32);
  for (const Grasp& g : r.grasps) {
    t.closing += checker.Check(RebuiltWrenches(real, g, cone)).force_closure;
    t.closing_fine += LpClosureTest(RebuiltWrenches(real, g, fine)).force_closure;
    t.tolerance_deg.push_back(Degrees(g.normal_tolerance));
  }
  t.planned = static_cast<int>(r.grasps.size());
  return t;
}

std::string Percent(int ok, int n) {
  return std::to_string(ok) + " / " + std::to_string(n) + " = " + F(n ? 100.0 * ok / n : 0, 1) +
         " %";
}

}  // namespace

int RunBenchFrontend(const std::vector<std::string>& args, std::ostream& out, std::ostream& err) {
  std::filesystem::path data = "../shared/data";
  std::string json_path;
  bool quick = false;
  std::uint64_t seed = 1;
  int normal_k = frontend::PipelineOptions{}.normal_neighbours;
  try {
    cli::OptionTable t(
        "usage: fcgrasp bench frontend [options]",
        "Normal accuracy, grasp robustness and end-to-end speed of the PCL front end\n"
        "over the shared data set (default ../shared/data).",
        "");
    t.Group("options");
    t.Value("--data", "DIR", "the shared data set: ycb/, scans/, meshes/ (default ../shared/data)",
            [&data](const std::string& v) { data = v; });
    t.Value("--json", "FILE", "the figures as JSON", [&json_path](const std::string& v) {
      json_path = v;
    });
    t.Flag("--quick", "three meshes, fewer samples (seconds, for tests); figures are then rough",
           [&quick] { quick = true; });
    t.Number("--seed", "S", "seed of the samples and the planner (default 1)", &seed);
    t.Number("--normal-k", "K", "neighbours for normal estimation (default 100)", &normal_k,
             cli::Range<int>{[](int k) { return k >= 3; }, ">= 3"});
    if (!t.Parse(std::vector<std::string>(args.begin() + 1, args.end()))) {
      out << t.Usage();
      return 0;
    }
    if (!json_path.empty()) cli::RequireWritable("--json", json_path);
  } catch (const UsageError& e) {
    err << "fcgrasp bench frontend: " << e.what() << " (see fcgrasp bench frontend --help)\n";
    return 2;
  }
  const std::filesystem::path ycb = data / "ycb";
  if (!std::filesystem::is_directory(ycb)) {
    err << "fcgrasp bench frontend: no data set at '" << data.string()
        << "' (expected ycb/, scans/, meshes/; pass --data DIR)\n";
    return 2;
  }
  std::vector<std::filesystem::path> meshes;
  for (const auto& e : std::filesystem::directory_iterator(ycb)) {
    if (e.path().extension() == ".ply") meshes.push_back(e.path());
  }
  std::sort(meshes.begin(), meshes.end());
  if (quick && meshes.size() > 3) meshes.resize(3);
  const int samples = quick ? 8000 : 30000;
  const double noise = kBenchNoise;
  ordered_json json;
  json["noise_m"] = noise;
  json["samples_per_mesh"] = samples;
  json["normals"] = ordered_json::array();

  // --- 1. Normal accuracy ---------------------------------------------------------------------
  out << "== Normals estimated from " << samples << " surface samples with " << noise * 1000
      << " mm noise (k = " << normal_k << ", outward orientation)\n"
      << "object                    points  median angle  95th pct  oriented outward  ceiling\n";
  std::vector<double> all_angles, open_angles;  // open: objects whose ceiling is >= 99.5%
  long oriented = 0, total = 0, open_oriented = 0, open_total = 0;
  std::vector<std::string> thin;
  const ExactClosureChecker checker;
  // The defaults, and what the defaults were before the per-point confidence ("before"),
  // with the global knobs of then.
  const std::vector<RobustnessSetting> settings = {{"defaults", true, 0.0, 1.0},
                                                   {"before (no confidence)", false, 0.0, 1.0},
                                                   {"before, --normal-error 5", false, 5.0, 1.0},
                                                   {"before, --flat-fraction 0.5", false, 0.0, 0.5}};
  std::map<std::string, Tally> robust, robust_open;  // all objects; without thin walls
  std::vector<std::pair<std::string, Tally>> per_object;  // the defaults, object by object
  const int grasps_per_mesh = quick ? 5 : 20;
  for (const auto& path : meshes) {
    const frontend::Surface mesh = frontend::LoadSurface(path.string());
    const NoisySamples ns = Sample(mesh, samples, noise, seed);
    frontend::PipelineOptions po;
    po.normals = frontend::NormalSource::kEstimate;
    po.orientation = frontend::NormalOrientation::kOutward;
    po.normal_neighbours = normal_k;
    po.target_points = 0;
    const frontend::PreparedObject full = frontend::PrepareObject(ns.cloud, po);
    std::vector<double> angles;
    long good = 0;
    for (Eigen::Index k = 0; k < full.points.cols(); ++k) {
      const double c = full.normals.col(k).dot(ns.true_normals.col(full.source_index[k]));
      angles.push_back(Degrees(std::acos(std::min(1.0, std::abs(c)))));
      good += c > 0 ? 1 : 0;
    }
    all_angles.insert(all_angles.end(), angles.begin(), angles.end());
    oriented += good;
    total += static_cast<long>(angles.size());
    const Eigen::Matrix3Xd clean =
        frontend::SampleSurface(mesh.points, mesh.triangles, samples, seed).points;
    const std::vector<double> other_side = OtherSideDistance(clean, ns.true_normals, 10 * noise);
    const double ceiling = OrientationCeiling(other_side, noise);
    const bool is_thin = ceiling < 0.995;
    if (is_thin) {
      thin.push_back(path.stem().string());
    } else {
      open_angles.insert(open_angles.end(), angles.begin(), angles.end());
      open_oriented += good;
      open_total += static_cast<long>(angles.size());
    }
    std::vector<double> sorted = angles;
    std::sort(sorted.begin(), sorted.end());
    const double p95 = sorted[static_cast<size_t>(0.95 * (sorted.size() - 1))];
    const double rate = static_cast<double>(good) / static_cast<double>(angles.size());
    out << std::left << std::setw(24) << path.stem().string() << std::right << std::setw(8)
        << angles.size() << std::setw(12) << F(Median(angles), 2) << " deg" << std::setw(8)
        << F(p95, 1) << " deg" << std::setw(14) << F(100 * rate, 2) << " %" << std::setw(9)
        << F(100 * ceiling, 2) << " %\n";
    json["normals"].push_back({{"object", path.stem().string()},
                               {"points", angles.size()},
                               {"median_deg", Median(angles)},
                               {"p95_deg", p95},
                               {"oriented", rate},
                               {"ceiling", ceiling}});

    // --- 2. Robustness: plan on estimated normals, rebuild with the true ones ----------------
    for (const RobustnessSetting& s : settings) {
      Tally t;
      try {
        t = PlanAndJudge(ns.cloud, ns.true_normals, po, s, grasps_per_mesh, seed, checker);
      } catch (const std::invalid_argument& e) {
        err << "fcgrasp bench frontend: " << path.stem().string() << ", " << s.name << ": "
            << e.what() << "\n";
        continue;
      }
      robust[s.name].Add(t);
      if (!is_thin) robust_open[s.name].Add(t);
      if (&s == &settings[0]) {
        t.ideal.orientation_floor =
            OrientationFalseExclusionFloor(other_side, noise, 0.95, t.usable_share);
        per_object.emplace_back(path.stem().string(), t);
      }
    }
  }
  const double pooled_rate = static_cast<double>(oriented) / static_cast<double>(total);
  out << "all objects: median angle " << F(Median(all_angles), 2) << " deg (target <= 5), "
      << F(100 * pooled_rate, 2) << " % oriented outward (target >= 99)\n";
  const double open_rate =
      open_total ? static_cast<double>(open_oriented) / static_cast<double>(open_total) : 0.0;
  out << "objects whose ceiling is >= 99.5 %: median angle " << F(Median(open_angles), 2)
      << " deg, " << F(100 * open_rate, 2) << " % oriented outward\n";
  if (!thin.empty()) {
    out << "thin walls (ceiling < 99.5 %: the two sides of a wall closer than the noise can"
           " separate):";
    for (const std::string& t : thin) out << ' ' << t;
    out << "\n";
  }
  out << "(ceiling: the best outward rate any estimator can reach from positions with this"
         " noise, mean of Phi(t / 2 sigma) over the points, t = distance to the surface's other"
         " side)\n\n";
  json["normals_median_deg_without_thin_walls"] = Median(open_angles);
  json["normals_oriented_without_thin_walls"] = open_rate;
  json["normals_median_deg"] = Median(all_angles);
  json["normals_oriented"] = pooled_rate;
  json["robustness"] = ordered_json::object();
  json["robustness_objects"] = ordered_json::array();

  out << "== Robustness: " << grasps_per_mesh
      << " grasps per object planned on estimated normals (4 fingers, mu 0.5, m 3), rebuilt with"
         " the TRUE normals at the same contacts and checked exactly\n"
      << "object                  holds (m 3)           m 32      excluded: inward? / error"
         "   median tolerance  bound covers  tightness  false excl.\n";
  for (const auto& [name, t] : per_object) {
    out << std::left << std::setw(22) << name << std::right << std::setw(20)
        << Percent(t.closing, t.planned) << std::setw(9) << F(100 * t.RateFine(), 1) << " %"
        << std::setw(10) << t.excluded_orientation << " / " << std::setw(4)
        << t.excluded_normal_error << " of " << std::setw(4) << t.points << std::setw(12)
        << F(Median(t.tolerance_deg), 2) << " deg" << std::setw(10)
        << F(100.0 * t.Coverage(), 1) << " %" << std::setw(11) << F(t.Tightness(), 2)
        << std::setw(11) << F(100.0 * t.FalseExclusions(), 1) << " %\n";
    json["robustness_objects"].push_back(
        {{"object", name},
         {"planned", t.planned},
         {"closing", t.closing},
         {"rate", t.Rate()},
         {"rate_m32", t.RateFine()},
         {"points", t.points},
         {"excluded_orientation", t.excluded_orientation},
         {"excluded_normal_error", t.excluded_normal_error},
         {"median_tolerance_deg", Median(t.tolerance_deg)},
         {"bound_coverage", t.Coverage()},
         {"bound_tightness", t.Tightness()},
         {"false_exclusions", t.FalseExclusions()},
         {"roughness_median_deg", Median(t.roughness_deg)},
         {"roughness_p90_deg", Quantile(t.roughness_deg, 0.9)},
         {"resolved_coverage", t.ResolvedCoverage()},
         {"resolved_tightness", t.ResolvedTightness()},
         {"ideal_coverage", t.ideal.coverage},
         {"ideal_tightness", t.ideal.tightness},
         {"ideal_false_exclusions", t.ideal.false_exclusions},
         {"ideal_least_false_exclusions", t.ideal.least_false_exclusions},
         {"ideal_least_loose", t.ideal.least_loose},
         {"orientation_false_exclusion_floor", t.ideal.orientation_floor}});
  }
  {
    // The bounds' targets, object by object: coverage >= 95 %, tightness <= 3, false
    // exclusions <= 10 % of the points.
    double worst_coverage = 1.0, worst_tightness = 0.0, worst_false = 0.0;
    std::pair<double, double> resolved_figures;
    for (const auto& [name, t] : per_object) {
      worst_coverage = std::min(worst_coverage, t.Coverage());
      worst_tightness = std::max(worst_tightness, t.Tightness());
      worst_false = std::max(worst_false, t.FalseExclusions());
    }
    out << "bounds, worst object: coverage " << F(100 * worst_coverage, 1) << " % (target >= 95: "
        << Met(worst_coverage >= 0.95) << "), tightness " << F(worst_tightness, 2)
        << " (target <= 3: " << Met(worst_tightness <= 3) << "), false exclusions "
        << F(100 * worst_false, 1) << " % (target <= 10: " << Met(worst_false <= 0.10) << ")\n"
        << "(tightness: the median bound over the median true error; false exclusions: points"
           " left out as contacts whose true error is below the friction angle)\n";
    // The same on the objects whose targets the ideal estimator can reach.
    double reach_coverage = 1.0, reach_tightness = 0.0, reach_false = 0.0;
    int within_reach = 0;
    for (const auto& [name, t] : per_object) {
      if (t.ideal.Unreachable()) continue;
      ++within_reach;
      reach_coverage = std::min(reach_coverage, t.Coverage());
      reach_tightness = std::max(reach_tightness, t.Tightness());
      reach_false = std::max(reach_false, t.FalseExclusions());
    }
    out << "bounds, worst of the " << within_reach
        << " objects within an ideal estimator's reach (below): coverage "
        << F(100 * reach_coverage, 1) << " %, tightness " << F(reach_tightness, 2)
        << ", false exclusions " << F(100 * reach_false, 1) << " %\n";
    // What the faces' own roughness leaves to any bound: the true error against the face
    // normal includes the facets' turning below the noise's resolution.
    out << "\nthe faces' roughness (each face normal's angle to the mean normal of the samples"
           " on its side within "
        << F(3 * kBenchNoise * 1000, 0)
        << " mm, the finest scale the noise resolves), the bounds against that mean normal, and"
           " the face normals' bounds of an ideal estimator (ideal_bounds.h)\n"
        << "object                  roughness median / 90th pct   bound covers  tightness"
           "   ideal: covers  tightness  false excl.   least false excl. / loose   orientation\n";
    double worst_resolved = 1.0, worst_resolved_tightness = 0.0;
    std::vector<std::string> beyond_ideal, unsettled;
    for (const auto& [name, t] : per_object) {
      out << std::left << std::setw(22) << name << std::right << std::setw(14)
          << F(Median(t.roughness_deg), 1) << " / " << std::setw(5)
          << F(Quantile(t.roughness_deg, 0.9), 1) << " deg" << std::setw(12)
          << F(100.0 * t.ResolvedCoverage(), 1) << " %" << std::setw(11)
          << F(t.ResolvedTightness(), 2) << std::setw(13) << F(100.0 * t.ideal.coverage, 1)
          << " %" << std::setw(11) << F(t.ideal.tightness, 2) << std::setw(11)
          << F(100.0 * t.ideal.false_exclusions, 1) << " %" << std::setw(14)
          << F(100.0 * t.ideal.least_false_exclusions, 1) << " % / " << std::setw(5)
          << F(100.0 * t.ideal.least_loose, 1) << " %" << std::setw(12)
          << F(100.0 * t.ideal.orientation_floor, 1) << " %\n";
      worst_resolved = std::min(worst_resolved, t.ResolvedCoverage());
      if (t.ideal.Unreachable()) beyond_ideal.push_back(name);
      if (!t.ideal.Unreachable() && !t.ideal.Met()) unsettled.push_back(name);
      worst_resolved_tightness = std::max(worst_resolved_tightness, t.ResolvedTightness());
    }
    out << "against the resolved normal, worst object: coverage " << F(100 * worst_resolved, 1)
        << " %, tightness " << F(worst_resolved_tightness, 2)
        << " (reported; the targets above are against the face normals)\n"
        << "(ideal: an estimator that knew its own error against that mean normal exactly, and"
           " the faces' mean roughness within 6 mm of each point, not each face's own turn; its"
           " bound is that error plus an allowance per 100 cells of like roughness and like own"
           " error, chosen to"
           " cover 95 % and come nearest tightness 3 and false exclusions 10 %; least: the exact"
           " floors of any such allowances at 95 % coverage, of the false exclusions and of the"
           " share of bounds above 3 times the median error, which tightness 3 allows at 50 %;"
           " orientation: the least false exclusions that covering 95 % costs any estimator"
           " that cannot tell a thin wall's sides apart, expected, ideal_bounds.h)\n"
        << "objects where the bound targets are out of the ideal estimator's reach (a floor"
           " misses them): ";
    for (const std::string& name : beyond_ideal) out << name << " ";
    out << (beyond_ideal.empty() ? "none" : "") << "; not settled (no allowances found that meet"
        << " both, no floor rules them out): ";
    for (const std::string& name : unsettled) out << name << " ";
    out << (unsettled.empty() ? "none\n" : "\n");
    resolved_figures = {worst_resolved, worst_resolved_tightness};
    json["bound_targets"] = {{"within_reach", within_reach},
                             {"worst_coverage_within_reach", reach_coverage},
                             {"worst_tightness_within_reach", reach_tightness},
                             {"worst_false_exclusions_within_reach", reach_false},
                             {"worst_coverage", worst_coverage},
                             {"worst_tightness", worst_tightness},
                             {"worst_false_exclusions", worst_false},
                             {"worst_resolved_coverage", resolved_figures.first},
                             {"worst_resolved_tightness", resolved_figures.second}};
  }
  out << "\nsetting                        all objects (m 3)    m 32     without thin walls"
         "   median tolerance  grasps/s\n";
  for (const RobustnessSetting& s : settings) {
    const Tally& t = robust[s.name];
    const Tally& u = robust_open[s.name];
    out << std::left << std::setw(28) << s.name << std::right << std::setw(20)
        << Percent(t.closing, t.planned) << std::setw(9) << F(100 * t.RateFine(), 1) << " %"
        << std::setw(22) << Percent(u.closing, u.planned) << std::setw(12)
        << F(Median(t.tolerance_deg), 2) << " deg" << std::setw(10) << F(t.PerSecond(), 1)
        << "\n";
    json["robustness"][s.name] = {{"planned", t.planned},
                                  {"closing", t.closing},
                                  {"rate", t.Rate()},
                                  {"rate_m32", t.RateFine()},
                                  {"rate_without_thin_walls", u.Rate()},
                                  {"median_tolerance_deg", Median(t.tolerance_deg)},
                                  {"grasps_per_second", t.PerSecond()},
                                  {"seconds", t.seconds}};
  }
  const Tally& now = robust[settings[0].name];
  const Tally& before = robust[settings[1].name];
  const double speed_ratio = before.PerSecond() > 0 ? now.PerSecond() / before.PerSecond() : 0.0;
  out << "defaults, all objects pooled: " << F(100 * now.Rate(), 1) << " % hold (target >= 98: "
      << Met(now.Rate() >= 0.98) << "); without thin walls "
      << F(100 * robust_open[settings[0].name].Rate(), 1) << " % (target >= 99.5: "
      << Met(robust_open[settings[0].name].Rate() >= 0.995) << ")\n"
      << "grasps found per second at defaults: " << F(now.PerSecond(), 1) << " against "
      << F(before.PerSecond(), 1) << " before, " << F(100 * speed_ratio, 0)
      << " % (target >= 50: " << Met(speed_ratio >= 0.5) << ")\n\n";
  json["robustness_targets"] = {{"pooled_rate", now.Rate()},
                                {"without_thin_walls_rate", robust_open[settings[0].name].Rate()},
                                {"speed_ratio", speed_ratio}};

  // --- 3. Unoriented file normals -----------------------------------------------------------------
  // Each mesh's clean surface samples written as an oriented point set, once with the true
  // normals and once with each normal's sign a coin toss (PCA normals never oriented), planned
  // at defaults: the file's normals, checked against the front end's orientation.
  {
    out << "== Files with unoriented normals: " << grasps_per_mesh
        << " grasps per object at defaults from clean samples with true normals, and from the same"
           " with each sign a coin toss\n"
        << "object                  oriented copy: holding   unoriented: holding   disagreeing"
           "   re-oriented  stop\n";
    int requested = 0, ok_oriented = 0, ok_unoriented = 0;
    bool any_limit = false;
    ordered_json rows = ordered_json::array();
    for (const auto& path : meshes) {
      const frontend::Surface mesh = frontend::LoadSurface(path.string());
      const frontend::SurfaceSamples clean =
          frontend::SampleSurface(mesh.points, mesh.triangles, samples, seed);
      frontend::Surface oriented_copy;
      oriented_copy.points = clean.points;
      oriented_copy.normals = clean.normals;
      frontend::Surface coin = oriented_copy;
      std::mt19937_64 gen(seed ^ 0x5bd1e995ULL);
      for (Eigen::Index i = 0; i < coin.normals.cols(); ++i) {
        if (gen() & 1) coin.normals.col(i) *= -1.0;
      }
      int holding[2] = {0, 0};
      std::string stop;
      frontend::PipelineReport report;
      for (int variant = 0; variant < 2; ++variant) {
        frontend::PipelineOptions po;
        po.threads = 2;
        const frontend::PreparedObject obj = frontend::PrepareObject(variant ? coin : oriented_copy, po);
        ObjectModelOptions mo;
        mo.torque_reference = obj.torque_reference;
        mo.torque_scale = obj.torque_scale;
        SynthesisOptions so;
        so.grasps = grasps_per_mesh;
        so.seed = seed;
        const SynthesisResult r =
            PlanGrasps(ObjectModel(obj.points, obj.normals, mo, obj.uncertainty), so);
        Eigen::Matrix3Xd truth(3, obj.points.cols());
        for (Eigen::Index k = 0; k < obj.points.cols(); ++k) {
          truth.col(k) = clean.normals.col(obj.source_index[k]);
        }
        const ObjectModel real(obj.points, truth, mo);
        const FrictionCone cone(so.mu, so.cone_edges);
        for (const Grasp& g : r.grasps) {
          holding[variant] += checker.Check(RebuiltWrenches(real, g, cone)).force_closure;
        }
        any_limit = any_limit || r.stop_reason == StopReason::kTimeLimit;
        if (variant) {
          stop = r.stop_reason == StopReason::kFoundAll ? "found all" : Describe(r.stop_reason, so);
          report = obj.report;
        }
      }
      requested += grasps_per_mesh;
      ok_oriented += holding[0];
      ok_unoriented += holding[1];
      out << std::left << std::setw(22) << path.stem().string() << std::right << std::setw(22)
          << Percent(holding[0], grasps_per_mesh) << std::setw(22)
          << Percent(holding[1], grasps_per_mesh) << std::setw(13)
          << report.file_normals_disagreeing << std::setw(13)
          << (report.file_normals_reoriented ? "yes" : "no") << "  " << stop << "\n";
      rows.push_back({{"object", path.stem().string()},
                      {"holding_oriented", holding[0]},
                      {"holding_unoriented", holding[1]},
                      {"disagreeing", report.file_normals_disagreeing},
                      {"reoriented", report.file_normals_reoriented}});
    }
    const double a = requested ? 1.0 * ok_oriented / requested : 0.0;
    const double b = requested ? 1.0 * ok_unoriented / requested : 0.0;
    out << "success (grasps that hold with the true normals, of those requested): oriented "
        << F(100 * a, 1) << " %, unoriented " << F(100 * b, 1) << " % (target within 2 points: "
        << Met(std::abs(a - b) <= 0.02 + 1e-9) << "); time limit reached: " << (any_limit ? "yes" : "no")
        << " (target no: " << Met(!any_limit) << ")\n\n";
    json["unoriented_files"] = {{"objects", rows},
                                {"success_oriented", a},
                                {"success_unoriented", b},
                                {"time_limit_reached", any_limit}};
  }

  // --- 4. Speed ---------------------------------------------------------------------------------
  const int runs = quick ? 2 : 5;
  const std::filesystem::path scene = data / "scans" / "table_scene_mug_stereo_textured.pcd";
  ordered_json speed = ordered_json::object();
  if (std::filesystem::exists(scene)) {
    std::vector<double> times, plan_times, prep_times;
    size_t found = 0, cluster_points = 0;
    for (int run = 0; run < runs; ++run) {
      const auto t0 = Clock::now();
      const frontend::Surface s = frontend::LoadSurface(scene.string());
      frontend::PipelineOptions po;
      po.remove_plane = true;
      po.cluster = frontend::ClusterChoice::kLargest;
      po.threads = 2;
      const frontend::PreparedObject obj = frontend::PrepareObject(s, po);
      prep_times.push_back(MsSince(t0));
      ObjectModelOptions mo;
      mo.torque_reference = obj.torque_reference;
      mo.torque_scale = obj.torque_scale;
      const ObjectModel model(obj.points, obj.normals, mo);
      SynthesisOptions so;
      so.grasps = 10;
      so.threads = 2;
      so.seed = seed;
      const auto tp = Clock::now();
      const SynthesisResult r = PlanGrasps(model, so);
      plan_times.push_back(MsSince(tp));
      times.push_back(MsSince(t0));
      found = r.grasps.size();
      cluster_points = static_cast<size_t>(obj.report.object_points);
    }
    out << "== Speed, 2 threads, median of " << runs << " runs\n"
        << "mug scan (307,200 points, organised): load + table removal + clustering ("
        << cluster_points << " points kept) + normals + completion (the default): " << F(Median(prep_times), 1)
        << " ms; planning " << found << " of 10 grasps: " << F(Median(plan_times), 1)
        << " ms; total " << F(Median(times), 1) << " ms (target <= 1000)\n";
    speed["mug_scene_total"] = Median(times);
    speed["mug_scene_prepare"] = Median(prep_times);
    speed["mug_scene_plan"] = Median(plan_times);
    speed["mug_scene_grasps"] = found;
  }
  // A 100k-vertex mesh: a YCB mesh with each triangle split in four, twice (midpoint
  // subdivision), written as binary PLY and read back as a user's file would be.
  if (!meshes.empty()) {
    frontend::Surface m = frontend::LoadSurface(meshes[0].string());
    for (int level = 0; level < 2; ++level) {
      std::map<std::pair<int, int>, int> mid;
      std::vector<Eigen::Vector3d> pts;
      for (Eigen::Index i = 0; i < m.points.cols(); ++i) pts.push_back(m.points.col(i));
      auto midpoint = [&](int a, int b) {
        const std::pair<int, int> key(std::min(a, b), std::max(a, b));
        auto it = mid.find(key);
        if (it != mid.end()) return it->second;
        pts.push_back(0.5 * (pts[a] + pts[b]));
        return mid[key] = static_cast<int>(pts.size()) - 1;
      };
      std::vector<Eigen::Vector3i> tris;
      for (const Eigen::Vector3i& t : m.triangles) {
        const int ab = midpoint(t[0], t[1]), bc = midpoint(t[1], t[2]), ca = midpoint(t[2], t[0]);
        tris.push_back({t[0], ab, ca});
        tris.push_back({ab, t[1], bc});
        tris.push_back({ca, bc, t[2]});
        tris.push_back({ab, bc, ca});
      }
      m.points.resize(3, static_cast<Eigen::Index>(pts.size()));
      for (size_t i = 0; i < pts.size(); ++i) m.points.col(i) = pts[i];
      m.triangles = std::move(tris);
    }
    const std::filesystem::path big =
        std::filesystem::temp_directory_path() / "fcgrasp_bench_100k.ply";
    {
      std::ofstream f(big, std::ios::binary);
      f << "ply\nformat binary_little_endian 1.0\nelement vertex " << m.points.cols()
        << "\nproperty float x\nproperty float y\nproperty float z\nelement face "
        << m.triangles.size() << "\nproperty list uchar int vertex_indices\nend_header\n";
      for (Eigen::Index i = 0; i < m.points.cols(); ++i) {
        const Eigen::Vector3f p = m.points.col(i).cast<float>();
        f.write(reinterpret_cast<const char*>(p.data()), 12);
      }
      for (const Eigen::Vector3i& t : m.triangles) {
        const unsigned char three = 3;
        f.write(reinterpret_cast<const char*>(&three), 1);
        f.write(reinterpret_cast<const char*>(t.data()), 12);
      }
    }
    std::vector<double> times;
    size_t found = 0;
    for (int run = 0; run < runs; ++run) {
      const auto t0 = Clock::now();
      const frontend::Surface s = frontend::LoadSurface(big.string());
      frontend::PipelineOptions po;
      const frontend::PreparedObject obj = frontend::PrepareObject(s, po);
      ObjectModelOptions mo;
      mo.torque_reference = obj.torque_reference;
      mo.torque_scale = obj.torque_scale;
      SynthesisOptions so;
      so.grasps = 10;
      so.threads = 2;
      so.seed = seed;
      found = PlanGrasps(ObjectModel(obj.points, obj.normals, mo), so).grasps.size();
      times.push_back(MsSince(t0));
    }
    std::filesystem::remove(big);
    out << meshes[0].stem().string() << " subdivided to " << m.points.cols() << " vertices, "
        << m.triangles.size() << " faces (binary PLY): load + face normals + downsampling + "
        << found << " of 10 grasps: " << F(Median(times), 1) << " ms (target <= 1000)\n";
    speed["mesh_100k_total"] = Median(times);
    speed["mesh_100k_vertices"] = m.points.cols();
    speed["mesh_100k_grasps"] = found;
  }
  json["speed_ms"] = std::move(speed);
  // The document and its sections one member per line.
  if (!WriteBenchJson(json_path, json, "frontend", err)) return 2;
  return 0;
}

}  // namespace fcgrasp::bench
