// The tool's hand (hand_placer.h) over fcgrasp::hand, in the plugin; a build without the hand
// library (FCGRASP_BUILD_HAND=OFF, as ./dev.sh demo configures) says so.
#include "apps/hand_placer.h"

#include <algorithm>
#include <limits>
#include <stdexcept>

#ifdef FCGRASP_WITH_HAND
#include "fcgrasp/hand/hand_collision.h"
#include "fcgrasp/hand/hand_grasps.h"
#include "fcgrasp/hand/hand_model.h"
#include "fcgrasp/hand/hand_placement.h"
#include "fcgrasp/hand/placement_figures.h"
#endif

namespace fcgrasp::apps {

#ifdef FCGRASP_WITH_HAND
namespace {

class LibraryHand final : public HandPlacer {
 public:
  explicit LibraryHand(hand::HandModel model) : model_(std::move(model)) {}

  const std::string& name() const override { return model_.name(); }
  int fingers() const override { return static_cast<int>(model_.fingers().size()); }

  HandSearch Search(const ObjectModel& object, const SynthesisOptions& options,
                    const Eigen::Matrix3Xd& obstacle,
                    const std::optional<Eigen::Vector4d>& table,
                    double clearance) const override {
    hand::PlacementOptions placement;
    placement.collision.table = table;
    placement.collision.clearance = clearance;
    hand::HandGrasps found = hand::PlanHandGrasps(object, options, model_, placement, &obstacle);
    HandSearch out;
    out.summary = hand::DescribeHandGrasps(found, options.grasps, options.time_limit_s);
    out.tried = found.tried;
    for (size_t g = 0; g < found.placements.size(); ++g) {
      out.hands.push_back(Describe(object, found.result.grasps[g], found.placements[g], obstacle));
    }
    out.result = std::move(found.result);
    return out;
  }

 private:
  PlacedHand Describe(const ObjectModel& object, const Grasp& grasp,
                      const hand::HandPlacement& placed, const Eigen::Matrix3Xd& obstacle) const {
    PlacedHand out;
    out.palm = placed.palm;
    const std::vector<hand::FingerContact> touch =
        hand::FingerContacts(model_, placed, object, grasp);
    for (size_t f = 0; f < model_.fingers().size(); ++f) {
      const hand::Finger& finger = model_.fingers()[f];
      out.fingers.push_back({finger.tip_link, touch[f].contact, touch[f].tip_error});
      for (size_t j = 0; j < finger.joints.size(); ++j) {
        const Eigen::Index k = static_cast<Eigen::Index>(j);
        out.joints.emplace_back(finger.joints[j], placed.joints[f](k));
        out.pre_grasp_joints.emplace_back(finger.joints[j], placed.pre_grasp.at(f)(k));
      }
    }
    for (const hand::LinkBox& box : model_.Boxes(placed.joints)) {
      out.shapes.boxes.push_back({placed.palm * box.pose, box.size});
    }
    for (size_t f = 0; f < model_.fingers().size(); ++f) {
      out.shapes.tips.push_back({placed.palm * model_.TipCentre(static_cast<int>(f), placed.joints[f]),
                                 model_.fingers()[f].tip_radius});
    }
    out.limit_margin = hand::JointLimitMargin(model_, placed);
    out.clearance = hand::SmallestClearance(model_, placed, obstacle);
    return out;
  }

  hand::HandModel model_;
};

}  // namespace

std::unique_ptr<HandPlacer> LoadHandPlacer(const std::string& path,
                                           const std::vector<std::string>& tips) {
  hand::HandOptions options;
  options.tips = tips;
  return std::make_unique<LibraryHand>(hand::HandModel::FromUrdfFile(path, options));
}
#else
std::unique_ptr<HandPlacer> LoadHandPlacer(const std::string&, const std::vector<std::string>&) {
  throw std::runtime_error(kNoHandLibrary);
}
#endif

}  // namespace fcgrasp::apps
