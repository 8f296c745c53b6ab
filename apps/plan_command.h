#pragma once

#include <iosfwd>
#include <string>
#include <vector>

#include "apps/plan_arguments.h"
#include "apps/plan_report.h"

namespace fcgrasp::apps {

/// `fcgrasp plan ARGS...`: human summary on `out`, errors on `err`. Returns the exit code:
/// 0 grasps found, 1 none found within the limits, 2 bad input or usage, 3 when --verify finds a
/// planned grasp that the exact checker rejects (a bug, never expected). The steps: read the
/// arguments (plan_arguments.h), load the hand, prepare the object (the front end), plan, check
/// with the exact checker and rank, then report (plan_report.h).
int RunPlan(const std::vector<std::string>& args, std::ostream& out, std::ostream& err);

}  // namespace fcgrasp::apps
