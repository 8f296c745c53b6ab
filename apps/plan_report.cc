#include "apps/plan_report.h"

#include <algorithm>
#include <cmath>
#include <iomanip>
#include <nlohmann/json.hpp>
#include <ostream>
#include <sstream>
#include <string>
#include <utility>
#include <vector>

#include "cli/arguments.h"
#include "cli/json.h"
#include "fcgrasp/friction_cone.h"
#include "fcgrasp/frontend/single_view_advice.h"

namespace fcgrasp::apps {
namespace {

using cli::FixedText;
using cli::NumberText;
using cli::Vector3Json;

constexpr double kPi = 3.14159265358979323846;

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
  s << "; palm at (" << FixedText(p.x(), 4) << ", " << FixedText(p.y(), 4) << ", " << FixedText(p.z(), 4)
    << "); tips within " << FixedText(1000 * error, 2) << " mm of their contacts; links "
    << FixedText(1000 * h.clearance, 1) << " mm clear";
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

// The first lines: the input, the cones and the seed, then what the front end did.
void WriteInputSummary(std::ostream& summary, const PlanReport& r, const PlanArguments& a) {
  const SynthesisOptions& options = r.options;
  summary << "fcgrasp plan: " << r.input << " (" << r.object->size() << " points), "
          << options.fingers << " fingers, mu " << r.mu;
  if (r.normal_error_deg > 0) {
    summary << " (planned with " << FixedText(NarrowedMu(options.mu, options.normal_margin), 4)
            << " for normal errors up to " << r.normal_error_deg << " deg beyond each bound)";
  }
  summary << ", " << options.cone_edges << " cone edges, seed " << options.seed << "\n";
  if (!r.pipeline) return;
  const frontend::PipelineReport& p = *r.pipeline;
  summary << "front end: " << p.input_points << " points read";
  if (p.finite_points != p.input_points) summary << ", " << p.finite_points << " finite";
  if (p.plane_inliers) summary << ", " << p.plane_inliers << " removed with the plane";
  if (p.clusters) summary << ", 1 of " << p.clusters << " clusters kept";
  if (p.outliers) summary << ", " << p.outliers << " outliers removed";
  summary << "; normals " << p.normals << "; " << p.object_points << " object points";
  if (p.region_points != p.object_points) summary << ", " << p.region_points << " in the region";
  if (p.output_points != p.region_points) summary << ", downsampled to " << p.output_points;
  summary << " (" << FixedText(r.load_ms + p.total_ms, 1) << " ms)\n";
  if (p.single_view || p.completion != "none") {
    summary << "single view: " << p.completion_reason << "\n";
  }
  if (p.completion != "none") {
    summary << "completion: " << p.completion << ", " << p.predicted_points
            << " predicted points added (" << FixedText(100.0 * p.completion_free_space, 1)
            << "% of them where the sensor saw empty space); " << r.object->predicted_points()
            << " of the " << r.object->size() << " planner points are predicted\n"
            << "  candidates: " << p.completion_candidates << "\n";
  }
  if (p.table_clearance_excluded > 0) {
    summary << "table: " << p.table_clearance_excluded << " points within "
            << NumberText(a.front.table_clearance) << " of it are not contacts\n";
  }
}

long Excluded(const PlanReport& r) {
  return r.result->stats.excluded_orientation + r.result->stats.excluded_normal_error;
}

// The points that cannot be contacts, and why.
void WriteExcludedSummary(std::ostream& summary, const PlanReport& r) {
  const SynthesisStats& s = r.result->stats;
  if (Excluded(r) == 0) return;
  summary << "contacts: " << Excluded(r) << " of " << r.object->size() << " points excluded, "
          << s.excluded_orientation << " whose normals may point inward (the surface's other "
          << "side within a few noise widths) and " << s.excluded_normal_error
          << " whose error bound" << (r.normal_error_deg > 0 ? " plus --normal-error" : "")
          << " reaches the friction angle (" << FixedText(std::atan(r.mu) * 180 / kPi, 1)
          << " deg)\n";
}

// No grasp can exist: every cone lies in one open half-space.
void WriteOneSidedSummary(std::ostream& summary, const PlanReport& r) {
  const SynthesisResult& result = *r.result;
  const long excluded = Excluded(r);
  // Rounded to the printed digits first, so that no "-0.000" appears.
  const Eigen::Vector3d d = (result.one_sided.direction * 1000).array().round() / 1000 + 0.0;
  summary << "no force-closure grasp exists: every "
          << (result.one_sided.coulomb_one_sided ? "friction cone" : "linearised friction cone")
          << " of the " << r.object->size() - excluded
          << (excluded > 0 ? " points that can be contacts" : " points")
          << " lies in one open half-space (all contact forces push along d = ("
          << FixedText(d.x(), 3) << ", " << FixedText(d.y(), 3) << ", " << FixedText(d.z(), 3)
          << ") by at least "
          << FixedText(std::asin(std::min(1.0, result.one_sided.margin)) * 180 / kPi, 1)
          << " deg), so "
          << (result.one_sided.coulomb_one_sided
                  ? "nothing can hold the object against a push along -d, even with the true "
                    "Coulomb cones.\n"
                  : "with these cones nothing can hold the object against a push along -d (the "
                    "true Coulomb cones reach past that plane: more --edges may find a grasp).\n")
          << (r.pipeline && r.pipeline->single_view
                  ? frontend::SingleViewAdvice(*r.pipeline) + "\n"
                  : "The points cover one side of the object only: add points from the other "
                    "sides (merge views, or widen the crop).\n");
}

// How many grasps were found and how hard the search worked; the hand's outcome; the share of
// contacts on a completed shape's predicted points.
void WriteSearchSummary(std::ostream& summary, const PlanReport& r) {
  const SynthesisResult& result = *r.result;
  const SynthesisStats& s = result.stats;
  summary << "found " << result.grasps.size() << " of " << r.options.grasps << " grasps in "
          << FixedText(s.elapsed_ms, 2) << " ms: " << s.iterations << " first-finger sets drawn, "
          << s.candidates_tested << " nth-finger candidates tested";
  if (result.stop_reason != StopReason::kFoundAll) {
    summary << " (" << Describe(result.stop_reason, r.options) << ")";
  }
  summary << "\n";
  if (!r.hand_path.empty() && r.hand_tried > 0) {
    summary << "hand " << r.hand_name << ": " << r.hand_summary << "\n";
  }
  if (r.object->predicted_points() > 0 && !result.grasps.empty()) {
    long predicted = 0, contacts = 0;
    for (const Grasp& g : result.grasps) {
      for (bool seen : g.observed) predicted += seen ? 0 : 1;
      contacts += static_cast<long>(g.contacts.size());
    }
    summary << "completed shape: " << predicted << " of the " << contacts
            << " contacts are on predicted points (at most "
            << (r.options.max_predicted < 0 ? std::string("any")
                                            : std::to_string(r.options.max_predicted))
            << " per grasp, marked *); each grasp is force closure on the completed shape, "
               "which is the seen points plus a guess of the unseen side\n";
  }
}

// One line per grasp, the first 20 (all of them go to the JSON), and its hand's.
void WriteGraspLines(std::ostream& summary, const PlanReport& r, const PlanArguments& a) {
  constexpr size_t kShown = 20;
  const std::vector<Grasp>& grasps = r.result->grasps;
  for (size_t g = 0; g < grasps.size(); ++g) {
    if (g == kShown) {
      summary << "  ... and " << grasps.size() - kShown << " more"
              << (a.json_path.empty() ? " (--json FILE writes them all)" : " in the JSON") << "\n";
      break;
    }
    const Grasp& grasp = grasps[g];
    summary << "  grasp " << g + 1 << ": contacts";
    for (size_t c = 0; c < grasp.contacts.size(); ++c) {
      summary << ' ' << grasp.contacts[c] << (grasp.observed[c] ? "" : "*");
    }
    summary << "  basis quality " << FixedText(grasp.basis_quality, 4) << "  tolerance "
            << FixedText(grasp.normal_tolerance * 180 / kPi, 2) << " deg  min mu "
            << FixedText(grasp.min_mu, 4) << "  test " << ToString(grasp.test);
    if (a.verify) {
      const ExactCheckResult& e = r.exact[g];
      summary << "  exact: " << (e.force_closure ? "force closure" : "NOT FORCE CLOSURE")
              << ", epsilon " << FixedText(e.epsilon, 5)
              << (r.figures_confirmed[g] ? ", tolerance confirmed" : ", TOLERANCE NOT CONFIRMED");
    }
    summary << "\n";
    if (g < r.hands.size()) summary << "    " << HandText(r.hands[g]) << "\n";
  }
}

void WriteFilesWritten(std::ostream& summary, const PlanArguments& a) {
  if (!a.json_path.empty() && a.json_path != "-") {
    summary << "JSON written to " << a.json_path << "\n";
  }
  if (!a.ply_path.empty()) summary << "PLY written to " << a.ply_path << "\n";
  if (!a.svg_path.empty()) summary << "SVG written to " << a.svg_path << "\n";
}

// No grasp was found: why, and what to try.
void WriteNoGraspAdvice(std::ostream& summary, const PlanReport& r) {
  const SynthesisResult& result = *r.result;
  const SynthesisStats& s = result.stats;
  const long excluded = Excluded(r);
  if (!r.hand_path.empty() && r.hand_tried > 0) {
    summary << "no grasp the hand reaches: " << r.hand_summary << "\n";
    return;
  }
  summary << "no force-closure grasp found: " << Describe(result.stop_reason, r.options) << "\n";
  if (result.stop_reason == StopReason::kTooFewContacts) {
    summary << "the normals of " << excluded << " of the " << r.object->size()
            << " points are too uncertain to plan on: try "
            << (s.excluded_orientation > 0 ? "the sensor's noise (--noise), " : "")
            << "another neighbourhood (--normal-k), a larger --mu, or no bounds "
               "(--normal-confidence off)\n";
  } else if (result.stop_reason == StopReason::kNoClosingSet) {
    summary << "the points that can be contacts (" << excluded << " of the " << r.object->size()
            << " excluded) are too few to close a grasp with their cones";
    if (r.pipeline && r.pipeline->single_view) {
      summary << ". " << frontend::SingleViewAdvice(*r.pipeline);
    } else {
      summary << ": try another neighbourhood (--normal-k), a larger --mu, or no bounds "
                 "(--normal-confidence off)";
    }
    summary << "\n";
  } else if (s.rejected_closing > 0) {
    summary << "in " << s.rejected_closing << " of " << s.iterations
            << " sets drawn an nth finger was found but the first " << r.options.fingers - 1
            << " fingers already closed without it: use fewer --fingers, a lower --mu, or "
               "--allow-closing-first\n";
  } else if (2 * s.rejected_quality > s.iterations) {
    summary << s.rejected_quality << " of " << s.iterations
            << " first-finger sets were below the basis quality threshold: lower --threshold\n";
  } else {
    summary << "try a larger --time-limit or --max-iterations, or a larger --mu\n";
  }
}

}  // namespace

void WritePlanSummary(std::ostream& summary, const PlanReport& r, const PlanArguments& a) {
  WriteInputSummary(summary, r, a);
  WriteExcludedSummary(summary, r);
  if (r.result->stop_reason == StopReason::kOneSidedForces) {
    WriteOneSidedSummary(summary, r);
    if (!a.json_path.empty() && a.json_path != "-") {
      summary << "JSON written to " << a.json_path << "\n";
    }
    return;
  }
  WriteSearchSummary(summary, r);
  WriteGraspLines(summary, r, a);
  WriteFilesWritten(summary, a);
  if (r.result->grasps.empty()) WriteNoGraspAdvice(summary, r);
}

}  // namespace fcgrasp::apps
