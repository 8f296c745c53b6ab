#include "apps/plan_command.h"

#include <algorithm>
#include <charconv>
#include <chrono>
#include <cmath>
#include <fstream>
#include <iomanip>
#include <iostream>
#include <nlohmann/json.hpp>
#include <optional>
#include <sstream>
#include <stdexcept>
#include <string>
#include <utility>
#include <vector>

#include "apps/pipeline.h"
#include "apps/progress.h"
#include "cli/arguments.h"
#include "cli/json.h"
#include "cli/output_file.h"
#include "fcgrasp/builtin_objects.h"
#include "fcgrasp/exact_checker.h"
#include "fcgrasp/friction_cone.h"
#include "fcgrasp/grasp_robustness.h"
#include "fcgrasp/frontend/export.h"
#include "fcgrasp/frontend/single_view_advice.h"
#include "fcgrasp/frontend/surface.h"

namespace fcgrasp::apps {
namespace {

using cli::ArgCursor;
using cli::NumberText;
using cli::ParseNumber;
using cli::Require;
using cli::RequireWritable;
using cli::UsageError;
using cli::Vector3Json;
using cli::Vector3Text;
using cli::WriteFile;
using nlohmann::ordered_json;
using Clock = std::chrono::steady_clock;

double MsSince(Clock::time_point t0) {
  return std::chrono::duration<double, std::milli>(Clock::now() - t0).count();
}

std::string Fixed(double x, int digits) {
  std::ostringstream s;
  s << std::fixed << std::setprecision(digits) << x;
  return s.str();
}

// "a,b,c" as names, none empty, or a UsageError naming the flag.
std::vector<std::string> SplitNames(const std::string& flag, const std::string& text) {
  std::vector<std::string> names;
  std::string::size_type at = 0;
  while (true) {
    const std::string::size_type comma = text.find(',', at);
    names.push_back(text.substr(at, comma == std::string::npos ? std::string::npos : comma - at));
    if (names.back().empty()) throw UsageError(flag + ": an empty name in '" + text + "'");
    if (comma == std::string::npos) return names;
    at = comma + 1;
  }
}

// One line of the summary: which tip touches each contact, and where the palm is.
std::string HandText(const PlacedHand& h) {
  std::ostringstream s;
  s << "hand: tips";
  double error = 0.0;
  for (size_t c = 0; c < h.fingers.size(); ++c) {
    for (const PlacedHand::Finger& f : h.fingers) {
      if (f.contact == static_cast<int>(c)) s << ' ' << f.tip_link;
    }
  }
  for (const PlacedHand::Finger& f : h.fingers) error = std::max(error, f.tip_error);
  const Eigen::Vector3d p = h.palm.translation();
  s << "; palm at (" << Fixed(p.x(), 4) << ", " << Fixed(p.y(), 4) << ", " << Fixed(p.z(), 4)
    << "); tips within " << Fixed(1000 * error, 2) << " mm of their contacts; links "
    << Fixed(1000 * h.clearance, 1) << " mm clear";
  return s.str();
}

// Joint values as one JSON object, {"name": value, ...}, in their order.
void AppendJointsJson(std::string* text, const std::vector<std::pair<std::string, double>>& joints) {
  text->push_back('{');
  for (size_t k = 0; k < joints.size(); ++k) {
    if (k) text->push_back(',');
    text->append(nlohmann::json(joints[k].first).dump());
    text->push_back(':');
    cli::AppendJsonNumber(text, joints[k].second);
  }
  text->push_back('}');
}

// A placed hand as one JSON object on one line, DESIGN.md's card: the palm's pose (position,
// quaternion x y z w) in the object's frame, every joint's value, each finger's tip link, the
// contact it touches (its position in the grasp's contacts) and its tip's distance from it, the
// pre-grasp's joint values, the smallest joint-limit margin and the links' smallest clearance.
void AppendHandJson(std::string* text, const PlacedHand& h) {
  const Eigen::Quaterniond q(h.palm.rotation());
  text->append("{\"palm_pose\":{\"position\":");
  cli::AppendJsonVector3(text, h.palm.translation());
  text->append(",\"orientation\":[");
  const double xyzw[4] = {q.x(), q.y(), q.z(), q.w()};
  for (int k = 0; k < 4; ++k) {
    if (k) text->push_back(',');
    cli::AppendJsonNumber(text, xyzw[k]);
  }
  text->append("]},\"joints\":");
  AppendJointsJson(text, h.joints);
  text->append(",\"fingers\":[");
  for (size_t f = 0; f < h.fingers.size(); ++f) {
    if (f) text->push_back(',');
    text->append("{\"tip_link\":");
    text->append(nlohmann::json(h.fingers[f].tip_link).dump());
    text->append(",\"contact\":");
    cli::AppendJsonNumber(text, static_cast<long long>(h.fingers[f].contact));
    text->append(",\"tip_error_mm\":");
    cli::AppendJsonNumber(text, 1000 * h.fingers[f].tip_error);
    text->push_back('}');
  }
  text->append("],\"pre_grasp_joints\":");
  AppendJointsJson(text, h.pre_grasp_joints);
  text->append(",\"limit_margin_rad\":");
  cli::AppendJsonNumber(text, h.limit_margin);
  text->append(",\"clearance_mm\":");
  cli::AppendJsonNumber(text, 1000 * h.clearance);
  text->push_back('}');
}

}  // namespace

std::string PlanUsage() {
  return "usage: fcgrasp plan [FILE... | --object NAME] [options]\n"
         "Computes n-finger force-closure grasps (El-Khoury & Sahbani's sufficient test).\n"
         "input:\n"
         "  FILE                 a mesh or a point cloud: .pcd (ascii, binary,\n"
         "                       binary_compressed), .ply (ascii or binary, with or without\n"
         "                       normals and faces), .obj, .stl, .off, .xyz/.txt/.pts;\n"
         "                       several files are registered views of one object, merged\n"
         "  --object NAME        built-in object: sphere (default; the paper's 762 points),\n"
         "                       box, cylinder\n"
         "front end (files):\n"
         "  --normals SRC        auto (default: a mesh's faces, else the file's normals, else\n"
         "                       estimated), file, faces, estimate\n"
         "  --orientation O      auto (default: towards the sensor when the file gives one\n"
         "                       outside the points, else outward), viewpoint, outward, or keep\n"
         "                       (a file's normals as they are; otherwise they are re-oriented\n"
         "                       when more than a quarter disagree with this orientation)\n"
         "  --normal-confidence on|off  bound each estimated normal's error and its orientation\n"
         "                       from its neighbourhood, narrow each contact's cone by its own\n"
         "                       bound and leave out points that may point inward (default on)\n"
         "  --noise S            sensor noise (standard deviation), input units (default:\n"
         "                       estimated from the points)\n"
         "  --viewpoint X,Y,Z    sensor origin (overrides the file's)\n"
         "  --normal-k K         neighbours for normal estimation (default 100)\n"
         "  --normal-radius R    neighbourhood radius instead of k, input units\n"
         "  --keep-outliers      no statistical outlier removal before estimating normals\n"
         "  --remove-plane       remove the largest plane (a table), keep the sensor's side\n"
         "  --plane-distance D   its RANSAC inlier distance (default 0.4% of the diagonal)\n"
         "  --table-clearance D  once the table is removed, points within D of it are not\n"
         "                       contacts: no finger reaches under the object (default 0.01,\n"
         "                       a fingertip's radius in metres; 0 = none)\n"
         "  --complete C         complete a single view's unseen side: default (auto on a\n"
         "                       single view with a sensor origin and --remove-plane or --up,\n"
         "                       and nothing else; planned as seen when no shape explains it),\n"
         "                       none, symmetry (mirror about the most plausible vertical\n"
         "                       plane), primitive (a fitted cylinder, sphere or box) or auto\n"
         "                       (the candidate the sensor's view contradicts least); all but\n"
         "                       default and none need the sensor origin and --remove-plane\n"
         "                       or --up\n"
         "  --up X,Y,Z           the up direction, for completion without a table\n"
         "  --cluster C          Euclidean clustering: largest, or nearest (to --cluster-near)\n"
         "  --cluster-near X,Y,Z the point the nearest cluster is chosen by\n"
         "  --cluster-tolerance D  largest gap inside a cluster (default 4x the point spacing)\n"
         "  --mesh-samples N     sample N points uniformly on a mesh instead of its vertices\n"
         "  --crop-box X0,Y0,Z0,X1,Y1,Z1  grasp region: an axis-aligned box\n"
         "  --crop-sphere X,Y,Z,R         grasp region: a ball\n"
         "  --crop-indices I,J,..         grasp region: point indices of the file\n"
         "  --flat-fraction F    keep the fraction F of the region whose neighbourhoods are\n"
         "                       flattest (estimated normals are reliable there)\n"
         "  --points N           downsample the region to about N points (default 3000, 0 = all)\n"
         "planner:\n"
         "  --fingers N          number of fingers, 4 to 32 (default 4)\n"
         "  --mu X               Coulomb friction coefficient, (0, 1000] (default 0.5)\n"
         "  --normal-error DEG   an extra margin for normal errors up to DEG degrees at every\n"
         "                       contact: every cone is narrowed by DEG more, so the planned forces\n"
         "                       stay inside the true Coulomb cone (default 0)\n"
         "  --edges M            edges of the linearised friction cone, 3 to 128 (default 3)\n"
         "  --grasps K           number of distinct grasps to find (default 1)\n"
         "  --threshold Q        minimum basis quality of the first n-1 fingers, [0,1) (default "
         "0)\n"
         "  --alpha A            probability of testing one nth finger instead of scanning,\n"
         "                       [0,1] (default 0.5)\n"
         "  --nbpoints N         nth-finger candidates scanned per first-finger set (default 100)\n"
         "  --seed S             random seed (default 1): same seed, same grasps\n"
         "  --threads N          threads, 0 = all cores (default 1); the grasps do not depend\n"
         "                       on it (the front end uses all cores unless it is given)\n"
         "  --min-distance D     minimum distance between contacts, input units (default 0)\n"
         "  --max-predicted K    at most K contacts of a grasp on points that --complete\n"
         "                       predicted, -1 = any (default 2)\n"
         "  --max-iterations N   first-finger sets to draw per grasp at most (default 1000000)\n"
         "  --time-limit S       seconds before giving up, from reading the input to the\n"
         "                       grasps (default 10)\n"
         "  --allow-closing-first  do not reject first n-1 fingers that already close\n"
         "  --test NAME          nth-finger test: basis (the paper's sufficient test, default),\n"
         "                       cone (complete for the normal force), cone-full (complete\n"
         "                       for the whole friction cone) or classic (a qhull hull of all\n"
         "                       wrenches, the paper's baseline)\n"
         "  --deepest            keep the scanned candidate with the largest test margin, not\n"
         "                       the first accepted (slower, deeper completions)\n"
         "  --verify             re-check every grasp with the exact checker and report its\n"
         "                       epsilon (largest-ball quality); confirm its normal tolerance and\n"
         "                       min mu at 0.01 deg either side\n"
         "  --rank R             order of the grasps: found (default), epsilon (largest first,\n"
         "                       from the exact checker) or tolerance (largest first)\n"
         "hand:\n"
         "  --hand URDF          only grasps this hand reaches: each planned grasp gets a palm\n"
         "                       pose and joint values that bring a fingertip onto every contact,\n"
         "                       free of collisions with the object and the table (--fingers is\n"
         "                       the hand's; --time-limit covers the placements too)\n"
         "  --hand-tips L1,L2,.. the fingertip links (default: the URDF's leaf links)\n"
         "  --hand-clearance D   the palm and every link but the distal ones keep D from the\n"
         "                       object's points (input units; default 0.002)\n"
         "output:\n"
         "  --json FILE          write the plan as JSON to FILE ('-' for standard output)\n"
         "  --export-ply FILE    the object with the contacts and friction-cone edges as a PLY\n"
         "                       (MeshLab, CloudCompare)\n"
         "  --svg FILE           three orthographic views with the contacts and cones\n"
         "  --help               this text\n"
         "exit status: 0 grasps found, 1 none found (or none can exist), 2 bad input or usage,\n"
         "  3 --verify found a planned grasp the exact checker does not confirm (a bug: report it)\n";
}

void WritePlanJson(std::ostream& out, const PlanReport& r) {
  const ObjectModel& object = *r.object;
  // Depth 4: the document, "grasps", each grasp and its "contacts" one member per line; each
  // contact on one line. The grasps are built and written one at a time.
  cli::JsonObjectWriter j(out, 4);
  j.Member("input", r.input);
  j.Member("points", object.size());
  j.Member("mu", r.mu);
  j.Member("planning_mu", NarrowedMu(r.options.mu, r.options.normal_margin));
  j.Member("normal_error_deg", r.normal_error_deg);
  j.Member("cone_edges", r.options.cone_edges);
  j.Member("fingers", r.options.fingers);
  j.Member("torque_reference", Vector3Json(object.torque_reference()));
  j.Member("torque_scale", object.torque_scale());
  j.Member("seed", r.options.seed);
  j.Member("max_predicted", r.options.max_predicted);
  // Points that could not be contacts: their normals may point inward, or their error bound
  // reaches the friction angle (synthesis.h).
  j.Member("excluded", {{"orientation", r.result->stats.excluded_orientation},
                        {"normal_error", r.result->stats.excluded_normal_error}});
  if (!r.hand_path.empty()) {
    j.Member("hand", {{"urdf", r.hand_path},
                      {"name", r.hand_name},
                      {"grasps_tried", r.hand_tried},
                      {"summary", r.hand_summary}});
  }
  j.BeginArray("grasps");
  // Each grasp formatted by hand into one reused buffer, in DumpJson's layout (the grasp's
  // members one per line at depth 3, each contact on one line): building nlohmann values for
  // 20,000 grasps took longer than planning them.
  // A point's position, normal and cone edges are the same in every grasp that uses it, so each
  // point's text is formatted once (many grasps share the points: 20,000 grasps of the sphere
  // use its 762 points 80,000 times) and copied after that; a contact whose edges differ from
  // those of the point's first use is formatted on its own.
  std::string text, cache;
  std::vector<std::pair<std::size_t, std::size_t>> cached;  // [offset, length) into cache
  std::vector<const Eigen::Matrix3Xd*> cached_edges;
  if (!r.result->grasps.empty()) {
    cached.assign(object.size(), {0, 0});
    cached_edges.assign(object.size(), nullptr);
  }
  auto append_point = [&](std::string* dst, int i, const Eigen::Matrix3Xd& edges) {
    dst->append(",\"position\":");
    cli::AppendJsonVector3(dst, object.points().col(i));
    dst->append(",\"normal\":");
    cli::AppendJsonVector3(dst, object.normals().col(i));
    dst->append(",\"edges\":[");
    for (Eigen::Index e = 0; e < edges.cols(); ++e) {
      if (e) dst->push_back(',');
      cli::AppendJsonVector3(dst, edges.col(e));
    }
    dst->append("]}");
  };
  for (size_t g = 0; g < r.result->grasps.size(); ++g) {
    const Grasp& grasp = r.result->grasps[g];
    text.assign("{\n      \"contacts\": [");
    for (size_t c = 0; c < grasp.contacts.size(); ++c) {
      const int i = grasp.contacts[c];
      text.append(c ? ",\n        {\"index\":" : "\n        {\"index\":");
      cli::AppendJsonNumber(&text, static_cast<long long>(i));
      if (!r.source_index.empty()) {
        text.append(",\"source_index\":");
        cli::AppendJsonNumber(&text, static_cast<long long>(r.source_index[i]));
      }
      text.append(object.observed()[i] ? ",\"observed\":true" : ",\"observed\":false");
      const Eigen::Matrix3Xd& edges = grasp.edges[c];
      if (!cached_edges[i]) {
        cached_edges[i] = &edges;
        const std::size_t start = cache.size();
        append_point(&cache, i, edges);
        cached[i] = {start, cache.size() - start};
      }
      const Eigen::Matrix3Xd& first = *cached_edges[i];
      if (first.cols() == edges.cols() && first == edges) {
        text.append(cache, cached[i].first, cached[i].second);
      } else {
        append_point(&text, i, edges);
      }
    }
    text.append("\n      ],\n      \"basis_quality\": ");
    cli::AppendJsonNumber(&text, grasp.basis_quality);
    text.append(",\n      \"epsilon\": ");
    if (g < r.epsilon.size()) {
      cli::AppendJsonNumber(&text, r.epsilon[g]);
    } else {
      text.append("null");
    }
    text.append(",\n      \"test\": \"");
    text.append(ToString(grasp.test));  // a fixed ASCII name: nothing to escape
    text.append("\",\n      \"test_margin\": ");
    cli::AppendJsonNumber(&text, grasp.test_margin);
    text.append(",\n      \"normal_tolerance_deg\": ");
    cli::AppendJsonNumber(&text, grasp.normal_tolerance * 180 / 3.14159265358979323846);
    text.append(",\n      \"min_mu\": ");
    cli::AppendJsonNumber(&text, grasp.min_mu);
    if (g < r.hands.size()) {
      text.append(",\n      \"hand\": ");
      AppendHandJson(&text, r.hands[g]);
    }
    text.append("\n    }");
    j.RawElement(text);
  }
  j.EndArray();
  // The totals users already read, then each front-end step's own time (`stages`).
  nlohmann::ordered_json timing = {{"load", r.load_ms},
                                   {"normals", r.normals_ms},
                                   {"completion", r.pipeline ? r.pipeline->completion_ms : 0.0},
                                   {"plan", r.result->stats.elapsed_ms}};
  if (r.pipeline) {
    timing["front_end"] = r.pipeline->total_ms;
    nlohmann::ordered_json stages = nlohmann::ordered_json::object();
    for (const auto& s : r.pipeline->stages) stages[s.name] = s.ms;
    timing["stages"] = std::move(stages);
  }
  j.Member("timing_ms", timing);
  if (r.pipeline) {
    const frontend::PipelineReport& p = *r.pipeline;
    j.Member("pipeline", {{"input_points", p.input_points},
                          {"finite_points", p.finite_points},
                          {"plane_removed", p.plane_inliers},
                          {"clusters", p.clusters},
                          {"outliers", p.outliers},
                          {"object_points", p.object_points},
                          {"region_points", p.region_points},
                          {"output_points", p.output_points},
                          {"normals", p.normals},
                          {"single_view", p.single_view},
                          {"downsample_leaf", p.downsample_leaf},
                          {"noise", p.noise},
                          {"file_normals_disagreeing", p.file_normals_disagreeing},
                          {"file_normals_reoriented", p.file_normals_reoriented},
                          {"file_normals_checked", p.file_normals_checked},
                          {"completion", p.completion},
                          {"predicted_points", p.predicted_points},
                          {"completion_free_space", p.completion_free_space},
                          {"table_clearance_excluded", p.table_clearance_excluded},
                          {"completion_reason", p.completion_reason}});
  }
  // With a hand, fewer grasps than asked for are the hand's doing: its search says why.
  const bool hand_short = !r.hand_path.empty() && r.hand_tried > 0 &&
                          static_cast<int>(r.result->grasps.size()) < r.options.grasps;
  j.Member("stop_reason", hand_short ? r.hand_summary : Describe(r.result->stop_reason, r.options));
  j.Finish();
}

namespace {

// "1,2,3" as exactly `count` finite numbers, or a UsageError naming the flag.
std::vector<double> ParseList(const std::string& flag, const std::string& text, size_t count) {
  std::vector<double> values;
  size_t start = 0;
  while (start <= text.size()) {
    const size_t comma = std::min(text.find(',', start), text.size());
    values.push_back(ParseNumber<double>(flag, text.substr(start, comma - start)));
    if (!std::isfinite(values.back())) throw UsageError(flag + ": '" + text + "' is not finite");
    start = comma + 1;
  }
  if (count && values.size() != count) {
    throw UsageError(flag + ": '" + text + "' has " + std::to_string(values.size()) +
                     " numbers, expected " + std::to_string(count));
  }
  return values;
}

Eigen::Vector3d ParseVector3(const std::string& flag, const std::string& text) {
  const std::vector<double> v = ParseList(flag, text, 3);
  return Eigen::Vector3d(v[0], v[1], v[2]);
}

// Every option's range, named by its flag, before any file is read: a bad value must not cost a
// scan's loading and normal estimation first. The library checks the same again (synthesis.h,
// cloud_pipeline.h); these messages name the flag.
void ValidatePlanOptions(const SynthesisOptions& o, const frontend::PipelineOptions& f) {
  Require(o.fingers >= 4 && o.fingers <= SynthesisOptions::kMaxFingers, "--fingers",
          "in [4, " + std::to_string(SynthesisOptions::kMaxFingers) + "]", o.fingers);
  Require(o.mu > 0 && o.mu <= FrictionCone::kMaxMu, "--mu", "in (0, 1000]", o.mu);
  Require(o.cone_edges >= 3 && o.cone_edges <= FrictionCone::kMaxConeEdges, "--edges",
          "in [3, " + std::to_string(FrictionCone::kMaxConeEdges) + "]", o.cone_edges);
  Require(o.grasps >= 1, "--grasps", ">= 1", o.grasps);
  Require(o.quality_threshold >= 0 && o.quality_threshold < 1, "--threshold", "in [0, 1)",
          o.quality_threshold);
  Require(o.alpha >= 0 && o.alpha <= 1, "--alpha", "in [0, 1]", o.alpha);
  Require(o.nbpoints >= 1, "--nbpoints", ">= 1", o.nbpoints);
  Require(o.threads >= 0, "--threads", ">= 0", o.threads);
  Require(o.max_predicted <= o.fingers, "--max-predicted",
          "at most --fingers (" + std::to_string(o.fingers) + "), or -1 for any", o.max_predicted);
  Require(o.min_contact_distance >= 0 && std::isfinite(o.min_contact_distance),
          "--min-distance", "finite and >= 0", o.min_contact_distance);
  Require(o.max_iterations >= 1, "--max-iterations", ">= 1", o.max_iterations);
  Require(o.time_limit_s > 0, "--time-limit", "> 0 seconds", o.time_limit_s);
  Require(f.normal_neighbours >= 3, "--normal-k", ">= 3", f.normal_neighbours);
  Require(f.normal_radius >= 0 && std::isfinite(f.normal_radius), "--normal-radius",
          "finite and >= 0", f.normal_radius);
  // 10 million samples are 480 MB of points and normals before any step; more is a typo.
  Require(f.mesh_samples >= 0 && f.mesh_samples <= 10000000, "--mesh-samples",
          "in [0, 10000000]", f.mesh_samples);
  Require(f.flat_fraction > 0 && f.flat_fraction <= 1, "--flat-fraction", "in (0, 1]",
          f.flat_fraction);
  Require(f.target_points >= 0, "--points", ">= 0", f.target_points);
  if (f.crop_sphere) {
    Require(f.crop_sphere->second > 0, "--crop-sphere", "a radius > 0", f.crop_sphere->second);
  }
  if (f.crop_box && !(f.crop_box->first.array() <= f.crop_box->second.array()).all()) {
    throw UsageError("--crop-box: the minimum corner " + Vector3Text(f.crop_box->first) +
                     " exceeds the maximum " + Vector3Text(f.crop_box->second));
  }
}

}  // namespace

int RunPlan(const std::vector<std::string>& args, std::ostream& out, std::ostream& err) {
  std::vector<std::string> files;
  std::string object_name, json_path, ply_path, svg_path, hand_path;
  std::vector<std::string> hand_tips;
  std::optional<double> hand_clearance;
  bool verify = false, fingers_given = false;
  std::string rank = "found";
  double normal_error_deg = 0.0;
  SynthesisOptions options;
  frontend::PipelineOptions front;
  try {
    ArgCursor cursor(args);
    while (cursor.Next()) {
      const std::string& arg = cursor.arg();
      if (cursor.IsHelp()) {
        out << PlanUsage();
        return 0;
      } else if (arg == "--object") {
        object_name = cursor.Value();
      } else if (arg == "--fingers") {
        options.fingers = cursor.Number<int>();
        fingers_given = true;
      } else if (arg == "--hand") {
        hand_path = cursor.Value();
      } else if (arg == "--hand-tips") {
        hand_tips = SplitNames(arg, cursor.Value());
      } else if (arg == "--hand-clearance") {
        hand_clearance = cursor.Number<double>();
        Require(std::isfinite(*hand_clearance) && *hand_clearance >= 0, arg, "finite and >= 0",
                *hand_clearance);
      } else if (arg == "--mu") {
        options.mu = cursor.Number<double>();
      } else if (arg == "--normal-error") {
        normal_error_deg = cursor.Number<double>();
      } else if (arg == "--edges") {
        options.cone_edges = cursor.Number<int>();
      } else if (arg == "--grasps") {
        options.grasps = cursor.Number<int>();
      } else if (arg == "--threshold") {
        options.quality_threshold = cursor.Number<double>();
      } else if (arg == "--alpha") {
        options.alpha = cursor.Number<double>();
      } else if (arg == "--nbpoints") {
        options.nbpoints = cursor.Number<int>();
      } else if (arg == "--seed") {
        options.seed = cursor.Number<std::uint64_t>();
      } else if (arg == "--threads") {
        options.threads = cursor.Number<int>();
        front.threads = options.threads;  // the front end too; without it, all cores
      } else if (arg == "--min-distance") {
        options.min_contact_distance = cursor.Number<double>();
      } else if (arg == "--max-iterations") {
        options.max_iterations = cursor.Number<long>();
      } else if (arg == "--time-limit") {
        options.time_limit_s = cursor.Number<double>();
      } else if (arg == "--test") {
        const std::string& name = cursor.Value();
        if (!ParseClosureTestKind(name, &options.test)) {
          throw UsageError("--test: unknown test '" + name + "' (known: " + ClosureTestNames() +
                           ")");
        }
      } else if (arg == "--deepest") {
        options.deepest_completion = true;
      } else if (arg == "--verify") {
        verify = true;
      } else if (arg == "--rank") {
        rank = cursor.Value();
        if (rank != "found" && rank != "epsilon" && rank != "tolerance") {
          throw UsageError("--rank: unknown order '" + rank + "' (known: found, epsilon, tolerance)");
        }
      } else if (arg == "--normal-confidence") {
        const std::string& v = cursor.Value();
        if (v != "on" && v != "off") {
          throw UsageError("--normal-confidence must be on or off, got '" + v + "'");
        }
        front.normal_confidence = v == "on";
      } else if (arg == "--noise") {
        front.noise = cursor.Number<double>();
        Require(front.noise > 0 && std::isfinite(front.noise), arg, "finite and > 0", front.noise);
      } else if (arg == "--allow-closing-first") {
        options.reject_closing_first_contacts = false;
      } else if (arg == "--json") {
        json_path = cursor.Value();
      } else if (arg == "--export-ply") {
        ply_path = cursor.Value();
      } else if (arg == "--svg") {
        svg_path = cursor.Value();
      } else if (arg == "--normals") {
        const std::string& v = cursor.Value();
        if (v == "auto") {
          front.normals = frontend::NormalSource::kAuto;
        } else if (v == "file") {
          front.normals = frontend::NormalSource::kFile;
        } else if (v == "faces") {
          front.normals = frontend::NormalSource::kFaces;
        } else if (v == "estimate") {
          front.normals = frontend::NormalSource::kEstimate;
        } else {
          throw UsageError("--normals: unknown source '" + v +
                           "' (known: auto, file, faces, estimate)");
        }
      } else if (arg == "--orientation") {
        const std::string& v = cursor.Value();
        if (v == "auto") {
          front.orientation = frontend::NormalOrientation::kAuto;
        } else if (v == "viewpoint") {
          front.orientation = frontend::NormalOrientation::kViewpoint;
        } else if (v == "outward") {
          front.orientation = frontend::NormalOrientation::kOutward;
        } else if (v == "keep") {
          front.orientation = frontend::NormalOrientation::kKeep;
        } else {
          throw UsageError("--orientation: unknown orientation '" + v +
                           "' (known: auto, viewpoint, outward, keep)");
        }
      } else if (arg == "--viewpoint") {
        front.viewpoint = ParseVector3(arg, cursor.Value());
      } else if (arg == "--normal-k") {
        front.normal_neighbours = cursor.Number<int>();
      } else if (arg == "--normal-radius") {
        front.normal_radius = cursor.Number<double>();
      } else if (arg == "--keep-outliers") {
        front.remove_outliers = false;
      } else if (arg == "--remove-plane") {
        front.remove_plane = true;
      } else if (arg == "--table-clearance") {
        front.table_clearance = cursor.Number<double>();
        Require(front.table_clearance >= 0 && std::isfinite(front.table_clearance), arg,
                "finite and >= 0", front.table_clearance);
      } else if (arg == "--complete") {
        const std::string& v = cursor.Value();
        if (v == "default") {
          front.complete = frontend::Completion::kDefault;
        } else if (v == "none") {
          front.complete = frontend::Completion::kNone;
        } else if (v == "symmetry") {
          front.complete = frontend::Completion::kSymmetry;
        } else if (v == "primitive") {
          front.complete = frontend::Completion::kPrimitive;
        } else if (v == "auto") {
          front.complete = frontend::Completion::kAuto;
        } else {
          throw UsageError("--complete: unknown completion '" + v +
                           "' (known: default, none, symmetry, primitive, auto)");
        }
      } else if (arg == "--up") {
        front.up = ParseVector3(arg, cursor.Value());
        if (!(front.up->norm() > 0)) throw UsageError("--up: the direction must not be zero");
      } else if (arg == "--max-predicted") {
        options.max_predicted = cursor.Number<int>();
      } else if (arg == "--plane-distance") {
        front.plane_distance = cursor.Number<double>();
        Require(front.plane_distance > 0 && std::isfinite(front.plane_distance), arg,
                "finite and > 0", front.plane_distance);
      } else if (arg == "--cluster") {
        const std::string& v = cursor.Value();
        if (v == "largest") {
          front.cluster = frontend::ClusterChoice::kLargest;
        } else if (v == "nearest") {
          front.cluster = frontend::ClusterChoice::kNearest;
        } else {
          throw UsageError("--cluster: unknown choice '" + v + "' (known: largest, nearest)");
        }
      } else if (arg == "--cluster-near") {
        front.cluster_near = ParseVector3(arg, cursor.Value());
        if (front.cluster == frontend::ClusterChoice::kNone) {
          front.cluster = frontend::ClusterChoice::kNearest;
        }
      } else if (arg == "--cluster-tolerance") {
        front.cluster_tolerance = cursor.Number<double>();
        Require(front.cluster_tolerance > 0 && std::isfinite(front.cluster_tolerance), arg,
                "finite and > 0", front.cluster_tolerance);
      } else if (arg == "--mesh-samples") {
        front.mesh_samples = cursor.Number<int>();
      } else if (arg == "--crop-box") {
        const std::vector<double> v = ParseList(arg, cursor.Value(), 6);
        front.crop_box = std::make_pair(Eigen::Vector3d(v[0], v[1], v[2]),
                                        Eigen::Vector3d(v[3], v[4], v[5]));
      } else if (arg == "--crop-sphere") {
        const std::vector<double> v = ParseList(arg, cursor.Value(), 4);
        front.crop_sphere = std::make_pair(Eigen::Vector3d(v[0], v[1], v[2]), v[3]);
      } else if (arg == "--crop-indices") {
        const std::string& text = cursor.Value();
        for (double v : ParseList(arg, text, 0)) {
          if (v != std::floor(v) || v < 0 || v > 2147483647.0) {
            throw UsageError("--crop-indices: " + NumberText(v) + " is not a point index");
          }
          front.crop_indices.push_back(static_cast<int>(v));
        }
      } else if (arg == "--flat-fraction") {
        front.flat_fraction = cursor.Number<double>();
      } else if (arg == "--points") {
        front.target_points = cursor.Number<int>();
      } else if (!arg.empty() && arg[0] == '-') {
        throw UsageError("unknown option '" + arg + "'");
      } else {
        files.push_back(arg);
      }
    }
    if (verify && options.fingers * options.cone_edges > kMaxHullWrenches) {
      throw UsageError("--verify needs the hull of fingers x edges = " +
                       std::to_string(options.fingers * options.cone_edges) +
                       " wrenches, more than the " + std::to_string(kMaxHullWrenches) +
                       " accepted");
    }
    if (!files.empty() && !object_name.empty()) {
      throw UsageError("give either FILEs or --object, not both");
    }
    if (!(normal_error_deg >= 0 && normal_error_deg < 90)) {
      throw UsageError("--normal-error must be in [0, 90) degrees, got " +
                       NumberText(normal_error_deg));
    }
    ValidatePlanOptions(options, front);
    if (!json_path.empty()) RequireWritable("--json", json_path, true);
    if (!ply_path.empty()) RequireWritable("--export-ply", ply_path);
    if (!svg_path.empty()) RequireWritable("--svg", svg_path);
  } catch (const UsageError& e) {
    err << "fcgrasp plan: " << e.what() << " (see fcgrasp plan --help)\n";
    return 2;
  }

  // The hand first: a file that is no hand fails before any planning.
  std::unique_ptr<HandPlacer> hand;
  if (!hand_path.empty()) {
    try {
      hand = Pipeline().load_hand(hand_path, hand_tips);
    } catch (const std::exception& e) {
      err << "fcgrasp plan: --hand " << hand_path << ": " << e.what() << "\n";
      return 2;
    }
    if (fingers_given && options.fingers != hand->fingers()) {
      err << "fcgrasp plan: --fingers " << options.fingers << " but the hand " << hand->name()
          << " (" << hand_path << ") has " << hand->fingers() << " fingertips\n";
      return 2;
    }
    options.fingers = hand->fingers();
    try {
      // The options again, with the hand's fingers (--max-predicted, the exact checker's size).
      ValidatePlanOptions(options, front);
      if (verify && options.fingers * options.cone_edges > kMaxHullWrenches) {
        throw UsageError("--verify needs the hull of fingers x edges = " +
                         std::to_string(options.fingers * options.cone_edges) +
                         " wrenches, more than the " + std::to_string(kMaxHullWrenches) +
                         " accepted");
      }
    } catch (const std::exception& e) {
      err << "fcgrasp plan: --hand " << hand_path << " (" << hand->fingers()
          << " fingertips): " << e.what() << "\n";
      return 2;
    }
  } else if (!hand_tips.empty() || hand_clearance) {
    err << "fcgrasp plan: " << (hand_tips.empty() ? "--hand-clearance" : "--hand-tips")
        << " needs --hand (see fcgrasp plan --help)\n";
    return 2;
  }

  PlanReport report;
  report.mu = options.mu;
  report.normal_error_deg = normal_error_deg;
  constexpr double kPi = 3.14159265358979323846;
  if (normal_error_deg > 0) {
    // Every cone narrowed by the extra margin too: any force of the narrowed cone around a
    // normal that is off by at most DEG lies in the true cone of half-angle atan(mu).
    const double half_angle = std::atan(options.mu) - normal_error_deg * kPi / 180;
    if (!(options.mu > 0) || half_angle <= 0) {
      err << "fcgrasp plan: --normal-error " << normal_error_deg
          << " degrees leaves no friction cone: mu " << options.mu << " has a half-angle of "
          << Fixed(std::atan(std::max(options.mu, 0.0)) * 180 / kPi, 2) << " degrees\n";
      return 2;
    }
    options.normal_margin = normal_error_deg * kPi / 180;
  }

  const std::string input =
      files.empty() ? (object_name.empty() ? "sphere" : object_name)
                    : (files.size() == 1 ? files[0]
                                         : files[0] + " + " + std::to_string(files.size() - 1) +
                                               " more views");
  ProgressLine progress(err, ProgressLine::StderrIsTerminal());
  front.on_step = [&progress](const std::string& step) { progress.Step(step); };
  const auto t_load = Clock::now();
  // --time-limit bounds what the user waits for: reading and the front end count too.
  options.answer_started = t_load;
  std::optional<ObjectModel> object;
  frontend::PreparedObject prepared;
  double load_ms = 0.0;
  try {
    if (files.empty()) {
      object.emplace(MakeBuiltinObject(input));
      load_ms = MsSince(t_load);
    } else {
      std::vector<frontend::Surface> views;
      for (const std::string& f : files) {
        progress.Step("reading " + f);
        views.push_back(frontend::LoadSurface(f));
      }
      load_ms = MsSince(t_load);
      try {
        front.keep_object_points = hand != nullptr;  // the hand's obstacle
        prepared = Pipeline().prepare_views(views, front);
      } catch (const std::invalid_argument& e) {
        throw std::runtime_error(input + ": " + e.what());
      } catch (const frontend::UngraspableObject& e) {
        // A valid view that no shape explains, or a flat object: like "no grasp exists".
        progress.Step("");
        err << "fcgrasp plan: " << input << ": " << e.what() << "\n";
        return 1;
      }
      ObjectModelOptions mo;
      mo.observed = prepared.observed;
      mo.torque_reference = prepared.torque_reference;
      mo.torque_scale = prepared.torque_scale;
      const frontend::PipelineReport& pr = prepared.report;
      if (pr.file_normals_reoriented) {
        progress.Step("");
        err << "fcgrasp plan: " << input << ": the file's normals disagree with the "
            << (pr.single_view ? "orientation towards the sensor" : "outward orientation")
            << " at " << pr.file_normals_disagreeing << " of " << pr.object_points
            << " points (" << Fixed(100.0 * pr.file_normals_disagreeing / std::max(1, pr.object_points), 1)
            << "%): re-oriented (--orientation keep keeps them)\n";
      }
      try {
        object.emplace(prepared.points, prepared.normals, mo, prepared.uncertainty);
      } catch (const std::invalid_argument& e) {
        throw std::runtime_error(input + ": " + e.what());
      }
      report.pipeline = &prepared.report;
      report.source_index = prepared.source_index;
      report.normals_ms = prepared.report.normals_ms;
    }
  } catch (const std::exception& e) {
    progress.Step("");
    err << "fcgrasp plan: " << e.what() << "\n";
    return 2;
  }
  if (object->size() < options.fingers) {
    progress.Step("");
    err << "fcgrasp plan: " << input << ": " << object->size() << " points left for "
        << options.fingers << " fingers: a grasp needs at least one point per finger\n";
    return 2;
  }

  SynthesisResult result;
  try {
    progress.Step("planning grasps");
    // The planner's necessary check uses the user's cones, not the narrowed ones, so that its
    // "no grasp exists" is about the object.
    if (hand) {
      progress.Step("planning grasps and placing the hand");
      // A file's object at full resolution, or the built-in object's own points.
      const Eigen::Matrix3Xd& obstacle = report.pipeline ? prepared.object_points : object->points();
      HandSearch search = hand->Search(*object, options, obstacle,
                                       report.pipeline ? report.pipeline->table : std::nullopt,
                                       hand_clearance.value_or(kHandClearance));
      report.hand_summary = search.summary;
      result = std::move(search.result);
      report.hands = std::move(search.hands);
      report.hand_name = hand->name();
      report.hand_path = hand_path;
      report.hand_tried = search.tried;
    } else {
      result = PlanGrasps(*object, options);
    }
  } catch (const std::invalid_argument& e) {
    progress.Step("");
    err << "fcgrasp plan: " << e.what() << "\n";
    return 2;
  }

  report.input = input;
  report.object = &*object;
  report.options = options;
  report.result = &result;
  report.load_ms = load_ms;
  std::vector<ExactCheckResult> exact;
  const ExactClosureChecker checker;
  if (verify || rank == "epsilon") {
    progress.Step("verifying with the exact checker");
    for (const Grasp& g : result.grasps) {
      exact.push_back(checker.Check(GraspWrenches(*object, g)));
      report.epsilon.push_back(exact.back().epsilon);
    }
  }
  if (rank != "found") {
    // Largest first; ties keep the order found.
    std::vector<size_t> order(result.grasps.size());
    for (size_t g = 0; g < order.size(); ++g) order[g] = g;
    std::stable_sort(order.begin(), order.end(), [&](size_t a, size_t b) {
      return rank == "epsilon" ? exact[a].epsilon > exact[b].epsilon
                               : result.grasps[a].normal_tolerance > result.grasps[b].normal_tolerance;
    });
    std::vector<Grasp> grasps;
    std::vector<ExactCheckResult> checks;
    std::vector<double> epsilon;
    std::vector<PlacedHand> hands;
    for (size_t g : order) {
      grasps.push_back(std::move(result.grasps[g]));
      if (!report.hands.empty()) hands.push_back(std::move(report.hands[g]));
      if (!exact.empty()) {
        checks.push_back(exact[g]);
        epsilon.push_back(report.epsilon[g]);
      }
    }
    result.grasps = std::move(grasps);
    report.hands = std::move(hands);
    exact = std::move(checks);
    report.epsilon = std::move(epsilon);
  }
  // --verify: each robustness figure is a threshold of the exact checker, 0.01 deg either side
  // (closing only by the rounding of the wrenches' doubles, epsilon < 1e-15, counts as not).
  std::vector<int> figures_confirmed;
  if (verify) {
    auto closes = [&](const Grasp& g, double mu) {
      const ExactCheckResult e =
          checker.Check(UniformConeWrenches(*object, g.contacts, mu, options.cone_edges));
      return e.force_closure && e.epsilon >= 1e-15;
    };
    constexpr double kStep = 0.01 * kPi / 180;
    for (const Grasp& g : result.grasps) {
      const double half = std::atan(g.min_mu);
      bool ok = closes(g, std::tan(half + kStep));
      if (half > kStep) ok = ok && !closes(g, std::tan(half - kStep));
      figures_confirmed.push_back(ok);
    }
  }
  progress.Step("");

  try {
    std::vector<frontend::HandShapes> hands;
    for (const PlacedHand& h : report.hands) hands.push_back(h.shapes);
    if (!ply_path.empty()) frontend::WriteGraspPly(ply_path, *object, result.grasps, 0, hands);
    if (!svg_path.empty()) {
      frontend::WriteGraspSvg(svg_path, *object, result.grasps, input,
                              report.pipeline ? report.pipeline->up : Eigen::Vector3d::Zero(),
                              hands);
    }
  } catch (const std::exception& e) {
    err << "fcgrasp plan: " << e.what() << "\n";
    return 2;
  }
  if (!json_path.empty()) {
    if (json_path == "-") {
      WritePlanJson(out, report);
    } else if (const std::string problem =
                   WriteFile(json_path, [&report](std::ostream& f) { WritePlanJson(f, report); });
               !problem.empty()) {
      err << "fcgrasp plan: --json: " << problem << "\n";
      return 2;
    }
  }

  // With --json - the JSON owns standard output, so the summary goes to standard error.
  std::ostream& summary = json_path == "-" ? err : out;
  const SynthesisStats& s = result.stats;
  summary << "fcgrasp plan: " << input << " (" << object->size() << " points), " << options.fingers
          << " fingers, mu " << report.mu;
  if (normal_error_deg > 0) {
    summary << " (planned with " << Fixed(NarrowedMu(options.mu, options.normal_margin), 4)
            << " for normal errors up to " << normal_error_deg << " deg beyond each bound)";
  }
  summary << ", " << options.cone_edges << " cone edges, seed " << options.seed << "\n";
  const long excluded = s.excluded_orientation + s.excluded_normal_error;
  if (report.pipeline) {
    const frontend::PipelineReport& p = *report.pipeline;
    summary << "front end: " << p.input_points << " points read";
    if (p.finite_points != p.input_points) summary << ", " << p.finite_points << " finite";
    if (p.plane_inliers) summary << ", " << p.plane_inliers << " removed with the plane";
    if (p.clusters) summary << ", 1 of " << p.clusters << " clusters kept";
    if (p.outliers) summary << ", " << p.outliers << " outliers removed";
    summary << "; normals " << p.normals << "; " << p.object_points << " object points";
    if (p.region_points != p.object_points) summary << ", " << p.region_points << " in the region";
    if (p.output_points != p.region_points) summary << ", downsampled to " << p.output_points;
    summary << " (" << Fixed(load_ms + p.total_ms, 1) << " ms)\n";
    if (p.single_view || p.completion != "none") {
      summary << "single view: " << p.completion_reason << "\n";
    }
    if (p.completion != "none") {
      summary << "completion: " << p.completion << ", " << p.predicted_points
              << " predicted points added (" << Fixed(100.0 * p.completion_free_space, 1)
              << "% of them where the sensor saw empty space); " << object->predicted_points()
              << " of the " << object->size() << " planner points are predicted\n"
              << "  candidates: " << p.completion_candidates << "\n";
    }
    if (p.table_clearance_excluded > 0) {
      summary << "table: " << p.table_clearance_excluded << " points within "
              << NumberText(front.table_clearance) << " of it are not contacts\n";
    }
  }
  if (excluded > 0) {
    summary << "contacts: " << excluded << " of " << object->size() << " points excluded, "
            << s.excluded_orientation << " whose normals may point inward (the surface's other "
            << "side within a few noise widths) and " << s.excluded_normal_error
            << " whose error bound" << (normal_error_deg > 0 ? " plus --normal-error" : "")
            << " reaches the friction angle (" << Fixed(std::atan(report.mu) * 180 / kPi, 1)
            << " deg)\n";
  }
  if (result.stop_reason == StopReason::kOneSidedForces) {
    // Rounded to the printed digits first, so that no "-0.000" appears.
    const Eigen::Vector3d d = (result.one_sided.direction * 1000).array().round() / 1000 + 0.0;
    summary << "no force-closure grasp exists: every "
            << (result.one_sided.coulomb_one_sided ? "friction cone" : "linearised friction cone")
            << " of the " << object->size() - excluded
            << (excluded > 0 ? " points that can be contacts" : " points")
            << " lies in one open half-space (all contact forces push along d = ("
            << Fixed(d.x(), 3) << ", " << Fixed(d.y(), 3) << ", " << Fixed(d.z(), 3)
            << ") by at least " << Fixed(std::asin(std::min(1.0, result.one_sided.margin)) * 180 / kPi, 1)
            << " deg), so "
            << (result.one_sided.coulomb_one_sided
                    ? "nothing can hold the object against a push along -d, even with the true "
                      "Coulomb cones.\n"
                    : "with these cones nothing can hold the object against a push along -d (the "
                      "true Coulomb cones reach past that plane: more --edges may find a grasp).\n")
            << (report.pipeline && report.pipeline->single_view
                    ? frontend::SingleViewAdvice(*report.pipeline) + "\n"
                    : "The points cover one side of the object only: add points from the other "
                      "sides (merge views, or widen the crop).\n");
    if (!json_path.empty() && json_path != "-") summary << "JSON written to " << json_path << "\n";
    return 1;
  }
  summary << "found " << result.grasps.size() << " of " << options.grasps << " grasps in "
          << Fixed(s.elapsed_ms, 2) << " ms: " << s.iterations << " first-finger sets drawn, "
          << s.candidates_tested << " nth-finger candidates tested";
  if (result.stop_reason != StopReason::kFoundAll) {
    summary << " (" << Describe(result.stop_reason, options) << ")";
  }
  summary << "\n";
  if (hand && report.hand_tried > 0) {
    summary << "hand " << report.hand_name << ": " << report.hand_summary << "\n";
  }
  if (object->predicted_points() > 0 && !result.grasps.empty()) {
    long predicted = 0, contacts = 0;
    for (const Grasp& g : result.grasps) {
      for (bool seen : g.observed) predicted += seen ? 0 : 1;
      contacts += static_cast<long>(g.contacts.size());
    }
    summary << "completed shape: " << predicted << " of the " << contacts
            << " contacts are on predicted points (at most "
            << (options.max_predicted < 0 ? std::string("any") : std::to_string(options.max_predicted))
            <<  " per grasp, marked *); each grasp is force closure on the completed shape, which is the "
               "seen points plus a guess of the unseen side\n";
  }
  // A terminal gets the first grasps; all of them go to the JSON.
  constexpr size_t kShown = 20;
  for (size_t g = 0; g < result.grasps.size(); ++g) {
    if (g == kShown) {
      summary << "  ... and " << result.grasps.size() - kShown << " more"
              << (json_path.empty() ? " (--json FILE writes them all)" : " in the JSON") << "\n";
      break;
    }
    const Grasp& grasp = result.grasps[g];
    summary << "  grasp " << g + 1 << ": contacts";
    for (size_t c = 0; c < grasp.contacts.size(); ++c) {
      summary << ' ' << grasp.contacts[c] << (grasp.observed[c] ? "" : "*");
    }
    summary << "  basis quality " << Fixed(grasp.basis_quality, 4) << "  tolerance "
            << Fixed(grasp.normal_tolerance * 180 / kPi, 2) << " deg  min mu "
            << Fixed(grasp.min_mu, 4) << "  test " << ToString(grasp.test);
    if (verify) {
      summary << "  exact: " << (exact[g].force_closure ? "force closure" : "NOT FORCE CLOSURE")
              << ", epsilon " << Fixed(exact[g].epsilon, 5)
              << (figures_confirmed[g] ? ", tolerance confirmed" : ", TOLERANCE NOT CONFIRMED");
    }
    summary << "\n";
    if (g < report.hands.size()) summary << "    " << HandText(report.hands[g]) << "\n";
  }
  if (!json_path.empty() && json_path != "-") summary << "JSON written to " << json_path << "\n";
  if (!ply_path.empty()) summary << "PLY written to " << ply_path << "\n";
  if (!svg_path.empty()) summary << "SVG written to " << svg_path << "\n";
  for (size_t g = 0; g < figures_confirmed.size(); ++g) {
    if (!figures_confirmed[g]) {
      err << "fcgrasp plan: internal error: grasp " << g + 1
          << "'s normal tolerance and min mu are not confirmed by the exact checker; please "
             "report it with this command\n";
      return 3;
    }
  }
  for (size_t g = 0; g < exact.size(); ++g) {
    if (!exact[g].force_closure) {
      err << "fcgrasp plan: internal error: grasp " << g + 1
          << " is not force closure by the exact checker; please report it with this command\n";
      return 3;
    }
  }
  if (result.grasps.empty() && hand && report.hand_tried > 0) {
    summary << "no grasp the hand reaches: " << report.hand_summary << "\n";
    return 1;
  }
  if (result.grasps.empty()) {
    summary << "no force-closure grasp found: " << Describe(result.stop_reason, options) << "\n";
    if (result.stop_reason == StopReason::kTooFewContacts) {
      summary << "the normals of " << excluded << " of the " << object->size()
              << " points are too uncertain to plan on: try "
              << (s.excluded_orientation > 0 ? "the sensor's noise (--noise), " : "")
              << "another neighbourhood (--normal-k), a larger --mu, or no bounds "
                 "(--normal-confidence off)\n";
    } else if (result.stop_reason == StopReason::kNoClosingSet) {
      summary << "the points that can be contacts (" << excluded << " of the " << object->size()
              << " excluded) are too few to close a grasp with their cones";
      if (report.pipeline && report.pipeline->single_view) {
        summary << ". " << frontend::SingleViewAdvice(*report.pipeline);
      } else {
        summary << ": try another neighbourhood (--normal-k), a larger --mu, or no bounds "
                   "(--normal-confidence off)";
      }
      summary << "\n";
    } else if (s.rejected_closing > 0) {
      summary << "in " << s.rejected_closing << " of " << s.iterations
              << " sets drawn an nth finger was found but the first " << options.fingers - 1
              << " fingers already closed without it: use fewer --fingers, a lower --mu, or "
                 "--allow-closing-first\n";
    } else if (2 * s.rejected_quality > s.iterations) {
      summary << s.rejected_quality << " of " << s.iterations
              << " first-finger sets were below the basis quality threshold: lower --threshold\n";
    } else {
      summary << "try a larger --time-limit or --max-iterations, or a larger --mu\n";
    }
    return 1;
  }
  return 0;
}

}  // namespace fcgrasp::apps
