#pragma once

#include <iosfwd>
#include <string>
#include <vector>

namespace fcgrasp::bench {

/// `fcgrasp bench singleview [--data DIR] [--json FILE] [--quick] [--seed S] [--grasps K]
/// [--max-predicted K]`: single depth views of the YCB meshes (a 640 x 480 pinhole camera around
/// each object standing on a table, 1 mm depth noise, ray cast with CGAL's AABB tree), planned
/// as a user would (--remove-plane --cluster largest, completed by default), every grasp judged on the
/// TRUE mesh (contacts moved to the nearest surface point, true normals, the exact checker);
/// then the tabletop mug scan and milk.pcd from file to grasps, and a view that no completion
/// explains. Returns 0, 2 on bad usage or a missing data set.
int RunBenchSingleView(const std::vector<std::string>& args, std::ostream& out, std::ostream& err);

}  // namespace fcgrasp::bench
