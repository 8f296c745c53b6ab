#pragma once

#include <iosfwd>
#include <string>
#include <vector>

namespace fcgrasp::apps {

/// `fcgrasp check FILE.json [options]`: reads grasps in the plan JSON of DESIGN.md and prints,
/// per grasp, the exact force-closure verdict, epsilon and the exact LP margin. Returns 0 when
/// every grasp is force closure, 1 when one is not, 2 on bad input or usage.
int RunCheck(const std::vector<std::string>& args, std::ostream& out, std::ostream& err);

/// The usage text of `fcgrasp check`.
std::string CheckUsage();

}  // namespace fcgrasp::apps
