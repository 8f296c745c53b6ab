#include "apps/plan_command.h"

#include <algorithm>
#include <chrono>
#include <cmath>
#include <iomanip>
#include <iostream>
#include <memory>
#include <optional>
#include <sstream>
#include <stdexcept>
#include <string>
#include <utility>
#include <vector>

#include "apps/pipeline.h"
#include "apps/progress.h"
#include "cli/arguments.h"
#include "cli/output_file.h"
#include "fcgrasp/builtin_objects.h"
#include "fcgrasp/exact_checker.h"
#include "fcgrasp/friction_cone.h"
#include "fcgrasp/grasp_robustness.h"
#include "fcgrasp/frontend/export.h"
#include "fcgrasp/frontend/surface.h"

namespace fcgrasp::apps {
namespace {

using cli::UsageError;
using cli::FixedText;
using Clock = std::chrono::steady_clock;

constexpr double kPi = 3.14159265358979323846;

// The exit codes (plan_command.h).
constexpr int kFound = 0, kNone = 1, kBadInput = 2, kInternalError = 3;

double MsSince(Clock::time_point t0) {
  return std::chrono::duration<double, std::milli>(Clock::now() - t0).count();
}

// A step's outcome: go on, or stop with this exit code (its message already written).
using Stop = std::optional<int>;

// --hand: the URDF read, and the options checked again with its fingers. A file that is no
// hand fails before any planning.
Stop LoadHand(PlanArguments& a, std::unique_ptr<HandPlacer>* hand, std::ostream& err) {
  if (a.hand_path.empty()) {
    if (a.hand_tips.empty() && !a.hand_clearance) return std::nullopt;
    err << "fcgrasp plan: " << (a.hand_tips.empty() ? "--hand-clearance" : "--hand-tips")
        << " needs --hand (see fcgrasp plan --help)\n";
    return kBadInput;
  }
  try {
    *hand = Pipeline().load_hand(a.hand_path, a.hand_tips);
  } catch (const std::exception& e) {
    err << "fcgrasp plan: --hand " << a.hand_path << ": " << e.what() << "\n";
    return kBadInput;
  }
  const HandPlacer& h = **hand;
  if (a.fingers_given && a.options.fingers != h.fingers()) {
    err << "fcgrasp plan: --fingers " << a.options.fingers << " but the hand " << h.name()
        << " (" << a.hand_path << ") has " << h.fingers() << " fingertips\n";
    return kBadInput;
  }
  a.options.fingers = h.fingers();
  try {
    ValidateFingerOptions(a.options, a.verify);
  } catch (const std::exception& e) {
    err << "fcgrasp plan: --hand " << a.hand_path << " (" << h.fingers()
        << " fingertips): " << e.what() << "\n";
    return kBadInput;
  }
  return std::nullopt;
}

// --normal-error: every cone narrowed by the extra margin too, so that any force of the
// narrowed cone around a normal that is off by at most DEG lies in the true cone of half-angle
// atan(mu).
Stop NarrowCones(PlanArguments& a, std::ostream& err) {
  if (!(a.normal_error_deg > 0)) return std::nullopt;
  const double half_angle = std::atan(a.options.mu) - a.normal_error_deg * kPi / 180;
  if (!(a.options.mu > 0) || half_angle <= 0) {
    err << "fcgrasp plan: --normal-error " << a.normal_error_deg
        << " degrees leaves no friction cone: mu " << a.options.mu << " has a half-angle of "
        << FixedText(std::atan(std::max(a.options.mu, 0.0)) * 180 / kPi, 2) << " degrees\n";
    return kBadInput;
  }
  a.options.normal_margin = a.normal_error_deg * kPi / 180;
  return std::nullopt;
}

// What the summary and the JSON call the input.
std::string InputName(const PlanArguments& a) {
  if (a.files.empty()) return a.object_name.empty() ? "sphere" : a.object_name;
  if (a.files.size() == 1) return a.files[0];
  return a.files[0] + " + " + std::to_string(a.files.size() - 1) + " more views";
}

// The object to plan on, and what the front end made of the files.
struct Input {
  std::optional<ObjectModel> object;
  frontend::PreparedObject prepared;
};

// The files read and prepared by the front end (the cloud pipeline) into the planner's model.
Stop PrepareFiles(PlanArguments& a, bool keep_object_points, ProgressLine& progress,
                  PlanReport* report, Input* in, std::ostream& err) {
  const auto t_load = Clock::now();
  std::vector<frontend::Surface> views;
  for (const std::string& f : a.files) {
    progress.Step("reading " + f);
    views.push_back(frontend::LoadSurface(f));
  }
  report->load_ms = MsSince(t_load);
  try {
    a.front.keep_object_points = keep_object_points;  // the hand's obstacle
    in->prepared = Pipeline().prepare_views(views, a.front);
  } catch (const std::invalid_argument& e) {
    throw std::runtime_error(report->input + ": " + e.what());
  } catch (const frontend::UngraspableObject& e) {
    // A valid view that no shape explains, or a flat object: like "no grasp exists".
    progress.Step("");
    err << "fcgrasp plan: " << report->input << ": " << e.what() << "\n";
    return kNone;
  }
  const frontend::PreparedObject& p = in->prepared;
  const frontend::PipelineReport& pr = p.report;
  if (pr.file_normals_reoriented) {
    progress.Step("");
    err << "fcgrasp plan: " << report->input << ": the file's normals disagree with the "
        << (pr.single_view ? "orientation towards the sensor" : "outward orientation") << " at "
        << pr.file_normals_disagreeing << " of " << pr.object_points << " points ("
        << FixedText(100.0 * pr.file_normals_disagreeing / std::max(1, pr.object_points), 1)
        << "%): re-oriented (--orientation keep keeps them)\n";
  }
  ObjectModelOptions mo;
  mo.observed = p.observed;
  mo.torque_reference = p.torque_reference;
  mo.torque_scale = p.torque_scale;
  try {
    in->object.emplace(p.points, p.normals, mo, p.uncertainty);
  } catch (const std::invalid_argument& e) {
    throw std::runtime_error(report->input + ": " + e.what());
  }
  report->pipeline = &p.report;
  report->source_index = p.source_index;
  report->normals_ms = pr.normals_ms;
  return std::nullopt;
}

// The built-in object or the files' model, with at least one point per finger.
Stop PrepareInput(PlanArguments& a, bool with_hand, ProgressLine& progress, PlanReport* report,
                  Input* in, std::ostream& err) {
  // --time-limit bounds what the user waits for: reading and the front end count too.
  const auto t_load = Clock::now();
  a.options.answer_started = t_load;
  try {
    if (a.files.empty()) {
      in->object.emplace(MakeBuiltinObject(report->input));
      report->load_ms = MsSince(t_load);
    } else if (Stop stop = PrepareFiles(a, with_hand, progress, report, in, err)) {
      return stop;
    }
  } catch (const std::exception& e) {
    progress.Step("");
    err << "fcgrasp plan: " << e.what() << "\n";
    return kBadInput;
  }
  if (in->object->size() < a.options.fingers) {
    progress.Step("");
    err << "fcgrasp plan: " << report->input << ": " << in->object->size() << " points left for "
        << a.options.fingers << " fingers: a grasp needs at least one point per finger\n";
    return kBadInput;
  }
  return std::nullopt;
}

// The grasps, placed by the hand when there is one. The planner's necessary check uses the
// user's cones, not the narrowed ones, so that its "no grasp exists" is about the object.
Stop Plan(const PlanArguments& a, HandPlacer* hand, const Input& in, ProgressLine& progress,
          PlanReport* report, SynthesisResult* result, std::ostream& err) {
  try {
    progress.Step("planning grasps");
    if (!hand) {
      *result = PlanGrasps(*in.object, a.options);
      return std::nullopt;
    }
    progress.Step("planning grasps and placing the hand");
    // A file's object at full resolution, or the built-in object's own points.
    const Eigen::Matrix3Xd& obstacle =
        report->pipeline ? in.prepared.object_points : in.object->points();
    HandSearch search = hand->Search(*in.object, a.options, obstacle,
                                     report->pipeline ? report->pipeline->table : std::nullopt,
                                     a.hand_clearance.value_or(kHandClearance));
    report->hand_summary = search.summary;
    *result = std::move(search.result);
    report->hands = std::move(search.hands);
    report->hand_name = hand->name();
    report->hand_path = a.hand_path;
    report->hand_tried = search.tried;
  } catch (const std::invalid_argument& e) {
    progress.Step("");
    err << "fcgrasp plan: " << e.what() << "\n";
    return kBadInput;
  }
  return std::nullopt;
}

// --verify and --rank epsilon: every grasp's exact verdict and epsilon.
void CheckExactly(const ObjectModel& object, const SynthesisResult& result, PlanReport* r) {
  const ExactClosureChecker checker;
  for (const Grasp& g : result.grasps) {
    r->exact.push_back(checker.Check(GraspWrenches(object, g)));
    r->epsilon.push_back(r->exact.back().epsilon);
  }
}

// --rank: largest first; ties keep the order found.
void Rank(const std::string& rank, SynthesisResult* result, PlanReport* r) {
  std::vector<size_t> order(result->grasps.size());
  for (size_t g = 0; g < order.size(); ++g) order[g] = g;
  std::stable_sort(order.begin(), order.end(), [&](size_t a, size_t b) {
    return rank == "epsilon" ? r->exact[a].epsilon > r->exact[b].epsilon
                             : result->grasps[a].normal_tolerance >
                                   result->grasps[b].normal_tolerance;
  });
  std::vector<Grasp> grasps;
  std::vector<ExactCheckResult> checks;
  std::vector<double> epsilon;
  std::vector<PlacedHand> hands;
  for (size_t g : order) {
    grasps.push_back(std::move(result->grasps[g]));
    if (!r->hands.empty()) hands.push_back(std::move(r->hands[g]));
    if (!r->exact.empty()) {
      checks.push_back(r->exact[g]);
      epsilon.push_back(r->epsilon[g]);
    }
  }
  result->grasps = std::move(grasps);
  r->hands = std::move(hands);
  r->exact = std::move(checks);
  r->epsilon = std::move(epsilon);
}

// --verify: each robustness figure is a threshold of the exact checker, 0.01 deg either side
// (closing only by the rounding of the wrenches' doubles, epsilon < 1e-15, counts as not).
void ConfirmFigures(const ObjectModel& object, const SynthesisResult& result, int cone_edges,
                    PlanReport* r) {
  const ExactClosureChecker checker;
  auto closes = [&](const Grasp& g, double mu) {
    const ExactCheckResult e =
        checker.Check(UniformConeWrenches(object, g.contacts, mu, cone_edges));
    return e.force_closure && e.epsilon >= 1e-15;
  };
  constexpr double kStep = 0.01 * kPi / 180;
  for (const Grasp& g : result.grasps) {
    const double half = std::atan(g.min_mu);
    bool ok = closes(g, std::tan(half + kStep));
    if (half > kStep) ok = ok && !closes(g, std::tan(half - kStep));
    r->figures_confirmed.push_back(ok);
  }
}

// --export-ply, --svg and --json.
Stop WriteFiles(const PlanArguments& a, const ObjectModel& object, const SynthesisResult& result,
                const PlanReport& report, std::ostream& out, std::ostream& err) {
  try {
    std::vector<frontend::HandShapes> hands;
    for (const PlacedHand& h : report.hands) hands.push_back(h.shapes);
    if (!a.ply_path.empty()) frontend::WriteGraspPly(a.ply_path, object, result.grasps, 0, hands);
    if (!a.svg_path.empty()) {
      frontend::WriteGraspSvg(a.svg_path, object, result.grasps, report.input,
                              report.pipeline ? report.pipeline->up : Eigen::Vector3d::Zero(),
                              hands);
    }
  } catch (const std::exception& e) {
    err << "fcgrasp plan: " << e.what() << "\n";
    return kBadInput;
  }
  if (a.json_path.empty()) return std::nullopt;
  if (a.json_path == "-") {
    WritePlanJson(out, report);
  } else if (const std::string problem = cli::WriteFile(
                 a.json_path, [&report](std::ostream& f) { WritePlanJson(f, report); });
             !problem.empty()) {
    err << "fcgrasp plan: --json: " << problem << "\n";
    return kBadInput;
  }
  return std::nullopt;
}

// A grasp the exact checker does not confirm is a bug: exit 3, asking for a report.
Stop InternalErrors(const PlanReport& r, std::ostream& err) {
  for (size_t g = 0; g < r.figures_confirmed.size(); ++g) {
    if (r.figures_confirmed[g]) continue;
    err << "fcgrasp plan: internal error: grasp " << g + 1
        << "'s normal tolerance and min mu are not confirmed by the exact checker; please "
           "report it with this command\n";
    return kInternalError;
  }
  for (size_t g = 0; g < r.exact.size(); ++g) {
    if (r.exact[g].force_closure) continue;
    err << "fcgrasp plan: internal error: grasp " << g + 1
        << " is not force closure by the exact checker; please report it with this command\n";
    return kInternalError;
  }
  return std::nullopt;
}

}  // namespace

int RunPlan(const std::vector<std::string>& args, std::ostream& out, std::ostream& err) {
  std::optional<PlanArguments> parsed;
  try {
    parsed = ParsePlanArguments(args);
  } catch (const UsageError& e) {
    err << "fcgrasp plan: " << e.what() << " (see fcgrasp plan --help)\n";
    return kBadInput;
  }
  if (!parsed) {
    out << PlanUsage();
    return kFound;
  }
  PlanArguments& a = *parsed;
  std::unique_ptr<HandPlacer> hand;
  if (Stop stop = LoadHand(a, &hand, err)) return *stop;

  PlanReport report;
  report.mu = a.options.mu;
  report.normal_error_deg = a.normal_error_deg;
  report.input = InputName(a);
  if (Stop stop = NarrowCones(a, err)) return *stop;
  ProgressLine progress(err, ProgressLine::StderrIsTerminal());
  a.front.on_step = [&progress](const std::string& step) { progress.Step(step); };
  Input in;
  if (Stop stop = PrepareInput(a, hand != nullptr, progress, &report, &in, err)) return *stop;
  SynthesisResult result;
  if (Stop stop = Plan(a, hand.get(), in, progress, &report, &result, err)) return *stop;

  report.object = &*in.object;
  report.options = a.options;
  report.result = &result;
  if (a.verify || a.rank == "epsilon") {
    progress.Step("verifying with the exact checker");
    CheckExactly(*in.object, result, &report);
  }
  if (a.rank != "found") Rank(a.rank, &result, &report);
  if (a.verify) ConfirmFigures(*in.object, result, a.options.cone_edges, &report);
  progress.Step("");

  if (Stop stop = WriteFiles(a, *in.object, result, report, out, err)) return *stop;
  // With --json - the JSON owns standard output, so the summary goes to standard error.
  WritePlanSummary(a.json_path == "-" ? err : out, report, a);
  if (result.stop_reason == StopReason::kOneSidedForces) return kNone;
  if (Stop stop = InternalErrors(report, err)) return *stop;
  return result.grasps.empty() ? kNone : kFound;
}

}  // namespace fcgrasp::apps
