#include "apps/plan_arguments.h"

#include <cmath>
#include <string>
#include <utility>
#include <vector>

#include "cli/arguments.h"
#include "cli/option_table.h"
#include "cli/output_file.h"
#include "fcgrasp/exact_checker.h"
#include "fcgrasp/friction_cone.h"

namespace fcgrasp::apps {
namespace {

using cli::NumberText;
using cli::OptionTable;
using cli::ParseNumber;
using cli::Range;
using cli::Require;
using cli::UsageError;
using cli::Vector3Text;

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

// "1,2,3" as exactly `count` finite numbers (any number for 0), or a UsageError naming the flag.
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

// `text` as one of `choices`' values, or "FLAG: unknown NOUN 'text' (known: a, b, ...)".
template <typename T>
T Choose(const std::string& flag, const std::string& noun, const std::string& text,
         const std::vector<std::pair<std::string, T>>& choices) {
  std::string known;
  for (const auto& [name, value] : choices) {
    if (name == text) return value;
    known += (known.empty() ? "" : ", ") + name;
  }
  throw UsageError(flag + ": unknown " + noun + " '" + text + "' (known: " + known + ")");
}

template <typename T>
Range<T> AtLeast(T least) {
  return {[least](T v) { return v >= least; }, ">= " + std::to_string(least)};
}
Range<double> FiniteAtLeastZero() {
  return {[](double v) { return std::isfinite(v) && v >= 0; }, "finite and >= 0"};
}
Range<double> FinitePositive() {
  return {[](double v) { return std::isfinite(v) && v > 0; }, "finite and > 0"};
}

void DeclareInput(OptionTable& t, PlanArguments& a) {
  t.Group("input");
  t.Positional("FILE",
               "a mesh or a point cloud: .pcd (ascii, binary, binary_compressed), .ply (ascii or "
               "binary, with or without normals and faces), .obj, .stl, .off, .xyz/.txt/.pts; "
               "several files are registered views of one object, merged",
               [&a](const std::string& f) { a.files.push_back(f); });
  t.Value("--object", "NAME",
          "built-in object: sphere (default; the paper's 762 points), box, cylinder",
          [&a](const std::string& v) { a.object_name = v; });
}

void DeclareNormals(OptionTable& t, frontend::PipelineOptions& f) {
  using frontend::NormalOrientation;
  using frontend::NormalSource;
  t.Value("--normals", "SRC",
          "auto (default: a mesh's faces, else the file's normals, else estimated), file, "
          "faces, estimate",
          [&f](const std::string& v) {
            f.normals = Choose<NormalSource>("--normals", "source", v,
                                             {{"auto", NormalSource::kAuto},
                                              {"file", NormalSource::kFile},
                                              {"faces", NormalSource::kFaces},
                                              {"estimate", NormalSource::kEstimate}});
          });
  t.Value("--orientation", "O",
          "auto (default: towards the sensor when the file gives one outside the points, else "
          "outward), viewpoint, outward, or keep (a file's normals as they are; otherwise they "
          "are re-oriented when more than a quarter disagree with this orientation)",
          [&f](const std::string& v) {
            f.orientation = Choose<NormalOrientation>(
                "--orientation", "orientation", v,
                {{"auto", NormalOrientation::kAuto},
                 {"viewpoint", NormalOrientation::kViewpoint},
                 {"outward", NormalOrientation::kOutward},
                 {"keep", NormalOrientation::kKeep}});
          });
  t.Value("--normal-confidence", "on|off",
          "bound each estimated normal's error and its orientation from its neighbourhood, "
          "narrow each contact's cone by its own bound and leave out points that may point "
          "inward (default on)",
          [&f](const std::string& v) {
            if (v != "on" && v != "off") {
              throw UsageError("--normal-confidence must be on or off, got '" + v + "'");
            }
            f.normal_confidence = v == "on";
          });
  t.Number("--noise", "S",
           "sensor noise (standard deviation), input units (default: estimated from the points)",
           &f.noise, FinitePositive());
  t.Value("--viewpoint", "X,Y,Z", "sensor origin (overrides the file's)",
          [&f](const std::string& v) { f.viewpoint = ParseVector3("--viewpoint", v); });
  t.Number("--normal-k", "K", "neighbours for normal estimation (default 100)",
           &f.normal_neighbours, AtLeast(3));
  t.Number("--normal-radius", "R", "neighbourhood radius instead of k, input units",
           &f.normal_radius, FiniteAtLeastZero());
  t.Flag("--keep-outliers", "no statistical outlier removal before estimating normals",
         [&f] { f.remove_outliers = false; });
}

void DeclareTableAndCompletion(OptionTable& t, frontend::PipelineOptions& f) {
  using frontend::Completion;
  t.Flag("--remove-plane", "remove the largest plane (a table), keep the sensor's side",
         [&f] { f.remove_plane = true; });
  t.Number("--plane-distance", "D", "its RANSAC inlier distance (default 0.4% of the diagonal)",
           &f.plane_distance, FinitePositive());
  t.Number("--table-clearance", "D",
           "once the table is removed, points within D of it are not contacts: no finger "
           "reaches under the object (default 0.01, a fingertip's radius in metres; 0 = none)",
           &f.table_clearance, FiniteAtLeastZero());
  t.Value("--complete", "C",
          "complete a single view's unseen side: default (auto on a single view with a sensor "
          "origin and --remove-plane or --up, and nothing else; planned as seen when no shape "
          "explains it), none, symmetry (mirror about the most plausible vertical plane), "
          "primitive (a fitted cylinder, sphere or box) or auto (the candidate the sensor's view "
          "contradicts least); all but default and none need the sensor origin and "
          "--remove-plane or --up",
          [&f](const std::string& v) {
            f.complete = Choose<Completion>("--complete", "completion", v,
                                            {{"default", Completion::kDefault},
                                             {"none", Completion::kNone},
                                             {"symmetry", Completion::kSymmetry},
                                             {"primitive", Completion::kPrimitive},
                                             {"auto", Completion::kAuto}});
          });
  t.Value("--up", "X,Y,Z", "the up direction, for completion without a table",
          [&f](const std::string& v) {
            f.up = ParseVector3("--up", v);
            if (!(f.up->norm() > 0)) throw UsageError("--up: the direction must not be zero");
          });
}

void DeclareRegion(OptionTable& t, frontend::PipelineOptions& f) {
  using frontend::ClusterChoice;
  t.Value("--cluster", "C", "Euclidean clustering: largest, or nearest (to --cluster-near)",
          [&f](const std::string& v) {
            f.cluster = Choose<ClusterChoice>(
                "--cluster", "choice", v,
                {{"largest", ClusterChoice::kLargest}, {"nearest", ClusterChoice::kNearest}});
          });
  t.Value("--cluster-near", "X,Y,Z", "the point the nearest cluster is chosen by",
          [&f](const std::string& v) {
            f.cluster_near = ParseVector3("--cluster-near", v);
            if (f.cluster == ClusterChoice::kNone) f.cluster = ClusterChoice::kNearest;
          });
  t.Number("--cluster-tolerance", "D",
           "largest gap inside a cluster (default 4x the point spacing)", &f.cluster_tolerance,
           FinitePositive());
  // 10 million samples are 480 MB of points and normals before any step; more is a typo.
  t.Number("--mesh-samples", "N", "sample N points uniformly on a mesh instead of its vertices",
           &f.mesh_samples, Range<int>{[](int v) { return v >= 0 && v <= 10000000; },
                                       "in [0, 10000000]"});
  t.Value("--crop-box", "X0,Y0,Z0,X1,Y1,Z1", "grasp region: an axis-aligned box",
          [&f](const std::string& text) {
            const std::vector<double> v = ParseList("--crop-box", text, 6);
            const Eigen::Vector3d lo(v[0], v[1], v[2]), hi(v[3], v[4], v[5]);
            if (!(lo.array() <= hi.array()).all()) {
              throw UsageError("--crop-box: the minimum corner " + Vector3Text(lo) +
                               " exceeds the maximum " + Vector3Text(hi));
            }
            f.crop_box = std::make_pair(lo, hi);
          });
  t.Value("--crop-sphere", "X,Y,Z,R", "grasp region: a ball", [&f](const std::string& text) {
    const std::vector<double> v = ParseList("--crop-sphere", text, 4);
    Require(v[3] > 0, "--crop-sphere", "a radius > 0", v[3]);
    f.crop_sphere = std::make_pair(Eigen::Vector3d(v[0], v[1], v[2]), v[3]);
  });
  t.Value("--crop-indices", "I,J,..", "grasp region: point indices of the file",
          [&f](const std::string& text) {
            for (double v : ParseList("--crop-indices", text, 0)) {
              if (v != std::floor(v) || v < 0 || v > 2147483647.0) {
                throw UsageError("--crop-indices: " + NumberText(v) + " is not a point index");
              }
              f.crop_indices.push_back(static_cast<int>(v));
            }
          });
  t.Number("--flat-fraction", "F",
           "keep the fraction F of the region whose neighbourhoods are flattest (estimated "
           "normals are reliable there)",
           &f.flat_fraction, Range<double>{[](double v) { return v > 0 && v <= 1; }, "in (0, 1]"});
  t.Number("--points", "N", "downsample the region to about N points (default 3000, 0 = all)",
           &f.target_points, AtLeast(0));
}

void DeclareCones(OptionTable& t, PlanArguments& a) {
  SynthesisOptions& o = a.options;
  t.Value("--fingers", "N", "number of fingers, 4 to 32 (default 4)", [&a](const std::string& v) {
    a.options.fingers = ParseNumber<int>("--fingers", v);
    a.fingers_given = true;
  });
  t.Number("--mu", "X", "Coulomb friction coefficient, (0, 1000] (default 0.5)", &o.mu,
           Range<double>{[](double v) { return v > 0 && v <= FrictionCone::kMaxMu; },
                         "in (0, 1000]"});
  t.Number("--normal-error", "DEG",
           "an extra margin for normal errors up to DEG degrees at every contact: every cone is "
           "narrowed by DEG more, so the planned forces stay inside the true Coulomb cone "
           "(default 0)",
           &a.normal_error_deg,
           Range<double>{[](double v) { return v >= 0 && v < 90; }, "in [0, 90) degrees"});
  t.Number("--edges", "M", "edges of the linearised friction cone, 3 to 128 (default 3)",
           &o.cone_edges,
           Range<int>{[](int v) { return v >= 3 && v <= FrictionCone::kMaxConeEdges; },
                      "in [3, " + std::to_string(FrictionCone::kMaxConeEdges) + "]"});
}

void DeclareSearch(OptionTable& t, SynthesisOptions& o, frontend::PipelineOptions& f) {
  t.Number("--grasps", "K", "number of distinct grasps to find (default 1)", &o.grasps,
           AtLeast(1));
  t.Number("--threshold", "Q",
           "minimum basis quality of the first n-1 fingers, [0,1) (default 0)",
           &o.quality_threshold,
           Range<double>{[](double v) { return v >= 0 && v < 1; }, "in [0, 1)"});
  t.Number("--alpha", "A",
           "probability of testing one nth finger instead of scanning, [0,1] (default 0.5)",
           &o.alpha, Range<double>{[](double v) { return v >= 0 && v <= 1; }, "in [0, 1]"});
  t.Number("--nbpoints", "N",
           "nth-finger candidates scanned per first-finger set (default 100)", &o.nbpoints,
           AtLeast(1));
  t.Number("--seed", "S", "random seed (default 1): same seed, same grasps", &o.seed);
  t.Value("--threads", "N",
          "threads, 0 = all cores (default 1); the grasps do not depend on it (the front end "
          "uses all cores unless it is given)",
          [&o, &f](const std::string& v) {
            o.threads = ParseNumber<int>("--threads", v);
            Require(o.threads >= 0, "--threads", ">= 0", o.threads);
            f.threads = o.threads;  // the front end too; without it, all cores
          });
  t.Number("--min-distance", "D", "minimum distance between contacts, input units (default 0)",
           &o.min_contact_distance, FiniteAtLeastZero());
  t.Number("--max-predicted", "K",
           "at most K contacts of a grasp on points that --complete predicted, -1 = any "
           "(default 2)",
           &o.max_predicted);
  t.Number("--max-iterations", "N", "first-finger sets to draw per grasp at most (default "
           "1000000)", &o.max_iterations, AtLeast(1L));
  t.Number("--time-limit", "S",
           "seconds before giving up, from reading the input to the grasps (default 10)",
           &o.time_limit_s, Range<double>{[](double v) { return v > 0; }, "> 0 seconds"});
}

void DeclareTests(OptionTable& t, PlanArguments& a) {
  SynthesisOptions& o = a.options;
  t.Flag("--allow-closing-first", "do not reject first n-1 fingers that already close",
         [&o] { o.reject_closing_first_contacts = false; });
  t.Value("--test", "NAME",
          "nth-finger test: basis (the paper's sufficient test, default), cone (complete for "
          "the normal force), cone-full (complete for the whole friction cone) or classic (a "
          "qhull hull of all wrenches, the paper's baseline)",
          [&o](const std::string& v) {
            if (!ParseClosureTestKind(v, &o.test)) {
              throw UsageError("--test: unknown test '" + v + "' (known: " + ClosureTestNames() +
                               ")");
            }
          });
  t.Flag("--deepest",
         "keep the scanned candidate with the largest test margin, not the first accepted "
         "(slower, deeper completions)",
         [&o] { o.deepest_completion = true; });
  t.Flag("--verify",
         "re-check every grasp with the exact checker and report its epsilon (largest-ball "
         "quality); confirm its normal tolerance and min mu at 0.01 deg either side",
         [&a] { a.verify = true; });
  t.Value("--rank", "R",
          "order of the grasps: found (default), epsilon (largest first, from the exact "
          "checker) or tolerance (largest first)",
          [&a](const std::string& v) {
            a.rank = Choose<std::string>("--rank", "order", v,
                                         {{"found", "found"},
                                          {"epsilon", "epsilon"},
                                          {"tolerance", "tolerance"}});
          });
}

void DeclareHand(OptionTable& t, PlanArguments& a) {
  t.Group("hand");
  t.Value("--hand", "URDF",
          "only grasps this hand reaches: each planned grasp gets a palm pose and joint values "
          "that bring a fingertip onto every contact, free of collisions with the object and the "
          "table (--fingers is the hand's; --time-limit covers the placements too)",
          [&a](const std::string& v) { a.hand_path = v; });
  t.Value("--hand-tips", "L1,L2,..", "the fingertip links (default: the URDF's leaf links)",
          [&a](const std::string& v) { a.hand_tips = SplitNames("--hand-tips", v); });
  t.Value("--hand-clearance", "D",
          "the palm and every link but the distal ones keep D from the object's points (input "
          "units; default 0.002)",
          [&a](const std::string& v) {
            const double d = ParseNumber<double>("--hand-clearance", v);
            Require(std::isfinite(d) && d >= 0, "--hand-clearance", "finite and >= 0", d);
            a.hand_clearance = d;
          });
}

void DeclareOutput(OptionTable& t, PlanArguments& a) {
  t.Group("output");
  t.Value("--json", "FILE", "write the plan as JSON to FILE ('-' for standard output)",
          [&a](const std::string& v) { a.json_path = v; });
  t.Value("--export-ply", "FILE",
          "the object with the contacts and friction-cone edges as a PLY (MeshLab, "
          "CloudCompare)",
          [&a](const std::string& v) { a.ply_path = v; });
  t.Value("--svg", "FILE", "three orthographic views with the contacts and cones",
          [&a](const std::string& v) { a.svg_path = v; });
}

// The table of every option, acting on `a`.
void DeclarePlanOptions(OptionTable& t, PlanArguments& a) {
  DeclareInput(t, a);
  t.Group("front end (files)");
  DeclareNormals(t, a.front);
  DeclareTableAndCompletion(t, a.front);
  DeclareRegion(t, a.front);
  t.Group("planner");
  DeclareCones(t, a);
  DeclareSearch(t, a.options, a.front);
  DeclareTests(t, a);
  DeclareHand(t, a);
  DeclareOutput(t, a);
}

OptionTable PlanTable() {
  return OptionTable(
      "usage: fcgrasp plan [FILE... | --object NAME] [options]",
      "Computes n-finger force-closure grasps (El-Khoury & Sahbani's sufficient test).",
      "exit status: 0 grasps found, 1 none found (or none can exist), 2 bad input or usage,\n"
      "  3 --verify found a planned grasp the exact checker does not confirm (a bug: report it)\n");
}

}  // namespace

void ValidateFingerOptions(const SynthesisOptions& o, bool verify) {
  Require(o.fingers >= 4 && o.fingers <= SynthesisOptions::kMaxFingers, "--fingers",
          "in [4, " + std::to_string(SynthesisOptions::kMaxFingers) + "]", o.fingers);
  Require(o.max_predicted <= o.fingers, "--max-predicted",
          "at most --fingers (" + std::to_string(o.fingers) + "), or -1 for any", o.max_predicted);
  if (verify && o.fingers * o.cone_edges > kMaxHullWrenches) {
    throw UsageError("--verify needs the hull of fingers x edges = " +
                     std::to_string(o.fingers * o.cone_edges) + " wrenches, more than the " +
                     std::to_string(kMaxHullWrenches) + " accepted");
  }
}

std::optional<PlanArguments> ParsePlanArguments(const std::vector<std::string>& args) {
  PlanArguments a;
  OptionTable table = PlanTable();
  DeclarePlanOptions(table, a);
  if (!table.Parse(args)) return std::nullopt;
  if (!a.files.empty() && !a.object_name.empty()) {
    throw UsageError("give either FILEs or --object, not both");
  }
  ValidateFingerOptions(a.options, a.verify);
  if (!a.json_path.empty()) cli::RequireWritable("--json", a.json_path, true);
  if (!a.ply_path.empty()) cli::RequireWritable("--export-ply", a.ply_path);
  if (!a.svg_path.empty()) cli::RequireWritable("--svg", a.svg_path);
  return a;
}

std::string PlanUsage() {
  PlanArguments unused;
  OptionTable table = PlanTable();
  DeclarePlanOptions(table, unused);
  return table.Usage();
}

}  // namespace fcgrasp::apps
