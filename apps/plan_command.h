#pragma once

#include <iosfwd>
#include <string>
#include <vector>

#include "apps/hand_placer.h"
#include "fcgrasp/frontend/cloud_pipeline.h"
#include "fcgrasp/object_model.h"
#include "fcgrasp/synthesis.h"

namespace fcgrasp::apps {

/// Everything the JSON of a plan (DESIGN.md, "Output of a plan") reports.
struct PlanReport {
  std::string input;  ///< file path or built-in object name
  const ObjectModel* object = nullptr;
  SynthesisOptions options;
  const SynthesisResult* result = nullptr;
  double load_ms = 0.0;         ///< reading or building the object
  double normals_ms = 0.0;      ///< normal estimation (0 when the input has normals)
  std::vector<double> epsilon;  ///< per grasp, from the exact checker (--verify); else empty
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

/// `fcgrasp plan ARGS...`: human summary on `out`, errors on `err`. Returns the exit code:
/// 0 grasps found, 1 none found within the limits, 2 bad input or usage, 3 when --verify finds a
/// planned grasp that the exact checker rejects (a bug, never expected).
int RunPlan(const std::vector<std::string>& args, std::ostream& out, std::ostream& err);

/// The usage text of `fcgrasp plan`.
std::string PlanUsage();

}  // namespace fcgrasp::apps
