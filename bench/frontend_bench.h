#pragma once

#include <iosfwd>
#include <string>
#include <vector>

namespace fcgrasp::bench {

/// `fcgrasp bench frontend [--data DIR] [--json FILE] [--quick] [--seed S]`: the PCL front end's
/// figures over the shared data set (default ../shared/data): normal accuracy on noisy surface
/// samples of the YCB meshes, robustness of planned grasps to the true normals, and end-to-end
/// speed on the tabletop mug scan and on a 100k-vertex mesh. Returns 0, 1 when the data set is
/// missing, 2 on bad usage.
int RunBenchFrontend(const std::vector<std::string>& args, std::ostream& out, std::ostream& err);

}  // namespace fcgrasp::bench
