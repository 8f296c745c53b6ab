#pragma once

// `fcgrasp plan`'s command line: every option declared once (plan_arguments.cc), for the
// parser, --help and the checks that name the flag.

#include <optional>
#include <string>
#include <vector>

#include "fcgrasp/frontend/cloud_pipeline.h"
#include "fcgrasp/synthesis.h"

namespace fcgrasp::apps {

/// What the command line asks for.
struct PlanArguments {
  std::vector<std::string> files;  ///< FILE...: views of one object
  std::string object_name;         ///< --object
  std::string json_path, ply_path, svg_path;
  std::string hand_path;  ///< --hand
  std::vector<std::string> hand_tips;
  std::optional<double> hand_clearance;
  bool verify = false;
  bool fingers_given = false;  ///< --fingers was on the command line (a hand has its own)
  std::string rank = "found";  ///< found, epsilon or tolerance
  double normal_error_deg = 0.0;
  SynthesisOptions options;
  frontend::PipelineOptions front;
};

/// `args` read and checked: each option's range, then how they combine (files or --object,
/// the exact checker's size, outputs that can be written). Null when --help was given. Throws
/// cli::UsageError naming the flag and its value.
std::optional<PlanArguments> ParsePlanArguments(const std::vector<std::string>& args);

/// The checks that depend on the number of fingers, which a hand sets after parsing: --fingers'
/// range, --max-predicted, --verify's hull. Throws cli::UsageError.
void ValidateFingerOptions(const SynthesisOptions& options, bool verify);

/// The usage text of `fcgrasp plan`.
std::string PlanUsage();

}  // namespace fcgrasp::apps
