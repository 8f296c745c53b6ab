#pragma once

// What `fcgrasp plan` reports: the JSON document (DESIGN.md, "Output of a plan") and the
// summary a terminal shows.

#include <iosfwd>
#include <string>
#include <vector>

#include "apps/hand_placer.h"
#include "apps/plan_arguments.h"
#include "fcgrasp/exact_checker.h"
#include "fcgrasp/frontend/cloud_pipeline.h"
#include "fcgrasp/object_model.h"
#include "fcgrasp/synthesis.h"

namespace fcgrasp::apps {

/// Everything the JSON and the summary of a plan report.
struct PlanReport {
  std::string input;  ///< file path or built-in object name
  const ObjectModel* object = nullptr;
  SynthesisOptions options;
  const SynthesisResult* result = nullptr;
  double load_ms = 0.0;         ///< reading or building the object
  double normals_ms = 0.0;      ///< normal estimation (0 when the input has normals)
  std::vector<double> epsilon;  ///< per grasp, from the exact checker (--verify); else empty
  /// The exact checker's verdict per grasp (--verify or --rank epsilon); else empty.
  std::vector<ExactCheckResult> exact;
  /// --verify: per grasp, whether the exact checker confirms its normal tolerance and min mu.
  std::vector<int> figures_confirmed;
  /// The front end's report for file input; null for built-in objects.
  const frontend::PipelineReport* pipeline = nullptr;
  /// Index in the input file of each planner point (empty for built-in objects).
  std::vector<int> source_index;
  /// The user's mu; options.mu is smaller when --normal-error shrank the planning cone.
  double mu = 0.5;
  /// --normal-error in degrees (0: none).
  double normal_error_deg = 0.0;
  /// --hand: its URDF, robot name, how many planned grasps it was tried on and what became of
  /// them (DescribeHandSearch), and its placement on each grasp (one per grasp); empty without.
  std::string hand_path, hand_name, hand_summary;
  int hand_tried = 0;
  std::vector<PlacedHand> hands;
};

/// Writes the plan to `out` as the stable JSON document of DESIGN.md. `epsilon` is null for
/// grasps that were not verified by the exact checker.
void WritePlanJson(std::ostream& out, const PlanReport& report);

/// The human summary: the input and the front end's steps, the points excluded as contacts,
/// the grasps (the first 20), the files written, and when there is none, why and what to try.
void WritePlanSummary(std::ostream& out, const PlanReport& report, const PlanArguments& args);

}  // namespace fcgrasp::apps
