// `fcgrasp bench hand` (hand_bench.h): the reference hand on the YCB meshes, each placed grasp
// checked apart from the search that found it.
#include "bench/hand_bench.h"

#include <algorithm>
#include <chrono>
#include <cmath>
#include <filesystem>
#include <iomanip>
#include <limits>
#include <nlohmann/json.hpp>
#include <ostream>
#include <sstream>

#include "bench/figures.h"
#include "cli/arguments.h"
#include "cli/output_file.h"
#include "fcgrasp/exact_checker.h"
#include "fcgrasp/frontend/cloud_pipeline.h"
#include "fcgrasp/frontend/surface.h"
#include "fcgrasp/hand/hand_collision.h"
#include "fcgrasp/hand/hand_grasps.h"
#include "fcgrasp/hand/pre_grasp.h"

namespace fcgrasp::bench {
namespace {

using cli::UsageError;
using nlohmann::ordered_json;

// The tests' clearance less 0.5 mm: a re-check that the search's own 2 mm cannot have rounded.
constexpr double kCheckClearance = 0.0015;
constexpr double kTipTolerance = 1e-3;  // metres: a tip centre from p + r n

// A mesh standing at the origin, as the singleview bench stands it (z up, lowest point at 0),
// and the model the planner works on (the front end's defaults: face normals, 3000 points).
struct Object {
  std::string name;
  Eigen::Matrix3Xd vertices;
  frontend::PreparedObject prepared;
};

Object LoadObject(const std::filesystem::path& path) {
  Object o;
  o.name = path.stem().string();
  frontend::Surface mesh = frontend::LoadSurface(path.string());
  const Eigen::Vector3d lo = mesh.points.rowwise().minCoeff(), hi = mesh.points.rowwise().maxCoeff();
  mesh.points.colwise() += Eigen::Vector3d(-(lo.x() + hi.x()) / 2, -(lo.y() + hi.y()) / 2, -lo.z());
  o.vertices = mesh.points;
  frontend::PipelineOptions po;
  po.keep_object_points = true;  // the hand's obstacle: the mesh at full resolution
  o.prepared = frontend::PrepareObject(mesh, po);
  return o;
}

// What the checks found of one placed grasp; empty when it passes them all.
std::string Check(const hand::HandModel& hand, const ObjectModel& model, const Grasp& grasp,
                  const hand::HandPlacement& placed, const Eigen::Matrix3Xd& vertices,
                  const std::optional<Eigen::Vector4d>& table) {
  for (size_t c = 0; c < grasp.contacts.size(); ++c) {
    const int f = placed.finger[c];
    const hand::Finger& finger = hand.fingers()[static_cast<size_t>(f)];
    const Eigen::VectorXd& q = placed.joints[static_cast<size_t>(f)];
    if ((q.array() < finger.lower.array() - 1e-12).any() ||
        (q.array() > finger.upper.array() + 1e-12).any()) {
      return finger.tip_link + "'s joints outside their limits";
    }
    const Eigen::Vector3d target = model.points().col(grasp.contacts[c]) +
                                   finger.tip_radius * model.normals().col(grasp.contacts[c]);
    const double off = (placed.palm * hand.TipCentre(f, q) - target).norm();
    if (off > kTipTolerance + 1e-9) {
      return finger.tip_link + " " + F(1000 * off, 2) + " mm from its target";
    }
    // The pre-grasp: within the limits, the tip 2 cm further back along the normal.
    if (placed.pre_grasp.size() != hand.fingers().size()) return "no pre-grasp";
    const Eigen::VectorXd& open = placed.pre_grasp[static_cast<size_t>(f)];
    if ((open.array() < finger.lower.array() - 1e-12).any() ||
        (open.array() > finger.upper.array() + 1e-12).any()) {
      return finger.tip_link + "'s pre-grasp joints outside their limits";
    }
    const Eigen::Vector3d back =
        target + hand::kPreGraspStandoff * model.normals().col(grasp.contacts[c]);
    const double back_off = (placed.palm * hand.TipCentre(f, open) - back).norm();
    if (back_off > kTipTolerance + 1e-9) {
      return finger.tip_link + " " + F(1000 * back_off, 2) + " mm from its pre-grasp target";
    }
  }
  if (!ExactClosureChecker().Check(GraspWrenches(model, grasp)).force_closure) {
    return "not force closure by the exact checker";
  }
  hand::CollisionOptions collision;
  collision.clearance = kCheckClearance;
  collision.table = table;
  const std::string hit = hand::FindCollision(hand, placed, vertices, collision);
  if (!hit.empty()) return "collides with the mesh's vertices: " + hit;
  hand::HandPlacement open = placed;
  open.joints = placed.pre_grasp;
  const std::string open_hit = hand::FindCollision(hand, open, vertices, collision);
  return open_hit.empty() ? "" : "the pre-grasp collides with the mesh's vertices: " + open_hit;
}

struct Run {
  int placed = 0, tried = 0, failed_checks = 0;
  double first_s = std::numeric_limits<double>::infinity(), seconds = 0.0;
  std::string first_failure;
};

Run PlaceOn(const hand::HandModel& hand, const Object& o, bool on_table, double seconds,
            int grasps) {
  ObjectModelOptions mo;
  mo.torque_reference = o.prepared.torque_reference;
  mo.torque_scale = o.prepared.torque_scale;
  const ObjectModel model(o.prepared.points, o.prepared.normals, mo);
  SynthesisOptions so;
  so.fingers = static_cast<int>(hand.fingers().size());
  so.grasps = grasps;
  so.time_limit_s = seconds;
  so.threads = 1;
  hand::PlacementOptions placement;
  if (on_table) placement.collision.table = Eigen::Vector4d(0, 0, 1, 0);
  const auto t0 = std::chrono::steady_clock::now();
  const hand::HandGrasps found =
      hand::PlanHandGrasps(model, so, hand, placement, &o.prepared.object_points);
  Run r;
  r.seconds = std::chrono::duration<double>(std::chrono::steady_clock::now() - t0).count();
  r.placed = static_cast<int>(found.placements.size());
  r.tried = found.tried;
  r.first_s = found.first_s;
  for (size_t g = 0; g < found.placements.size(); ++g) {
    const std::string why = Check(hand, model, found.result.grasps[g], found.placements[g],
                                  o.vertices, placement.collision.table);
    if (!why.empty()) {
      ++r.failed_checks;
      if (r.first_failure.empty()) r.first_failure = why;
    }
  }
  return r;
}

}  // namespace

int RunBenchHand(const std::vector<std::string>& args, std::ostream& out, std::ostream& err) {
  std::filesystem::path data = "../shared/data";
  std::string json_path, hand_path = "data/hands/allegro_left.urdf";
  double seconds = 1.0;
  bool quick = false;
  try {
    cli::ArgCursor cursor(args, 1);
    while (cursor.Next()) {
      const std::string& arg = cursor.arg();
      if (cursor.IsHelp()) {
        out << "usage: fcgrasp bench hand [--data DIR] [--hand URDF] [--seconds S] [--quick]\n"
               "                          [--json FILE]\n"
               "The reference hand (default data/hands/allegro_left.urdf) on the YCB meshes of\n"
               "DIR/ycb, free-floating and on a table, S seconds per object (default 1), one\n"
               "thread; each placed grasp checked apart from the search (forward kinematics,\n"
               "limits, exact force closure, collisions with the mesh's vertices; the pre-grasp's\n"
               "tips 2 cm back, its limits and collisions).\n";
        return 0;
      } else if (arg == "--data") {
        data = cursor.Value();
      } else if (arg == "--hand") {
        hand_path = cursor.Value();
      } else if (arg == "--seconds") {
        seconds = cursor.Number<double>();
        cli::Require(seconds > 0 && std::isfinite(seconds), arg, "finite and > 0", seconds);
      } else if (arg == "--quick") {
        quick = true;
      } else if (arg == "--json") {
        json_path = cursor.Value();
      } else {
        throw UsageError("unknown option '" + arg + "'");
      }
    }
    if (!json_path.empty()) cli::RequireWritable("--json", json_path);
  } catch (const UsageError& e) {
    err << "fcgrasp bench hand: " << e.what() << " (see fcgrasp bench hand --help)\n";
    return 2;
  }
  std::optional<hand::HandModel> hand;
  try {
    hand.emplace(hand::HandModel::FromUrdfFile(hand_path));
  } catch (const std::exception& e) {
    err << "fcgrasp bench hand: --hand " << hand_path << ": " << e.what() << "\n";
    return 2;
  }
  const std::filesystem::path ycb = data / "ycb";
  std::vector<std::filesystem::path> meshes;
  if (std::filesystem::is_directory(ycb)) {
    for (const auto& e : std::filesystem::directory_iterator(ycb)) {
      if (e.path().extension() == ".ply") meshes.push_back(e.path());
    }
  }
  if (meshes.empty()) {
    err << "fcgrasp bench hand: no YCB meshes at '" << ycb.string() << "' (pass --data DIR)\n";
    return 2;
  }
  std::sort(meshes.begin(), meshes.end());
  if (quick) {
    // Two of the meshes the hand reached within 1 s when it came in, so that the checks see
    // placements.
    std::vector<std::filesystem::path> some;
    for (const auto& m : meshes) {
      const std::string stem = m.stem().string();
      if (stem.find("banana") != std::string::npos || stem.find("bleach") != std::string::npos) {
        some.push_back(m);
      }
    }
    meshes = some.empty() ? std::vector<std::filesystem::path>(meshes.begin(), meshes.begin() + 1)
                          : some;
  }
  constexpr int kGrasps = 5;
  out << "== " << hand->name() << " (" << hand_path << ") on " << meshes.size()
      << " YCB meshes, " << seconds << " s and at most " << kGrasps
      << " hand grasps per object and variant, one thread\n"
      << "object                 variant   placed  tried  first (s)  checks failed\n";
  ordered_json json;
  json["hand"] = hand->name();
  json["seconds"] = seconds;
  ordered_json objects = ordered_json::array();
  struct Pool {
    int objects = 0, with_one = 0, with_five = 0, placed = 0, failed = 0;
    double seconds = 0.0;
    std::vector<double> first, first_all;
  } pools[2];
  for (const std::filesystem::path& path : meshes) {
    Object o;
    try {
      o = LoadObject(path);
    } catch (const std::exception& e) {
      err << "fcgrasp bench hand: " << path.string() << ": " << e.what() << "\n";
      return 2;
    }
    for (int v = 0; v < 2; ++v) {
      const Run r = PlaceOn(*hand, o, v == 1, seconds, kGrasps);
      Pool& p = pools[v];
      ++p.objects;
      p.with_one += r.placed >= 1;
      p.with_five += r.placed >= kGrasps;
      p.placed += r.placed;
      p.failed += r.failed_checks;
      p.seconds += r.seconds;
      if (std::isfinite(r.first_s)) p.first.push_back(r.first_s);
      p.first_all.push_back(r.first_s);  // never (infinite) without a grasp
      out << std::left << std::setw(23) << o.name << std::setw(10) << (v ? "on table" : "free")
          << std::right << std::setw(6) << r.placed << std::setw(7) << r.tried << std::setw(11)
          << (std::isfinite(r.first_s) ? F(r.first_s, 3) : std::string("-")) << std::setw(15)
          << r.failed_checks << (r.first_failure.empty() ? "" : "  (" + r.first_failure + ")")
          << "\n";
      objects.push_back({{"object", o.name},
                         {"variant", v ? "table" : "free"},
                         {"placed", r.placed},
                         {"tried", r.tried},
                         {"first_s", std::isfinite(r.first_s) ? ordered_json(r.first_s) : ordered_json()},
                         {"seconds", r.seconds},
                         {"failed_checks", r.failed_checks}});
    }
  }
  json["objects"] = objects;
  ordered_json pooled = ordered_json::object();
  bool checks_ok = true;
  for (int v = 0; v < 2; ++v) {
    const Pool& p = pools[v];
    const char* name = v ? "on a table" : "free-floating";
    double mean = 0.0;
    for (double t : p.first) mean += t / static_cast<double>(p.first.size());
    // The median over every object, one without a grasp counting as never; the mean and the
    // 95th percentile over those with one.
    std::vector<double> all = p.first_all;  // the lower middle: no interpolation with "never"
    std::sort(all.begin(), all.end());
    const double median = all.empty() ? std::numeric_limits<double>::infinity()
                                      : all[(all.size() - 1) / 2];
    const double p95 = Quantile(p.first, 0.95);
    const bool five_ok = 10 * p.with_five >= 9 * p.objects;
    const bool first_ok = median <= 0.2;
    checks_ok = checks_ok && p.failed == 0;
    out << name << ": " << p.with_one << " of " << p.objects << " objects with a hand grasp, "
        << p.with_five << " with " << kGrasps << " within " << seconds
        << " s (target >= 9 of 10: " << Met(five_ok) << ")\n"
        << name << ": first hand grasp, median over the " << p.objects << " objects "
        << (std::isfinite(median) ? F(median, 3) + " s" : std::string("never"))
        << " (target <= 0.2 s: " << Met(first_ok) << "); over the " << p.first.size()
        << " with one: mean " << (p.first.empty() ? std::string("-") : F(mean, 3))
        << " s, 95th percentile " << (p.first.empty() ? std::string("-") : F(p95, 3)) << " s\n"
        << name << ": " << p.placed << " hand grasps in " << F(p.seconds, 2) << " s = "
        << F(p.seconds > 0 ? p.placed / p.seconds : 0.0, 2) << " grasps/s; " << p.failed
        << " failed a check\n";
    pooled[v ? "table" : "free"] = {{"objects", p.objects},
                                    {"with_one", p.with_one},
                                    {"with_five", p.with_five},
                                    {"placed", p.placed},
                                    {"failed_checks", p.failed},
                                    {"first_mean_s", p.first.empty() ? ordered_json() : ordered_json(mean)},
                                    {"first_median_s", std::isfinite(median) ? ordered_json(median) : ordered_json()},
                                    {"first_p95_s", p.first.empty() ? ordered_json() : ordered_json(p95)},
                                    {"grasps_per_s", p.seconds > 0 ? p.placed / p.seconds : 0.0},
                                    {"targets", {{"five_grasps", five_ok}, {"first_grasp", first_ok}}}};
  }
  out << "every placed grasp passes the checks (tips within 1 mm by forward kinematics, joint "
         "limits, exact force closure, the pre-grasp's tips 2 cm back, no collision of the grasp "
         "or the pre-grasp with the mesh's vertices at "
      << 1000 * kCheckClearance << " mm): " << Met(checks_ok) << "\n"
      << "single views: not measured by this bench yet\n";
  json["pooled"] = pooled;
  json["checks_pass"] = checks_ok;
  if (!WriteBenchJson(json_path, json, "hand", err)) return 2;
  return 0;
}

}  // namespace fcgrasp::bench
