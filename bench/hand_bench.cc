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

#include "bench/depth_camera.h"
#include "bench/figures.h"
#include "cli/arguments.h"
#include "cli/option_table.h"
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

// What --verbose prints of one search: its tries and misses, and the palms it sampled.
std::string SearchSummary(const hand::HandGrasps& found, int grasps, double seconds) {
  return hand::DescribeHandGrasps(found, grasps, seconds) + "; " + std::to_string(found.palms) +
         " palms";
}

struct Run {
  int placed = 0, tried = 0, failed_checks = 0;
  double first_s = std::numeric_limits<double>::infinity(), seconds = 0.0;
  std::string first_failure;
  std::string search;  // what the search says of its tries (DescribeHandGrasps)
};

Run PlaceOn(const hand::HandModel& hand, const Object& o, bool on_table, double seconds,
            int grasps, std::uint64_t seed) {
  ObjectModelOptions mo;
  mo.torque_reference = o.prepared.torque_reference;
  mo.torque_scale = o.prepared.torque_scale;
  const ObjectModel model(o.prepared.points, o.prepared.normals, mo);
  SynthesisOptions so;
  so.fingers = static_cast<int>(hand.fingers().size());
  so.grasps = grasps;
  so.time_limit_s = seconds;
  so.threads = 1;
  so.seed = seed;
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
  r.search = SearchSummary(found, grasps, seconds);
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

// Single views: the singleview bench's camera (depth_camera.h) at 4 of its 16 views, planned as
// a user would (--remove-plane --cluster largest, completed by default).
// What limits the hand there is not the normals' bounds nor the completed points as obstacles
// (measured on the 31 views with contact grasps at seed 1, 18 with a hand grasp): without any
// bound (normal confidence off) 21 of 36 views with contact grasps, 58.3%; without the mirror
// planes' uncertainty in the predicted bounds, 16 of 31; with only the seen points as the hand's
// obstacle, 17 of 31. The failing views spend their second on palms whose fingers' reach
// offers no force-closure set (the drill lying on its side: 279 palms, 5 sets tried). On the
// cracker box at azimuth 100, of 448 palms 245 left a finger nothing to reach and none of the
// other 203 planned a grasp: 143 reached cones all in one half-space, 60 fewer seen points than
// the planner's max_predicted allows for; on the true mesh on a table, 6 of 130 palms planned
// one (71 one-sided). max_predicted 3 or 4 instead of 2 changed no view's outcome.
constexpr double kViewAzimuths[] = {10, 100, 190, 280};
constexpr double kViewElevation = 30;

struct ViewRun {
  bool contact_grasps = false;  // the planner alone gave grasps within the time
  int placed = 0, tried = 0, failed_checks = 0, true_collisions = 0;
  double first_s = std::numeric_limits<double>::infinity();
  std::string first_failure, why;
};

// What --verbose says of a view's completion: its kind and the median normal error bound of
// the seen and of the predicted points (a mirror's uncertainty widens every predicted bound,
// and a contact whose bound nears the friction angle can hold little).
std::string BoundsBySource(const frontend::PreparedObject& prepared) {
  std::vector<double> seen, predicted;
  for (Eigen::Index k = 0; k < prepared.uncertainty.error.size(); ++k) {
    const bool observed = prepared.observed.empty() || prepared.observed[static_cast<size_t>(k)];
    (observed ? seen : predicted).push_back(Degrees(prepared.uncertainty.error(k)));
  }
  std::string out = "completion " + prepared.report.completion + ", median bound: seen " +
                    (seen.empty() ? std::string("-") : F(Median(seen), 1) + " deg");
  if (!predicted.empty()) out += ", predicted " + F(Median(predicted), 1) + " deg";
  return out;
}

// One view of `scene`: the contact grasps, then the hand's, each hand grasp checked on the model
// it was planned on (its points at full resolution, completed ones included, and the removed
// table) and, apart, against the true mesh's vertices.
ViewRun PlaceOnView(const hand::HandModel& hand, const Scene& scene, double azimuth,
                    std::uint64_t seed, double seconds, int grasps, std::uint64_t plan_seed) {
  ViewRun r;
  std::vector<Eigen::Vector3d> hits;
  const frontend::Surface view =
      Render(scene, LookAt(scene.centre, azimuth, kViewElevation), seed, &hits);
  frontend::PipelineOptions po;
  po.remove_plane = true;
  po.cluster = frontend::ClusterChoice::kLargest;
  po.keep_object_points = true;
  frontend::PreparedObject prepared;
  try {
    prepared = frontend::PrepareObject(view, po);
  } catch (const std::exception& e) {
    r.why = e.what();
    return r;
  }
  ObjectModelOptions mo;
  mo.torque_reference = prepared.torque_reference;
  mo.torque_scale = prepared.torque_scale;
  mo.observed = prepared.observed;
  const ObjectModel model(prepared.points, prepared.normals, mo, prepared.uncertainty);
  SynthesisOptions so;
  so.fingers = static_cast<int>(hand.fingers().size());
  so.grasps = grasps;
  so.time_limit_s = seconds;
  so.threads = 1;
  so.seed = plan_seed;
  r.contact_grasps = !PlanGrasps(model, so).grasps.empty();
  if (!r.contact_grasps) return r;
  hand::PlacementOptions placement;
  placement.collision.table = prepared.report.table;
  const hand::HandGrasps found =
      hand::PlanHandGrasps(model, so, hand, placement, &prepared.object_points);
  r.placed = static_cast<int>(found.placements.size());
  r.tried = found.tried;
  r.first_s = found.first_s;
  r.why = SearchSummary(found, grasps, seconds) + ", " + std::to_string(model.size()) + " points (" +
          std::to_string(found.result.stats.excluded_normal_error +
                         found.result.stats.excluded_orientation) +
          " not contacts); " + BoundsBySource(prepared);
  hand::CollisionOptions truth;
  truth.clearance = kCheckClearance;
  for (size_t g = 0; g < found.placements.size(); ++g) {
    const std::string why = Check(hand, model, found.result.grasps[g], found.placements[g],
                                  prepared.object_points, placement.collision.table);
    if (!why.empty()) {
      ++r.failed_checks;
      if (r.first_failure.empty()) r.first_failure = why;
    }
    r.true_collisions +=
        !hand::FindCollision(hand, found.placements[g], scene.vertices, truth).empty();
  }
  return r;
}

}  // namespace

int RunBenchHand(const std::vector<std::string>& args, std::ostream& out, std::ostream& err) {
  std::filesystem::path data = "../shared/data";
  std::string json_path, hand_path = "data/hands/allegro_left.urdf";
  std::string only;
  double seconds = 1.0;
  std::uint64_t seed = SynthesisOptions{}.seed;
  bool quick = false, verbose = false;
  try {
    cli::OptionTable t(
        "usage: fcgrasp bench hand [options]",
        "The reference hand (default data/hands/allegro_left.urdf) on the YCB meshes of\n"
        "DIR/ycb, free-floating and on a table, S seconds per object (default 1), one\n"
        "thread; each placed grasp checked apart from the search (forward kinematics,\n"
        "limits, exact force closure, collisions with the mesh's vertices; the pre-grasp's\n"
        "tips 2 cm back, its limits and collisions).",
        "");
    t.Group("options");
    t.Value("--data", "DIR", "the shared data set (default ../shared/data)",
            [&data](const std::string& v) { data = v; });
    t.Value("--hand", "URDF", "the hand (default data/hands/allegro_left.urdf)",
            [&hand_path](const std::string& v) { hand_path = v; });
    t.Number("--seconds", "S", "the search's time per object (default 1)", &seconds,
             cli::Range<double>{[](double s) { return s > 0 && std::isfinite(s); },
                                "finite and > 0"});
    t.Flag("--quick", "fewer objects (seconds, for tests); figures are then rough",
           [&quick] { quick = true; });
    t.Value("--json", "FILE", "the figures as JSON", [&json_path](const std::string& v) {
      json_path = v;
    });
    t.Value("--only", "NAME", "only the meshes whose names hold NAME",
            [&only](const std::string& v) { only = v; });
    t.Flag("--verbose",
           "under each object's row, what the search tried and missed; under each view's, also "
           "the completion it took and its points' median normal error bounds",
           [&verbose] { verbose = true; });
    t.Number("--seed", "N", "the planner's seed (default 1; the views are the same)", &seed);
    if (!t.Parse(std::vector<std::string>(args.begin() + 1, args.end()))) {
      out << t.Usage();
      return 0;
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
      if (e.path().extension() == ".ply" &&
          (only.empty() || e.path().stem().string().find(only) != std::string::npos)) {
        meshes.push_back(e.path());
      }
    }
  }
  if (meshes.empty()) {
    if (only.empty()) {
      err << "fcgrasp bench hand: no YCB meshes at '" << ycb.string() << "' (pass --data DIR)\n";
    } else {
      err << "fcgrasp bench hand: no YCB mesh at '" << ycb.string() << "' whose name holds '"
          << only << "' (--only)\n";
    }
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
  json["seed"] = seed;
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
      const Run r = PlaceOn(*hand, o, v == 1, seconds, kGrasps, seed);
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
      if (verbose) out << "    " << r.search << "\n";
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
      << "\n";
  // Single views of the same meshes.
  out << "\n== Single views: " << (quick ? 1 : std::size(kViewAzimuths)) << " per object (the singleview "
      << "bench's camera, azimuths 10, 100, 190, 280, elevation " << kViewElevation
      << "), --remove-plane --cluster largest (completed by default); " << seconds
      << " s for the contact grasps, then " << seconds
      << " s for the hand's (from its call), the removed table an obstacle\n"
      << "object                 views  contact grasps  hand grasp  hand grasps  checks failed  "
         "touch the true mesh\n";
  struct ViewPool {
    int views = 0, contact = 0, hand = 0, placed = 0, failed = 0, true_collisions = 0;
    std::vector<double> first;
    void Add(const ViewPool& o) {
      views += o.views;
      contact += o.contact;
      hand += o.hand;
      placed += o.placed;
      failed += o.failed;
      true_collisions += o.true_collisions;
      first.insert(first.end(), o.first.begin(), o.first.end());
    }
  } vp;
  ordered_json view_rows = ordered_json::array();
  for (const std::filesystem::path& path : meshes) {
    Scene scene;
    try {
      scene = LoadScene(path);
    } catch (const std::exception& e) {
      err << "fcgrasp bench hand: " << path.string() << ": " << e.what() << "\n";
      return 2;
    }
    ViewPool row;
    std::string failure, searches;
    const size_t views = quick ? 1 : std::size(kViewAzimuths);
    for (size_t k = 0; k < views; ++k) {
      const ViewRun r = PlaceOnView(*hand, scene, kViewAzimuths[k], 1000 + k, seconds, kGrasps, seed);
      ++row.views;
      row.contact += r.contact_grasps;
      row.hand += r.placed > 0;
      row.placed += r.placed;
      row.failed += r.failed_checks;
      row.true_collisions += r.true_collisions;
      if (std::isfinite(r.first_s)) row.first.push_back(r.first_s);
      if (failure.empty()) failure = r.first_failure;
      if (verbose) {
        searches += "    azimuth " + F(kViewAzimuths[k], 0) + ": " +
                    (r.why.empty() ? std::string("no contact grasp") : r.why) + "\n";
      }
    }
    out << std::left << std::setw(23) << scene.name << std::right << std::setw(5) << row.views
        << std::setw(16) << row.contact << std::setw(12) << row.hand << std::setw(13)
        << row.placed << std::setw(15) << row.failed << std::setw(21) << row.true_collisions
        << (failure.empty() ? "" : "  (" + failure + ")") << "\n"
        << searches;
    view_rows.push_back({{"object", scene.name},
                         {"views", row.views},
                         {"with_contact_grasps", row.contact},
                         {"with_hand_grasp", row.hand},
                         {"hand_grasps", row.placed},
                         {"failed_checks", row.failed},
                         {"true_mesh_collisions", row.true_collisions}});
    vp.Add(row);
  }
  const bool views_ok = 10 * vp.hand >= 8 * vp.contact && vp.contact > 0;
  const bool view_checks_ok = vp.failed == 0;
  out << "single views: a hand grasp in " << vp.hand << " of the " << vp.contact
      << " views with contact grasps = "
      << F(vp.contact ? 100.0 * vp.hand / vp.contact : 0.0, 1) << " % (target >= 80: "
      << Met(views_ok) << "); " << vp.contact << " of " << vp.views
      << " views gave contact grasps; first hand grasp median "
      << (vp.first.empty() ? std::string("-") : F(Quantile(vp.first, 0.5), 3)) << " s\n"
      << "single views: every hand grasp passes the checks on the model it was planned on: "
      << Met(view_checks_ok) << " (" << vp.failed << " of " << vp.placed << " failed)\n"
      << "single views: " << vp.true_collisions << " of " << vp.placed
      << " hand grasps touch the TRUE mesh's vertices at " << 1000 * kCheckClearance
      << " mm clearance = "
      << F(vp.placed ? 100.0 * vp.true_collisions / vp.placed : 0.0, 1)
      << " % (reported: the unseen side is predicted)\n";
  json["single_views"] = {{"objects", view_rows},
                          {"views", vp.views},
                          {"with_contact_grasps", vp.contact},
                          {"with_hand_grasp", vp.hand},
                          {"hand_grasps", vp.placed},
                          {"failed_checks", vp.failed},
                          {"true_mesh_collisions", vp.true_collisions},
                          {"targets", {{"hand_grasp_views", views_ok}, {"checks", view_checks_ok}}}};
  json["pooled"] = pooled;
  json["checks_pass"] = checks_ok;
  if (!WriteBenchJson(json_path, json, "hand", err)) return 2;
  return 0;
}

}  // namespace fcgrasp::bench
