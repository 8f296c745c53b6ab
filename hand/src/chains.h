#pragma once
// The KDL chains behind a HandModel, shared by its files.
#include <kdl/chain.hpp>

#include <vector>

#include "fcgrasp/hand/hand_model.h"

namespace fcgrasp::hand {

// One KDL chain per finger, root link to the tip sphere's centre, and the collision boxes of its
// links: boxes[f][s] are those of the link at the end of segment s, in that link's frame.
struct HandModel::Chains {
  std::vector<KDL::Chain> chain;
  std::vector<std::vector<std::vector<LinkBox>>> boxes;
  std::vector<LinkBox> root_boxes;
};

}  // namespace fcgrasp::hand
