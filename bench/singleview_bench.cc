// `fcgrasp bench singleview`: grasps from what one depth camera sees, judged on the true mesh.
#include "bench/singleview_bench.h"

#include <algorithm>
#include <array>
#include <chrono>
#include <cmath>
#include <filesystem>
#include <fstream>
#include <iomanip>
#include <iostream>
#include <map>
#include <optional>
#include <nlohmann/json.hpp>
#include <random>
#include <sstream>

#include "bench/depth_camera.h"
#include "bench/figures.h"
#include "bench/finger_touch.h"
#include "bench/mesh_ray_caster.h"
#include "bench/primitive_meshes.h"
#include "bench/wall_thickness.h"
#include "cli/arguments.h"
#include "cli/option_table.h"
#include "cli/json.h"
#include "cli/output_file.h"
#include "fcgrasp/exact_checker.h"
#include "fcgrasp/friction_cone.h"
#include "fcgrasp/frontend/cloud_pipeline.h"
#include "fcgrasp/frontend/mesh.h"
#include "fcgrasp/frontend/surface.h"
#include "fcgrasp/synthesis.h"

namespace fcgrasp::bench {
namespace {

using cli::UsageError;
using nlohmann::ordered_json;
using Clock = std::chrono::steady_clock;

double SecondsSince(Clock::time_point t0) {
  return std::chrono::duration<double>(Clock::now() - t0).count();
}

// The views-with-grasps target covers the objects at least kMinHeight tall whose walls are
// thicker than three noise widths: at most kMaxThinShare of their surface has its other side
// within kThinWall (3 mm). A thinner wall's two sides are one sheet to the sensor.
constexpr double kMinHeight = 0.03;
constexpr double kMaxThinShare = 0.05;
// How far out a finger starts when it closes on a predicted contact along its normal (the hand's
// pre-grasp standoff, hand/pre_grasp).
constexpr double kApproach = 0.02;

// The objects whose shape is a box, a cylinder or sphere-like, with the stricter target.
bool PrimitiveLike(const std::string& name) {
  return name.find("cracker_box") != std::string::npos ||
         name.find("mustard_bottle") != std::string::npos ||
         name.find("bleach_cleanser") != std::string::npos ||
         name.find("apple") != std::string::npos;
}

// Writes a view as an ASCII PCD with its sensor origin, for `fcgrasp plan` (--save-views).
void SavePcd(const std::filesystem::path& path, const frontend::Surface& view) {
  std::ofstream f(path);
  const Eigen::Vector3d o = *view.viewpoint;
  f << "# .PCD v0.7 - a single view rendered by fcgrasp bench singleview\nVERSION 0.7\n"
    << "FIELDS x y z\nSIZE 4 4 4\nTYPE F F F\nCOUNT 1 1 1\nWIDTH " << view.points.cols()
    << "\nHEIGHT 1\nVIEWPOINT " << o.x() << " " << o.y() << " " << o.z() << " 1 0 0 0\nPOINTS "
    << view.points.cols() << "\nDATA ascii\n"
    << std::setprecision(7);
  for (Eigen::Index i = 0; i < view.points.cols(); ++i) {
    f << view.points(0, i) << " " << view.points(1, i) << " " << view.points(2, i) << "\n";
  }
  if (!f) throw std::runtime_error("cannot write '" + path.string() + "'");
}

// What the views of one object (or all) gave.
struct Tally {
  int views = 0, views_with_grasps = 0, grasps = 0, holding = 0, planned_closing = 0;
  // Grasps that hold with every contact, moved to the true surface, above the table clearance:
  // where a finger can be (the planner keeps its contacts there on the model it plans on).
  int holding_clear = 0;
  std::vector<double> contact_error_mm, seen_error_mm, predicted_error_mm, seconds;
  // Every planner point the completion predicted, in every view that completed (not only the
  // views with grasps): its distance to the true mesh and its normal's angle to the true face's.
  std::vector<double> predicted_distance_mm, predicted_normal_deg;
  // Of those points, how many have their true normal error within the bound they were given.
  long predicted_points = 0, predicted_covered = 0;
  // Predicted contacts where a finger closing along the planned normal touched nothing.
  long missed_touches = 0;
  std::map<std::string, int> completions;  // "symmetry", ..., or "failed"
  std::vector<std::string> notes;          // per view: what the completion said (--verbose)
  // Grasps and those that hold, by their number of contacts on predicted points (0 to 4+).
  std::array<int, 5> by_predicted{}, holding_by_predicted{};
  void Add(const Tally& t) {
    views += t.views;
    views_with_grasps += t.views_with_grasps;
    grasps += t.grasps;
    holding += t.holding;
    holding_clear += t.holding_clear;
    planned_closing += t.planned_closing;
    contact_error_mm.insert(contact_error_mm.end(), t.contact_error_mm.begin(), t.contact_error_mm.end());
    seen_error_mm.insert(seen_error_mm.end(), t.seen_error_mm.begin(), t.seen_error_mm.end());
    predicted_error_mm.insert(predicted_error_mm.end(), t.predicted_error_mm.begin(),
                              t.predicted_error_mm.end());
    seconds.insert(seconds.end(), t.seconds.begin(), t.seconds.end());
    predicted_distance_mm.insert(predicted_distance_mm.end(), t.predicted_distance_mm.begin(),
                                 t.predicted_distance_mm.end());
    predicted_normal_deg.insert(predicted_normal_deg.end(), t.predicted_normal_deg.begin(),
                                t.predicted_normal_deg.end());
    predicted_points += t.predicted_points;
    predicted_covered += t.predicted_covered;
    missed_touches += t.missed_touches;
    for (const auto& [k, n] : t.completions) completions[k] += n;
    for (size_t k = 0; k < by_predicted.size(); ++k) {
      by_predicted[k] += t.by_predicted[k];
      holding_by_predicted[k] += t.holding_by_predicted[k];
    }
  }
  double Hold() const { return grasps ? static_cast<double>(holding) / grasps : 0.0; }
  double Coverage() const { return views ? static_cast<double>(views_with_grasps) / views : 0.0; }
  ordered_json Json() const {
    ordered_json c = ordered_json::object();
    for (const auto& [k, n] : completions) c[k] = n;
    ordered_json by = ordered_json::array();
    for (size_t k = 0; k < by_predicted.size(); ++k) {
      by.push_back({{"predicted_contacts", k}, {"grasps", by_predicted[k]},
                    {"hold", by_predicted[k] ? 1.0 * holding_by_predicted[k] / by_predicted[k] : 0.0}});
    }
    return {{"views", views},
            {"views_with_grasps", views_with_grasps},
            {"grasps", grasps},
            {"hold_on_true_mesh", Hold()},
            {"hold_above_table_clearance", grasps ? 1.0 * holding_clear / grasps : 0.0},
            {"force_closure_on_planned_model", grasps ? 1.0 * planned_closing / grasps : 1.0},
            {"contact_error_mm",
             {{"median", Median(contact_error_mm)}, {"p95", Quantile(contact_error_mm, 0.95)}}},
            {"seen_contact_error_mm", {{"median", Median(seen_error_mm)}}},
            {"predicted_contact_error_mm", {{"median", Median(predicted_error_mm)}}},
            {"predicted_surface_distance_mm",
             {{"median", Median(predicted_distance_mm)},
              {"p95", Quantile(predicted_distance_mm, 0.95)}}},
            {"predicted_normal_error_deg",
             {{"median", Median(predicted_normal_deg)}, {"p95", Quantile(predicted_normal_deg, 0.95)}}},
            {"predicted_within_bound",
             predicted_points ? 1.0 * predicted_covered / predicted_points : 0.0},
            {"seconds_per_view", {{"median", Median(seconds)}, {"max", Quantile(seconds, 1.0)}}},
            {"completions", c},
            {"by_predicted_contacts", by}};
  }
};

// The settings a user runs a single view with: --remove-plane --cluster largest, and the default
// completion (auto, since a table is removed).
// --table-clearance of the bench's run (negative: the default).
double g_table_clearance = -1.0;

frontend::PipelineOptions UserOptions() {
  frontend::PipelineOptions po;
  if (g_table_clearance >= 0) po.table_clearance = g_table_clearance;
  po.remove_plane = true;
  po.cluster = frontend::ClusterChoice::kLargest;
  return po;
}

// Plans one view and judges its grasps on the true mesh.
void PlanView(const Scene& s, const frontend::Surface& view,
              const std::vector<Eigen::Vector3d>& hits, const SynthesisOptions& so,
              const ExactClosureChecker& checker, Tally* t) {
  ++t->views;
  const auto t0 = Clock::now();
  frontend::PreparedObject obj;
  try {
    obj = frontend::PrepareObject(view, UserOptions());
  } catch (const frontend::UngraspableObject& e) {
    t->seconds.push_back(SecondsSince(t0));
    ++t->completions["failed"];
    t->notes.push_back(e.what());
    return;
  } catch (const std::invalid_argument& e) {
    t->seconds.push_back(SecondsSince(t0));
    ++t->completions["bad view"];
    t->notes.push_back(e.what());
    return;
  }
  ++t->completions[obj.report.completion];
  for (Eigen::Index k = 0; k < obj.points.cols(); ++k) {
    if (obj.observed[static_cast<size_t>(k)]) continue;
    int tri = 0;
    const Eigen::Vector3d q = s.object->Closest(obj.points.col(k), &tri);
    t->predicted_distance_mm.push_back(1000 * (q - obj.points.col(k)).norm());
    const double error = std::acos(std::clamp(obj.normals.col(k).dot(s.face_normals.col(tri)), -1.0, 1.0));
    t->predicted_normal_deg.push_back(Degrees(error));
    ++t->predicted_points;
    t->predicted_covered += error <= obj.uncertainty.error(k) ? 1 : 0;
  }
  t->notes.push_back(obj.report.completion + " (" + obj.report.completion_candidates + ")");
  ObjectModelOptions mo;
  mo.torque_reference = obj.torque_reference;
  mo.torque_scale = obj.torque_scale;
  mo.observed = obj.observed;
  const ObjectModel planned(obj.points, obj.normals, mo, obj.uncertainty);
  SynthesisOptions from_view = so;  // the view's time limit counts from the depth image
  from_view.answer_started = t0;
  const SynthesisResult r = PlanGrasps(planned, from_view);
  t->seconds.push_back(SecondsSince(t0));
  if (!r.grasps.empty()) ++t->views_with_grasps;
  const FrictionCone cone(so.mu, so.cone_edges);
  for (const Grasp& g : r.grasps) {
    ++t->grasps;
    t->planned_closing += checker.Check(GraspWrenches(planned, g)).force_closure ? 1 : 0;
    // Each contact moved to the true surface, with its true normal: a seen contact to where its
    // pixel's ray met the object (the surface the sensor saw: on a wall thinner than the noise,
    // the nearest face is as often the wall's other side), a predicted one to where a finger
    // closing along its planned normal first touches the object (TouchAlongNormal).
    const int n = static_cast<int>(g.contacts.size());
    Eigen::Matrix3Xd q(3, n), normals(3, n);
    bool touched = true;
    for (int c = 0; c < n; ++c) {
      const Eigen::Vector3d p = planned.points().col(g.contacts[c]);
      const int source = obj.source_index[static_cast<size_t>(g.contacts[c])];
      const bool seen = g.observed[c] && source >= 0 && source < static_cast<int>(hits.size());
      int tri = 0;
      if (seen) {
        q.col(c) = s.object->Closest(hits[static_cast<size_t>(source)], &tri);
      } else {
        const std::optional<Eigen::Vector3d> touch =
            TouchAlongNormal(*s.object, s.face_normals, p, planned.normals().col(g.contacts[c]),
                             kApproach, &tri);
        touched = touched && touch.has_value();
        q.col(c) = touch ? *touch : s.object->Closest(p, &tri);
        t->missed_touches += touch ? 0 : 1;
      }
      normals.col(c) = s.face_normals.col(tri);
      const double mm = 1000 * (q.col(c) - p).norm();
      t->contact_error_mm.push_back(mm);
      (g.observed[c] ? t->seen_error_mm : t->predicted_error_mm).push_back(mm);
    }
    ObjectModelOptions ro;
    ro.torque_reference = planned.torque_reference();
    ro.torque_scale = planned.torque_scale();
    const ObjectModel real(q, normals, ro);
    Grasp h;
    for (int c = 0; c < n; ++c) {
      h.contacts.push_back(c);
      h.edges.push_back(cone.Edges(normals.col(c)));
    }
    const bool holds = touched && checker.Check(GraspWrenches(real, h)).force_closure;
    t->holding += holds ? 1 : 0;
    const double clearance = UserOptions().table_clearance;
    const bool clear = (q.row(2).array() >= clearance).all();  // the table is z = 0
    t->holding_clear += holds && clear ? 1 : 0;
    const size_t predicted = std::min<size_t>(
        4, static_cast<size_t>(std::count(g.observed.begin(), g.observed.end(), false)));
    ++t->by_predicted[predicted];
    t->holding_by_predicted[predicted] += holds ? 1 : 0;
    t->notes.back() += holds ? " +" : " -";
    if (holds) continue;
    // What failed: each contact, seen (s) or predicted (p), its bound and its normal's true
    // error in degrees, and how far it lay from the true surface in mm.
    t->notes.back() += "[";
    for (int c = 0; c < n; ++c) {
      const int i = g.contacts[c];
      const double truth =
          std::acos(std::clamp(planned.normals().col(i).dot(normals.col(c)), -1.0, 1.0));
      t->notes.back() += std::string(c ? " " : "") + (g.observed[c] ? "s" : "p") +
                         F(Degrees(planned.normal_error()(i)), 0) + "/" +
                         F(Degrees(truth), 0) + "@" +
                         F(1000 * (q.col(c) - planned.points().col(i)).norm(), 1);
    }
    t->notes.back() += "]";
  }
}

// A view that no completion can explain: a loose scatter of points above the table (foliage, a
// net), through which the camera sees the table.
frontend::Surface ScatterView(std::uint64_t seed) {
  Eigen::Matrix3Xd corners(3, 4);
  corners << -kTableHalf, kTableHalf, kTableHalf, -kTableHalf, -kTableHalf, -kTableHalf, kTableHalf,
      kTableHalf, 0, 0, 0, 0;
  const MeshRayCaster caster(corners, {Eigen::Vector3i(0, 1, 2), Eigen::Vector3i(0, 2, 3)});
  const Camera cam = LookAt(Eigen::Vector3d(0, 0, 0.06), 30, 40);
  std::mt19937_64 gen(seed);
  std::uniform_real_distribution<double> box(-0.05, 0.05);
  std::vector<Eigen::Vector3d> pts;
  for (int k = 0; k < 1500; ++k) pts.emplace_back(box(gen), box(gen), 0.06 + box(gen));
  Cast(caster, cam, 150, 489, 100, 379, 0.0, &gen, &pts);
  return ViewOf(pts, cam);
}

using Views = std::vector<std::pair<double, double>>;  // (azimuth, elevation), degrees

constexpr const char* kTableHeader =
    "object                 views  with grasps  grasps  hold on true mesh  contact error mm "
    "(median / p95)  predicted: mm (median / p95)  deg (median / p95)  in bound  s/view  "
    "completions\n";

// Every view of one scene, planned and judged.
Tally ViewScene(const Scene& scene, const Views& views, std::uint64_t seed,
                const SynthesisOptions& so, const ExactClosureChecker& checker,
                const std::string& save_views) {
  Tally t;
  for (size_t k = 0; k < views.size(); ++k) {
    const Camera cam = LookAt(scene.centre, views[k].first, views[k].second);
    std::vector<Eigen::Vector3d> hits;
    const frontend::Surface view = Render(scene, cam, seed * 1000 + k, &hits);
    if (!save_views.empty()) {
      std::filesystem::create_directories(save_views);
      SavePcd(std::filesystem::path(save_views) /
                  (scene.name + "_az" + std::to_string(static_cast<int>(views[k].first)) + "_el" +
                   std::to_string(static_cast<int>(views[k].second)) + ".pcd"),
              view);
    }
    PlanView(scene, view, hits, so, checker, &t);
  }
  return t;
}

// One object's row of the table (and its views' notes with --verbose).
void PrintRow(const std::string& name, const Tally& t, const Views& views, bool verbose,
              std::ostream& out) {
  std::string used;
  for (const auto& [kind, n] : t.completions)
    used += (used.empty() ? "" : ", ") + kind + " " + std::to_string(n);
  out << std::left << std::setw(22) << name << std::right << std::setw(7) << t.views
      << std::setw(13) << t.views_with_grasps << std::setw(8) << t.grasps << std::setw(11)
      << t.holding << " = " << std::setw(5) << F(100 * t.Hold(), 1) << " %" << std::setw(14)
      << F(Median(t.contact_error_mm), 2) << " / " << std::setw(6)
      << F(Quantile(t.contact_error_mm, 0.95), 2) << std::setw(18)
      << F(Median(t.predicted_distance_mm), 1) << " / " << std::setw(6)
      << F(Quantile(t.predicted_distance_mm, 0.95), 1) << std::setw(10)
      << F(Median(t.predicted_normal_deg), 1) << " / " << std::setw(5)
      << F(Quantile(t.predicted_normal_deg, 0.95), 1) << std::setw(8)
      << F(t.predicted_points ? 100.0 * t.predicted_covered / t.predicted_points : 0.0, 1) << " %"
      << std::setw(8) << F(Median(t.seconds), 2) << "  " << used << "\n";
  if (!verbose) return;
  for (size_t k = 0; k < t.notes.size(); ++k) {
    out << "    view " << k + 1 << " (azimuth " << views[k].first << ", elevation "
        << views[k].second << "): " << t.notes[k] << "\n";
  }
}

// Objects and views the bench's figures were never tuned on: everyday objects as their
// analytic primitives (primitive_meshes.h), from azimuths and an elevation that the YCB views do
// not use. The same targets are printed for them.
ordered_json RunHeldOut(std::uint64_t seed, const SynthesisOptions& so,
                        const ExactClosureChecker& checker, const std::string& only, bool verbose,
                        std::ostream& out) {
  std::vector<TriangleMesh> objects;
  for (TriangleMesh& m : HeldOutObjects()) {
    if (only.empty() || m.name.find(only) != std::string::npos) objects.push_back(std::move(m));
  }
  if (objects.empty()) return nullptr;
  Views views;
  for (int a = 0; a < 16; ++a) views.emplace_back(22.5 * a + 5.0, 40.0);
  out << "== Held out: objects and views the figures above were not tuned on (analytic meshes of "
         "everyday objects; azimuths 5 + 22.5 k, elevation 40; the same camera and options)\n"
      << kTableHeader;
  Tally all;
  ordered_json rows = ordered_json::array();
  for (const TriangleMesh& mesh : objects) {
    const Scene scene = SceneFrom(mesh.name, mesh.vertices, mesh.triangles);
    const Tally t = ViewScene(scene, views, seed, so, checker, "");
    all.Add(t);
    PrintRow(scene.name, t, views, verbose, out);
    ordered_json named = {{"object", scene.name}, {"height_m", scene.height}};
    const ordered_json figures = t.Json();
    for (const auto& [k, v] : figures.items()) named[k] = v;
    rows.push_back(named);
  }
  const bool views_ok = all.Coverage() >= 0.90, hold_ok = all.Hold() >= 0.95;
  out << "held out: " << all.views_with_grasps << " of " << all.views
      << " views with grasps = " << F(100 * all.Coverage(), 1)
      << " % (target >= 90: " << Met(views_ok) << "); " << all.holding << " of " << all.grasps
      << " grasps hold on the true mesh = " << F(100 * all.Hold(), 1)
      << " % (target >= 95: " << Met(hold_ok) << ")\n\n";
  ordered_json json = all.Json();
  json["objects"] = rows;
  json["targets"] = {{"views_with_grasps", views_ok}, {"hold_on_true_mesh", hold_ok}};
  return json;
}

}  // namespace

int RunBenchSingleView(const std::vector<std::string>& args, std::ostream& out, std::ostream& err) {
  std::filesystem::path data = "../shared/data";
  std::string json_path, save_views, only;
  bool quick = false, verbose = false;
  std::uint64_t seed = 1;
  SynthesisOptions so;
  so.grasps = 10;
  so.time_limit_s = 5;
  try {
    cli::OptionTable t(
        "usage: fcgrasp bench singleview [options]",
        "Single depth views of the YCB meshes on a table (640 x 480, 1 mm noise, CGAL's\n"
        "AABB tree), planned with --remove-plane --cluster largest (completed by default),\n"
        "each grasp judged on the true mesh; the mug scan and milk.pcd from file to grasps.",
        "");
    t.Group("options");
    t.Value("--data", "DIR", "the shared data set (default ../shared/data)",
            [&data](const std::string& v) { data = v; });
    t.Value("--json", "FILE", "the figures as JSON", [&json_path](const std::string& v) {
      json_path = v;
    });
    t.Flag("--quick", "fewer objects and views (seconds, for tests); figures are then rough",
           [&quick] { quick = true; });
    t.Number("--seed", "S", "seed of the views' noise and the planner (default 1)", &seed);
    t.Number("--grasps", "K", "grasps per view (default 10)", &so.grasps,
             cli::Range<int>{[](int k) { return k >= 1; }, ">= 1"});
    t.Number("--max-predicted", "K",
             "at most K contacts of a grasp on predicted points, -1 = any (default 2)",
             &so.max_predicted,
             cli::Range<int>{[&so](int k) { return k <= so.fingers; }, "at most the fingers, or -1"});
    t.Flag("--verbose", "under each object's row, what each view's completion said",
           [&verbose] { verbose = true; });
    t.Value("--save-views", "DIR", "write each view as a PCD file into DIR",
            [&save_views](const std::string& v) { save_views = v; });
    t.Value("--only", "NAME", "only the meshes whose names hold NAME",
            [&only](const std::string& v) { only = v; });
    t.Number("--table-clearance", "D", "the planner's --table-clearance (default 0.01)",
             &g_table_clearance, cli::Range<double>{[](double d) { return d >= 0; }, ">= 0"});
    t.Number("--time-limit", "S",
             "seconds per view from its depth image (default 5, the target's maximum); a "
             "larger one lets a slow build's views end as the seed decides",
             &so.time_limit_s, cli::Range<double>{[](double s) { return s > 0; }, "> 0 seconds"});
    if (!t.Parse(std::vector<std::string>(args.begin() + 1, args.end()))) {
      out << t.Usage();
      return 0;
    }
    if (!json_path.empty()) cli::RequireWritable("--json", json_path);
  } catch (const UsageError& e) {
    err << "fcgrasp bench singleview: " << e.what() << " (see fcgrasp bench singleview --help)\n";
    return 2;
  }
  so.seed = seed;
  const std::filesystem::path ycb = data / "ycb";
  if (!std::filesystem::is_directory(ycb)) {
    err << "fcgrasp bench singleview: no data set at '" << data.string()
        << "' (expected ycb/ and scans/; pass --data DIR)\n";
    return 2;
  }
  std::vector<std::filesystem::path> meshes;
  for (const auto& e : std::filesystem::directory_iterator(ycb)) {
    const std::string stem = e.path().stem().string();
    if (e.path().extension() == ".ply" && (!quick || PrimitiveLike(stem)) &&
        (only.empty() || stem.find(only) != std::string::npos)) {
      meshes.push_back(e.path());
    }
  }
  std::sort(meshes.begin(), meshes.end());
  // Azimuths every 45 degrees at two elevations; --quick: two views per primitive-like object,
  // one of them the oval bottles' narrow side (their mirror image meets the seen surface at
  // its silhouette alone).
  Views views;
  if (quick) {
    views = {{30, 40}, {145, 30}};
  } else {
    for (double el : {30.0, 55.0}) {
      for (int a = 0; a < 8; ++a) views.emplace_back(45.0 * a + 10.0, el);
    }
  }
  const ExactClosureChecker checker;
  ordered_json json;
  json["camera"] = {{"width", kWidth}, {"height", kHeight}, {"focal_px", kFocal},
                    {"distance_m", kDistance}, {"noise_m", kNoise}};
  json["max_predicted"] = so.max_predicted;
  json["grasps_per_view"] = so.grasps;

  out << "== Single views: " << views.size() << " per object (640 x 480, focal " << kFocal
      << " px, " << kDistance << " m away, " << kNoise * 1000
      << " mm depth noise), --remove-plane --cluster largest (completed by default), " << so.grasps
      << " grasps per view, at most " << so.max_predicted
      << " predicted contacts per grasp; every grasp judged on the true mesh\n"
      << kTableHeader;
  Tally all, primitive, eligible;
  std::string eligible_names, other_names;
  ordered_json rows = ordered_json::array();
  for (const auto& path : meshes) {
    const Scene scene = LoadScene(path);
    const Tally t = ViewScene(scene, views, seed, so, checker, save_views);
    all.Add(t);
    if (PrimitiveLike(scene.name)) primitive.Add(t);
    const bool graspable = scene.height >= kMinHeight && scene.thin_share <= kMaxThinShare;
    if (graspable) eligible.Add(t);
    std::ostringstream named_figures;
    named_figures << scene.name << " (" << F(100 * scene.height, 1) << " cm, "
                  << F(100 * scene.thin_share, 1) << " % thin)";
    std::string& names = graspable ? eligible_names : other_names;
    names += (names.empty() ? "" : ", ") + named_figures.str();
    PrintRow(scene.name, t, views, verbose, out);
    ordered_json named = {{"object", scene.name}, {"height_m", scene.height},
                         {"thin_wall_share", scene.thin_share}, {"eligible", graspable}};
    const ordered_json figures = t.Json();
    for (const auto& [k, v] : figures.items()) named[k] = v;
    rows.push_back(named);
  }
  const ordered_json totals = all.Json();
  for (const auto& [k, v] : totals.items()) json[k] = v;
  json["primitive_like"] = primitive.Json();
  json["objects"] = rows;
  json["eligible"] = eligible.Json();
  const bool views_ok = eligible.Coverage() >= 0.90;
  const bool hold_ok = all.Hold() >= 0.95;
  const bool primitive_ok = primitive.Hold() >= 0.97;
  const double median_s = Median(all.seconds), max_s = Quantile(all.seconds, 1.0);
  const bool time_ok = median_s <= 1.0 && max_s <= 5.0;
  out << "objects at least " << 100 * kMinHeight << " cm tall with walls thicker than 3 noise "
      << "widths: " << eligible_names << "; the others: " << (other_names.empty() ? "none" : other_names)
      << "\n"
      << "those objects: " << eligible.views_with_grasps << " of " << eligible.views
      << " views with grasps = " << F(100 * eligible.Coverage(), 1) << " % (target >= 90: "
      << Met(views_ok) << "); all objects: " << all.views_with_grasps << " of " << all.views
      << " = " << F(100 * all.Coverage(), 1) << " %\n"
      << "all objects: " << all.holding << " of " << all.grasps << " grasps hold on the true mesh = "
      << F(100 * all.Hold(), 1) << " % (target >= 95: " << Met(hold_ok) << "); those objects: "
      << eligible.holding << " of " << eligible.grasps << " = " << F(100 * eligible.Hold(), 1)
      << " %\n"
      << "all objects: " << all.holding_clear << " of " << all.grasps
      << " grasps hold with every contact, moved to the true surface, at least the table "
         "clearance (" << UserOptions().table_clearance << ") above the table = "
      << F(all.grasps ? 100.0 * all.holding_clear / all.grasps : 0.0, 1)
      << " % (a finger reaches no lower: reported)\n"
      << "box, cylinder and sphere-like (cracker box, mustard, bleach, apple): " << primitive.holding
      << " of " << primitive.grasps << " = " << F(100 * primitive.Hold(), 1)
      << " % (target >= 97: " << Met(primitive_ok) << ")\n"
      << "predicted points of every completed view, on the true mesh: median "
      << F(Median(all.predicted_distance_mm), 1) << " mm, 95th percentile "
      << F(Quantile(all.predicted_distance_mm, 0.95), 1) << " mm away; normals "
      << F(Median(all.predicted_normal_deg), 1) << " deg off (median), "
      << F(Quantile(all.predicted_normal_deg, 0.95), 1) << " deg (95th percentile), within their "
      << "bound at " << F(all.predicted_points ? 100.0 * all.predicted_covered / all.predicted_points : 0.0, 1)
      << " % of " << all.predicted_points << " points\n"
      << "contacts moved to the true surface: median " << F(Median(all.contact_error_mm), 2)
      << " mm, 95th percentile " << F(Quantile(all.contact_error_mm, 0.95), 2)
      << " mm (seen contacts " << F(Median(all.seen_error_mm), 2) << ", predicted "
      << F(Median(all.predicted_error_mm), 2) << ", where a finger closing along the planned "
      << "normal from " << F(1000 * kApproach, 0) << " mm out first touches the object; it "
      << "touched nothing at " << all.missed_touches << "); every grasp force closure on the model it "
      << "was planned on: " << all.planned_closing << " of " << all.grasps << "\n"
      << "hold by contacts on predicted points:";
  for (size_t k = 0; k < all.by_predicted.size(); ++k) {
    if (all.by_predicted[k] == 0) continue;
    out << " " << k << ": " << all.holding_by_predicted[k] << " of " << all.by_predicted[k];
  }
  out << "\n"
      << "seconds per view (front end, completion and planning): median " << F(median_s, 3)
      << ", maximum " << F(max_s, 3) << " (target median <= 1, maximum <= 5: " << Met(time_ok)
      << ")\n\n";
  json["targets"] = {{"views_with_grasps", views_ok}, {"hold_on_true_mesh", hold_ok},
                     {"hold_primitive_like", primitive_ok}, {"seconds_per_view", time_ok}};
  if (!quick) json["held_out"] = RunHeldOut(seed, so, checker, only, verbose, out);

  // --- The two scans, from file to grasps ---------------------------------------------------------
  struct ScanRun {
    std::string file;
    frontend::PipelineOptions options;
    std::string flags;
  };
  std::vector<ScanRun> scans;
  {
    ScanRun mug{"scans/table_scene_mug_stereo_textured.pcd", UserOptions(),
                "--remove-plane --cluster largest"};
    scans.push_back(mug);
    ScanRun milk{"scans/milk.pcd", frontend::PipelineOptions{}, "--up 0,-0.89,-0.46"};
    milk.options.up = Eigen::Vector3d(0, -0.89, -0.46);
    scans.push_back(milk);
  }
  out << "== Scans from file to " << so.grasps << " grasps (median of 5 runs, in this process)\n";
  ordered_json scan_rows = ordered_json::array();
  for (const ScanRun& run : scans) {
    const std::filesystem::path file = data / run.file;
    if (!std::filesystem::exists(file)) {
      out << run.file << ": not in the data set, skipped\n";
      continue;
    }
    std::vector<double> seconds;
    int found = 0;
    std::string completion;
    for (int rep = 0; rep < 5; ++rep) {
      const auto t0 = Clock::now();
      const frontend::PreparedObject obj =
          frontend::PrepareObject(frontend::LoadSurface(file.string()), run.options);
      ObjectModelOptions mo;
      mo.torque_reference = obj.torque_reference;
      mo.torque_scale = obj.torque_scale;
      mo.observed = obj.observed;
      const SynthesisResult r =
          PlanGrasps(ObjectModel(obj.points, obj.normals, mo, obj.uncertainty), so);
      seconds.push_back(SecondsSince(t0));
      found = static_cast<int>(r.grasps.size());
      completion = obj.report.completion;
    }
    const bool ok = found == so.grasps && Median(seconds) <= 1.0;
    out << run.file << " " << run.flags << ": " << found << " grasps (" << completion << "), "
        << F(Median(seconds), 3) << " s (target " << so.grasps << " grasps in <= 1 s: " << Met(ok)
        << ")\n";
    scan_rows.push_back({{"file", run.file}, {"flags", run.flags}, {"grasps", found},
                         {"completion", completion}, {"seconds_median", Median(seconds)},
                         {"target_met", ok}});
  }
  json["scans"] = scan_rows;

  // --- A view no completion explains ---------------------------------------------------------------
  {
    const frontend::Surface scatter = ScatterView(seed);
    const auto t0 = Clock::now();
    std::string message = "(completed: no failure)";
    try {
      // Asked for: by default such a view is planned as seen, and the summary says why.
      frontend::PipelineOptions asked = UserOptions();
      asked.complete = frontend::Completion::kAuto;
      frontend::PrepareObject(scatter, asked);
    } catch (const std::exception& e) {
      message = e.what();
    }
    const double s = SecondsSince(t0);
    const bool ok = s <= 2.0 && message.rfind("no completion explains", 0) == 0;
    out << "== A view no completion explains (a loose scatter of points above the table), --complete auto: "
        << F(s, 3) << " s (target: says so within 2 s: " << Met(ok) << ")\n  " << message << "\n";
    json["uncompletable_view"] = {{"seconds", s}, {"message", message}, {"target_met", ok}};
  }

  // The document and its sections one member per line.
  if (!WriteBenchJson(json_path, json, "singleview", err)) return 2;
  return 0;
}

}  // namespace fcgrasp::bench
