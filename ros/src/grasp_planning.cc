#include "grasp_planning.h"

#include <algorithm>
#include <chrono>
#include <cmath>
#include <limits>
#include <optional>
#include <sstream>
#include <stdexcept>

#include <tf2_eigen/tf2_eigen.h>

#include "cloud_conversion.h"
#include "fcgrasp/exact_checker.h"
#include "fcgrasp/friction_cone.h"
#include "fcgrasp/frontend/single_view_advice.h"
#include "fcgrasp/hand/hand_collision.h"
#include "fcgrasp/hand/hand_grasps.h"
#include "fcgrasp/hand/placement_figures.h"

namespace fcgrasp::ros1 {
namespace {

constexpr double kPi = 3.14159265358979323846;

template <typename T>
T Param(const ros::NodeHandle& nh, const std::string& name, T fallback) {
  T value = fallback;
  nh.param(name, value, fallback);
  return value;
}

template <typename... Args>
[[noreturn]] void Bad(const Args&... args) {
  std::ostringstream s;
  (s << ... << args);
  throw std::invalid_argument(s.str());
}

geometry_msgs::Point Point(const Eigen::Vector3d& v) {
  geometry_msgs::Point p;
  p.x = v.x();
  p.y = v.y();
  p.z = v.z();
  return p;
}

geometry_msgs::Vector3 Vector(const Eigen::Vector3d& v) {
  geometry_msgs::Vector3 p;
  p.x = v.x();
  p.y = v.y();
  p.z = v.z();
  return p;
}

// ~hand_tips: a list of link names, or one string of them separated by commas.
std::vector<std::string> HandTips(const ros::NodeHandle& nh) {
  std::vector<std::string> tips;
  if (!nh.hasParam("hand_tips")) return tips;
  std::string joined;
  if (nh.getParam("hand_tips", tips)) return tips;
  if (!nh.getParam("hand_tips", joined)) {
    Bad("~hand_tips must be a list of link names or one string of them separated by commas");
  }
  std::stringstream in(joined);
  for (std::string name; std::getline(in, name, ',');) {
    const size_t a = name.find_first_not_of(" \t"), b = name.find_last_not_of(" \t");
    if (a == std::string::npos) Bad("~hand_tips has an empty link name: '", joined, "'");
    tips.push_back(name.substr(a, b - a + 1));
  }
  return tips;
}

// ~hand_description (the URDF itself) or ~hand_description_file, ~hand_tips, ~hand_clearance.
void ReadHand(const ros::NodeHandle& nh, PlannerParams* p) {
  const bool text = nh.hasParam("hand_description"), file = nh.hasParam("hand_description_file");
  if (!text && !file) {
    for (const char* name : {"hand_tips", "hand_clearance"}) {
      if (nh.hasParam(name)) Bad("~", name, " needs ~hand_description or ~hand_description_file");
    }
    return;
  }
  if (text && file) Bad("~hand_description and ~hand_description_file are both set: give one");
  hand::HandOptions options;
  options.tips = HandTips(nh);
  std::string value;
  if (!nh.getParam(text ? "hand_description" : "hand_description_file", value)) {
    Bad(text ? "~hand_description must be a string (a URDF document)"
             : "~hand_description_file must be a string (a URDF file's path)");
  }
  try {
    p->hand = text ? hand::HandModel::FromUrdfString(value, options)
                   : hand::HandModel::FromUrdfFile(value, options);
  } catch (const std::exception& e) {
    Bad(text ? "~hand_description: " : "~hand_description_file " + value + ": ", e.what());
  }
  p->hand_clearance = Param(nh, "hand_clearance", p->hand_clearance);
  if (!(p->hand_clearance >= 0 && std::isfinite(p->hand_clearance))) {
    Bad("~hand_clearance must be finite and >= 0, got ", p->hand_clearance);
  }
  // The hand's obstacle: the object at full resolution, not the planner's downsampled points.
  p->pipeline.keep_object_points = true;
}

// Every finger joint of `joints` (one vector per finger) by name, finger by finger.
sensor_msgs::JointState Joints(const hand::HandModel& hand,
                               const std::vector<Eigen::VectorXd>& joints,
                               const std_msgs::Header& header) {
  sensor_msgs::JointState state;
  state.header = header;
  for (size_t f = 0; f < hand.fingers().size(); ++f) {
    const hand::Finger& finger = hand.fingers()[f];
    for (size_t j = 0; j < finger.joints.size(); ++j) {
      state.name.push_back(finger.joints[j]);
      state.position.push_back(joints.at(f)(static_cast<Eigen::Index>(j)));
    }
  }
  return state;
}

// The hand's fields of one grasp's message (ForceClosureGrasp.msg).
void FillHand(const hand::HandModel& hand, const ObjectModel& model, const Grasp& g,
              const hand::HandPlacement& placed, const Eigen::Matrix3Xd& obstacle,
              const std_msgs::Header& header, fcgrasp::ForceClosureGrasp* msg) {
  msg->has_hand = true;
  msg->hand_root_link = hand.root_link();
  msg->palm_pose = tf2::toMsg(placed.palm);
  for (const hand::FingerContact& f : hand::FingerContacts(hand, placed, model, g)) {
    msg->finger_contacts.push_back(f.contact);
    msg->tip_errors.push_back(f.tip_error);
  }
  for (const hand::Finger& f : hand.fingers()) msg->hand_tips.push_back(f.tip_link);
  msg->hand_state = Joints(hand, placed.joints, header);
  msg->pre_grasp_state = Joints(hand, placed.pre_grasp, header);
  msg->joint_limit_margin = hand::JointLimitMargin(hand, placed);
  msg->hand_clearance = hand::SmallestClearance(hand, placed, obstacle);
}

}  // namespace

PlannerParams ReadParams(const ros::NodeHandle& nh) {
  PlannerParams p;
  SynthesisOptions& s = p.synthesis;
  frontend::PipelineOptions& f = p.pipeline;
  ReadHand(nh, &p);
  s.fingers = Param(nh, "fingers", p.hand ? static_cast<int>(p.hand->fingers().size()) : s.fingers);
  if (s.fingers < 4 || s.fingers > SynthesisOptions::kMaxFingers) {
    Bad("~fingers must be in [4, ", SynthesisOptions::kMaxFingers, "], got ", s.fingers);
  }
  if (p.hand && s.fingers != static_cast<int>(p.hand->fingers().size())) {
    Bad("~fingers is ", s.fingers, " but the hand ", p.hand->name(), " has ",
        p.hand->fingers().size(), " fingertips (leave ~fingers unset with a hand)");
  }
  s.mu = Param(nh, "mu", s.mu);
  if (!(s.mu > 0 && s.mu <= FrictionCone::kMaxMu)) Bad("~mu must be in (0, 1000], got ", s.mu);
  s.cone_edges = Param(nh, "cone_edges", s.cone_edges);
  if (s.cone_edges < 3 || s.cone_edges > FrictionCone::kMaxConeEdges) {
    Bad("~cone_edges must be in [3, 128], got ", s.cone_edges);
  }
  s.grasps = Param(nh, "grasps", 5);
  if (s.grasps < 1) Bad("~grasps must be >= 1, got ", s.grasps);
  s.quality_threshold = Param(nh, "threshold", s.quality_threshold);
  if (!(s.quality_threshold >= 0 && s.quality_threshold < 1)) {
    Bad("~threshold must be in [0, 1), got ", s.quality_threshold);
  }
  s.alpha = Param(nh, "alpha", s.alpha);
  if (!(s.alpha >= 0 && s.alpha <= 1)) Bad("~alpha must be in [0, 1], got ", s.alpha);
  s.nbpoints = Param(nh, "nbpoints", s.nbpoints);
  if (s.nbpoints < 1) Bad("~nbpoints must be >= 1, got ", s.nbpoints);
  const int seed = Param(nh, "seed", 1);
  if (seed < 0) Bad("~seed must be >= 0, got ", seed);
  s.seed = static_cast<std::uint64_t>(seed);
  s.threads = Param(nh, "threads", 0);
  if (s.threads < 0) Bad("~threads must be >= 0, got ", s.threads);
  f.threads = s.threads;
  s.time_limit_s = Param(nh, "time_limit", 2.0);
  if (!(s.time_limit_s > 0)) Bad("~time_limit must be > 0 seconds, got ", s.time_limit_s);
  s.min_contact_distance = Param(nh, "min_distance", 0.0);
  if (!(s.min_contact_distance >= 0)) Bad("~min_distance must be >= 0, got ", s.min_contact_distance);
  const std::string test = Param<std::string>(nh, "test", "basis");
  if (!ParseClosureTestKind(test, &s.test)) {
    Bad("~test must be one of ", ClosureTestNames(), ", got '", test, "'");
  }
  s.deepest_completion = Param(nh, "deepest", false);
  const std::string normals = Param<std::string>(nh, "normals", "auto");
  if (normals == "auto") {
    f.normals = frontend::NormalSource::kAuto;
  } else if (normals == "file") {
    f.normals = frontend::NormalSource::kFile;
  } else if (normals == "estimate") {
    f.normals = frontend::NormalSource::kEstimate;
  } else {
    Bad("~normals must be auto, file or estimate, got '", normals, "'");
  }
  const std::string orientation = Param<std::string>(nh, "orientation", "auto");
  if (orientation == "auto") {
    f.orientation = frontend::NormalOrientation::kAuto;
  } else if (orientation == "viewpoint") {
    f.orientation = frontend::NormalOrientation::kViewpoint;
  } else if (orientation == "outward") {
    f.orientation = frontend::NormalOrientation::kOutward;
  } else if (orientation == "keep") {
    f.orientation = frontend::NormalOrientation::kKeep;
  } else {
    Bad("~orientation must be auto, viewpoint, outward or keep, got '", orientation, "'");
  }
  f.normal_confidence = Param(nh, "normal_confidence", true);
  f.noise = Param(nh, "noise", 0.0);
  if (!(f.noise >= 0 && std::isfinite(f.noise))) Bad("~noise must be finite and >= 0, got ", f.noise);
  const double normal_error_deg = Param(nh, "normal_error", 0.0);
  if (!(normal_error_deg >= 0 && normal_error_deg * kPi / 180 < std::atan(s.mu))) {
    Bad("~normal_error must be in [0, atan(mu) = ", std::atan(s.mu) * 180 / kPi,
        ") degrees, got ", normal_error_deg);
  }
  s.normal_margin = normal_error_deg * kPi / 180;
  f.normal_neighbours = Param(nh, "normal_k", f.normal_neighbours);
  if (f.normal_neighbours < 3) Bad("~normal_k must be >= 3, got ", f.normal_neighbours);
  f.remove_plane = Param(nh, "remove_plane", false);
  const std::string cluster = Param<std::string>(nh, "cluster", "none");
  if (cluster == "none") {
    f.cluster = frontend::ClusterChoice::kNone;
  } else if (cluster == "largest") {
    f.cluster = frontend::ClusterChoice::kLargest;
  } else {
    Bad("~cluster must be none or largest, got '", cluster, "'");
  }
  f.target_points = Param(nh, "points", f.target_points);
  if (f.target_points < 0) Bad("~points must be >= 0, got ", f.target_points);
  f.flat_fraction = Param(nh, "flat_fraction", 1.0);
  if (!(f.flat_fraction > 0 && f.flat_fraction <= 1)) {
    Bad("~flat_fraction must be in (0, 1], got ", f.flat_fraction);
  }
  const std::string complete = Param<std::string>(nh, "complete", "default");
  if (complete == "default") {
    f.complete = frontend::Completion::kDefault;
  } else if (complete == "none") {
    f.complete = frontend::Completion::kNone;
  } else if (complete == "symmetry") {
    f.complete = frontend::Completion::kSymmetry;
  } else if (complete == "primitive") {
    f.complete = frontend::Completion::kPrimitive;
  } else if (complete == "auto") {
    f.complete = frontend::Completion::kAuto;
  } else {
    Bad("~complete must be default, none, symmetry, primitive or auto, got '", complete, "'");
  }
  std::vector<double> up;
  // A ~up that is set but is no list of numbers (a string, say) is an error, not "no ~up".
  if (nh.hasParam("up") && !nh.getParam("up", up)) Bad("~up must be a list of 3 numbers");
  if (nh.hasParam("up")) {
    if (up.size() != 3 || !(Eigen::Vector3d(up[0], up[1], up[2]).norm() > 0) ||
        !Eigen::Vector3d(up[0], up[1], up[2]).allFinite()) {
      Bad("~up must be a non-zero list of 3 numbers, got ", up.size(), " numbers");
    }
    f.up = Eigen::Vector3d(up[0], up[1], up[2]);
  }
  f.table_clearance = Param(nh, "table_clearance", f.table_clearance);
  if (!(f.table_clearance >= 0 && std::isfinite(f.table_clearance))) {
    Bad("~table_clearance must be finite and >= 0, got ", f.table_clearance);
  }
  f.predicted_normal_error =
      Param(nh, "predicted_normal_error", f.predicted_normal_error * 180 / kPi) * kPi / 180;
  if (!(f.predicted_normal_error >= 0 && std::isfinite(f.predicted_normal_error))) {
    Bad("~predicted_normal_error must be finite and >= 0 degrees, got ",
        f.predicted_normal_error * 180 / kPi);
  }
  s.max_predicted = Param(nh, "max_predicted", s.max_predicted);
  if (s.max_predicted > s.fingers) {
    Bad("~max_predicted must be at most ~fingers (", s.fingers, "), or -1 for any, got ",
        s.max_predicted);
  }
  p.fixed_frame = Param<std::string>(nh, "fixed_frame", "");
  p.views = Param(nh, "views", 1);
  if (p.views < 1) Bad("~views must be >= 1, got ", p.views);
  if (p.views > 1 && p.fixed_frame.empty()) {
    Bad("~views ", p.views, " needs ~fixed_frame: views are merged in a fixed frame");
  }
  // Merged views see the object from around it: the default completes nothing there, not even
  // the first view while the others are still to come.
  if (p.views > 1 && f.complete == frontend::Completion::kDefault) {
    f.complete = frontend::Completion::kNone;
  }
  if (p.views > 1 && f.complete != frontend::Completion::kNone) {
    Bad("~complete works on one view; ~views is ", p.views, " (set one of them to none / 1)");
  }
  p.tf_timeout = Param(nh, "tf_timeout", p.tf_timeout);
  if (!(p.tf_timeout >= 0 && std::isfinite(p.tf_timeout))) {
    Bad("~tf_timeout must be finite and >= 0 seconds, got ", p.tf_timeout);
  }
  p.compute_epsilon = Param(nh, "compute_epsilon", true);
  p.marker_scale = Param(nh, "marker_scale", 0.0);
  if (!(p.marker_scale >= 0)) Bad("~marker_scale must be >= 0, got ", p.marker_scale);
  if (p.compute_epsilon && s.fingers * s.cone_edges > kMaxHullWrenches) {
    Bad("~compute_epsilon needs fingers x cone_edges <= ", kMaxHullWrenches, ", got ",
        s.fingers * s.cone_edges);
  }
  return p;
}

fcgrasp::ForceClosureGraspArray BadInput(const std_msgs::Header& header, const std::string& message,
                                         ros::WallTime arrival) {
  fcgrasp::ForceClosureGraspArray out;
  out.header = header;
  out.status = fcgrasp::ForceClosureGraspArray::BAD_INPUT;
  out.message = message;
  out.planning_time = (ros::WallTime::now() - arrival).toSec();
  return out;
}

fcgrasp::ForceClosureGraspArray PlanForCloud(const sensor_msgs::PointCloud2& cloud, const PlannerParams& params,
                                 ros::WallTime arrival) {
  frontend::Surface surface;
  const ros::WallTime start = ros::WallTime::now();
  try {
    surface = SurfaceFromCloud(cloud);
  } catch (const std::exception& e) {
    return BadInput(cloud.header, e.what(), arrival);
  }
  const double convert = (ros::WallTime::now() - start).toSec();
  // A cloud in a camera frame has its sensor at the origin (DESIGN.md's rule for PCL's
  // default viewpoint then decides single view or complete object).
  surface.viewpoint = Eigen::Vector3d::Zero();
  surface.viewpoint_is_default = true;
  std::vector<frontend::Surface> views;
  views.push_back(std::move(surface));  // a 300k cloud's points are 7 MB: moved, not copied
  fcgrasp::ForceClosureGraspArray out = PlanForViews(views, cloud.header, params, arrival);
  out.stage_names.insert(out.stage_names.begin(), "convert");
  out.stage_times.insert(out.stage_times.begin(), convert);
  return out;
}

fcgrasp::ForceClosureGraspArray PlanForViews(const std::vector<frontend::Surface>& views,
                                             const std_msgs::Header& header,
                                             const PlannerParams& params, ros::WallTime arrival) {
  fcgrasp::ForceClosureGraspArray out;
  out.header = header;
  out.views = static_cast<std::uint32_t>(views.size());
  auto finish = [&](std::uint8_t status, const std::string& message) {
    out.status = status;
    out.message = message;
    out.planning_time = (ros::WallTime::now() - arrival).toSec();
    return out;
  };
  // ~time_limit bounds the answer from the cloud's arrival: conversion and front end count too.
  SynthesisOptions synthesis = params.synthesis;
  synthesis.answer_started =
      std::chrono::steady_clock::now() -
      std::chrono::duration_cast<std::chrono::steady_clock::duration>(
          std::chrono::duration<double>(std::max(0.0, (ros::WallTime::now() - arrival).toSec())));
  std::optional<ObjectModel> model;
  try {
    const frontend::PreparedObject prepared = frontend::PrepareViews(views, params.pipeline);
    for (const frontend::PipelineReport::StageTime& t : prepared.report.stages) {
      out.stage_names.push_back(t.name);
      out.stage_times.push_back(t.ms / 1e3);
    }
    out.completion = prepared.report.completion;
    if (prepared.points.cols() < params.synthesis.fingers) {
      return finish(fcgrasp::ForceClosureGraspArray::BAD_INPUT,
                    std::to_string(prepared.points.cols()) + " valid points for " +
                        std::to_string(params.synthesis.fingers) +
                        " fingers: a grasp needs at least one point per finger");
    }
    ObjectModelOptions mo;
    mo.torque_reference = prepared.torque_reference;
    mo.torque_scale = prepared.torque_scale;
    mo.observed = prepared.observed;
    model.emplace(prepared.points, prepared.normals, mo, prepared.uncertainty);
    out.points = static_cast<std::uint32_t>(prepared.points.cols());
    out.predicted_points = static_cast<std::uint32_t>(model->predicted_points());
    out.mu = params.synthesis.mu;
    out.cone_edges = static_cast<std::uint32_t>(params.synthesis.cone_edges);
    out.torque_reference = Point(model->torque_reference());
    out.torque_scale = model->torque_scale();
    const ros::WallTime planning = ros::WallTime::now();
    std::optional<hand::HandGrasps> hand_search;
    if (params.hand) {
      hand::PlacementOptions placement;
      placement.collision.table = prepared.report.table;
      placement.collision.clearance = params.hand_clearance;
      hand_search = hand::PlanHandGrasps(*model, synthesis, *params.hand, placement,
                                         &prepared.object_points);
    }
    const SynthesisResult r = hand_search ? hand_search->result : PlanGrasps(*model, synthesis);
    const ros::WallTime planned = ros::WallTime::now();
    out.stage_names.push_back("plan");
    out.stage_times.push_back((planned - planning).toSec());
    out.excluded_orientation = static_cast<std::uint32_t>(r.stats.excluded_orientation);
    out.excluded_normal_error = static_cast<std::uint32_t>(r.stats.excluded_normal_error);
    const ExactClosureChecker checker;
    for (const Grasp& g : r.grasps) {
      fcgrasp::ForceClosureGrasp msg;
      for (size_t c = 0; c < g.contacts.size(); ++c) {
        fcgrasp::GraspContact contact;
        const int i = g.contacts[c];
        contact.index = i;
        contact.source_index = prepared.source_index[i];
        contact.position = Point(model->points().col(i));
        contact.normal = Vector(model->normals().col(i));
        contact.observed = g.observed[c];
        for (Eigen::Index e = 0; e < g.edges[c].cols(); ++e) {
          contact.force_edges.push_back(Vector(g.edges[c].col(e)));
        }
        msg.contacts.push_back(contact);
      }
      msg.basis_quality = g.basis_quality;
      msg.epsilon = params.compute_epsilon ? checker.Check(GraspWrenches(*model, g)).epsilon
                                           : std::numeric_limits<double>::quiet_NaN();
      msg.test = ToString(g.test);
      msg.normal_tolerance_deg = g.normal_tolerance * 180 / kPi;
      msg.min_mu = g.min_mu;
      if (hand_search) {
        FillHand(*params.hand, *model, g, hand_search->placements[out.grasps.size()],
                 prepared.object_points, header, &msg);
      }
      out.grasps.push_back(msg);
    }
    out.stage_names.push_back("epsilon");
    out.stage_times.push_back((ros::WallTime::now() - planned).toSec());
    if (r.stop_reason == StopReason::kOneSidedForces) {
      std::string why = Describe(r.stop_reason, params.synthesis);
      if (!r.one_sided.coulomb_one_sided) {
        why += " (linearised cones; the true Coulomb cones reach past the plane: more cone_edges "
               "may find a grasp)";
      }
      if (prepared.report.single_view) {
        frontend::OptionNames names;
        names.remove_plane = "~remove_plane";
        names.up = "~up";
        names.complete = "~complete";
        names.merge = "merge views from around the object (~fixed_frame, ~views)";
        why += ". " + frontend::SingleViewAdvice(prepared.report, names);
      }
      return finish(fcgrasp::ForceClosureGraspArray::NO_GRASP_EXISTS, why);
    }
    std::string excluded;
    if (out.excluded_orientation + out.excluded_normal_error > 0) {
      excluded = "; " + std::to_string(out.excluded_orientation + out.excluded_normal_error) +
                 " of " + std::to_string(out.points) + " points excluded (" +
                 std::to_string(out.excluded_orientation) + " may point inward, " +
                 std::to_string(out.excluded_normal_error) +
                 " with an error bound beyond the friction angle)";
    }
    // A single view's completion, chosen or not, and why (the message has no field for it).
    const frontend::PipelineReport& pr = prepared.report;
    if (pr.single_view && !pr.completion_reason.empty()) {
      excluded += "; single view: " + pr.completion_reason;
    }
    if (r.grasps.empty() && r.stop_reason == StopReason::kNoClosingSet) {
      return finish(fcgrasp::ForceClosureGraspArray::NO_GRASP_EXISTS,
                    Describe(r.stop_reason, params.synthesis) + excluded);
    }
    // With a hand, fewer grasps than asked for are the hand's doing: its search says why.
    const std::string hand_said =
        hand_search ? "; " + hand::DescribeHandGrasps(*hand_search, params.synthesis.grasps,
                                                      params.synthesis.time_limit_s)
                    : "";
    if (r.grasps.empty()) {
      return finish(fcgrasp::ForceClosureGraspArray::NO_GRASP,
                    hand_search ? "no grasp the hand reaches" + hand_said + excluded
                                : "no force-closure grasp found: " +
                                      Describe(r.stop_reason, params.synthesis) + excluded);
    }
    std::string completed;
    if (out.predicted_points > 0) {
      long predicted = 0;
      for (const Grasp& g : r.grasps) {
        for (bool seen : g.observed) predicted += seen ? 0 : 1;
      }
      completed = "; force closure on the shape completed by " + out.completion + ", " +
                  std::to_string(predicted) + " contacts on predicted points";
    }
    return finish(fcgrasp::ForceClosureGraspArray::OK,
                  "found " + std::to_string(r.grasps.size()) + " of " +
                      std::to_string(params.synthesis.grasps) + " grasps" + hand_said + excluded +
                      completed);
  } catch (const frontend::UngraspableObject& e) {
    // A valid view that no completion explains, or a flat object: like "no grasp exists".
    out.grasps.clear();
    return finish(fcgrasp::ForceClosureGraspArray::NO_GRASP, e.what());
  } catch (const std::exception& e) {
    out.grasps.clear();
    return finish(fcgrasp::ForceClosureGraspArray::BAD_INPUT, e.what());
  }
}

namespace {

// The joints of `state` per finger of `hand`, or nothing when a finger's joint is missing.
std::optional<std::vector<Eigen::VectorXd>> FingerJoints(const hand::HandModel& hand,
                                                         const sensor_msgs::JointState& state) {
  std::vector<Eigen::VectorXd> q;
  for (const hand::Finger& f : hand.fingers()) {
    q.emplace_back(static_cast<Eigen::Index>(f.joints.size()));
    for (size_t j = 0; j < f.joints.size(); ++j) {
      const auto at = std::find(state.name.begin(), state.name.end(), f.joints[j]);
      const size_t k = static_cast<size_t>(at - state.name.begin());
      if (at == state.name.end() || k >= state.position.size()) return std::nullopt;
      q.back()(static_cast<Eigen::Index>(j)) = state.position[k];
    }
  }
  return q;
}

// The hand of grasp `g` as RViz markers: a box per collision box, a sphere per tip.
void AddHandMarkers(const hand::HandModel& hand, const fcgrasp::ForceClosureGrasp& grasp,
                    const std_msgs::Header& header, size_t g, std_msgs::ColorRGBA colour,
                    int* id, visualization_msgs::MarkerArray* out) {
  const std::optional<std::vector<Eigen::VectorXd>> q = FingerJoints(hand, grasp.hand_state);
  if (!grasp.has_hand || !q) return;
  Eigen::Isometry3d palm;
  tf2::fromMsg(grasp.palm_pose, palm);
  colour.a = 0.5f;
  auto marker = [&](int type) {
    visualization_msgs::Marker m;
    m.header = header;
    m.ns = "hand_" + std::to_string(g + 1);
    m.id = (*id)++;
    m.type = type;
    m.action = visualization_msgs::Marker::ADD;
    m.color = colour;
    return m;
  };
  for (const hand::LinkBox& box : hand.Boxes(*q)) {
    visualization_msgs::Marker m = marker(visualization_msgs::Marker::CUBE);
    m.pose = tf2::toMsg(Eigen::Isometry3d(palm * box.pose));
    m.scale.x = box.size.x();
    m.scale.y = box.size.y();
    m.scale.z = box.size.z();
    out->markers.push_back(m);
  }
  for (size_t f = 0; f < hand.fingers().size(); ++f) {
    visualization_msgs::Marker m = marker(visualization_msgs::Marker::SPHERE);
    m.pose.position = Point(palm * hand.TipCentre(static_cast<int>(f), (*q)[f]));
    m.pose.orientation.w = 1.0;
    m.scale.x = m.scale.y = m.scale.z = 2 * hand.fingers()[f].tip_radius;
    out->markers.push_back(m);
  }
}

}  // namespace

visualization_msgs::MarkerArray GraspMarkers(const fcgrasp::ForceClosureGraspArray& grasps, double scale,
                                             const hand::HandModel* hand) {
  visualization_msgs::MarkerArray out;
  visualization_msgs::Marker clear;
  clear.header = grasps.header;
  clear.action = visualization_msgs::Marker::DELETEALL;
  out.markers.push_back(clear);
  static const float kPalette[][3] = {{0.9f, 0.1f, 0.2f}, {0.2f, 0.7f, 0.2f}, {0.1f, 0.4f, 0.9f},
                                      {1.0f, 0.6f, 0.1f}, {0.6f, 0.2f, 0.8f}, {0.1f, 0.8f, 0.8f}};
  const double length = scale > 0 ? scale : 0.05 * std::max(grasps.torque_scale, 1e-9) * 2;
  int id = 0;
  for (size_t g = 0; g < grasps.grasps.size(); ++g) {
    const float* rgb = kPalette[g % 6];
    std_msgs::ColorRGBA colour;
    colour.r = rgb[0];
    colour.g = rgb[1];
    colour.b = rgb[2];
    colour.a = 1.0f;
    visualization_msgs::Marker contacts, edges, text;
    for (visualization_msgs::Marker* m : {&contacts, &edges, &text}) {
      m->header = grasps.header;
      m->ns = "grasp_" + std::to_string(g + 1);
      m->id = id++;
      m->action = visualization_msgs::Marker::ADD;
      m->pose.orientation.w = 1.0;
      m->color = colour;
    }
    contacts.type = visualization_msgs::Marker::SPHERE_LIST;
    contacts.scale.x = contacts.scale.y = contacts.scale.z = 0.3 * length;
    edges.type = visualization_msgs::Marker::LINE_LIST;
    edges.scale.x = 0.03 * length;
    text.type = visualization_msgs::Marker::TEXT_VIEW_FACING;
    text.scale.z = 0.4 * length;
    for (const fcgrasp::GraspContact& c : grasps.grasps[g].contacts) {
      contacts.points.push_back(c.position);
      for (const geometry_msgs::Vector3& f : c.force_edges) {
        const double n = std::sqrt(f.x * f.x + f.y * f.y + f.z * f.z);
        if (!(n > 0)) continue;
        geometry_msgs::Point tip = c.position;
        // The cone on the finger's side: forces point into the object.
        tip.x -= length * f.x / n;
        tip.y -= length * f.y / n;
        tip.z -= length * f.z / n;
        edges.points.push_back(c.position);
        edges.points.push_back(tip);
      }
    }
    if (!grasps.grasps[g].contacts.empty()) {
      text.pose.position = grasps.grasps[g].contacts.front().position;
      text.pose.position.z += length;
    }
    std::ostringstream label;
    label << "grasp " << g + 1 << ": Q " << grasps.grasps[g].basis_quality;
    if (std::isfinite(grasps.grasps[g].epsilon)) label << ", eps " << grasps.grasps[g].epsilon;
    text.text = label.str();
    out.markers.push_back(contacts);
    out.markers.push_back(edges);
    out.markers.push_back(text);
    if (hand) AddHandMarkers(*hand, grasps.grasps[g], grasps.header, g, colour, &id, &out);
  }
  return out;
}

}  // namespace fcgrasp::ros1
