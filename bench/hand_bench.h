#pragma once

#include <iosfwd>
#include <string>
#include <vector>

namespace fcgrasp::bench {

/// `fcgrasp bench hand [--data DIR] [--hand URDF] [--seconds S] [--quick] [--json FILE]`: the
/// reference hand (data/hands/allegro_left.urdf) on the 10 YCB meshes of DIR/ycb, each standing
/// at the origin as the singleview bench stands it, free-floating and then on its table (the
/// plane z = 0 an obstacle), S seconds per object and variant (default 1), one thread. Reports
/// per object the hand grasps placed, the planned grasps tried and the time to the first; pooled,
/// the objects with at least 1 and at least 5, the first grasp's mean, median and 95th
/// percentile, and the grasps per second. Every placed grasp is checked apart from the search:
/// forward kinematics of its joints puts each tip centre within 1 mm of p + r n, its joints are
/// within their limits, its contacts are exact force closure on the model, and no link collides
/// (FindCollision, at the clearance less 0.5 mm) with the mesh's own vertices, denser than the
/// model planned on. Returns 0, 2 on bad usage or a missing data set or hand.
int RunBenchHand(const std::vector<std::string>& args, std::ostream& out, std::ostream& err);

}  // namespace fcgrasp::bench
