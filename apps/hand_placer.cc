// The tool's hand (hand_placer.h) over fcgrasp::hand, in the plugin; a build without the hand
// library (a catkin workspace's) says so.
#include "apps/hand_placer.h"

#include <stdexcept>

#ifdef FCGRASP_WITH_HAND
#include "fcgrasp/hand/hand_grasps.h"
#include "fcgrasp/hand/hand_model.h"
#include "fcgrasp/hand/hand_placement.h"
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
                    const std::optional<Eigen::Vector4d>& table) const override {
    hand::PlacementOptions placement;
    placement.collision.table = table;
    hand::HandGrasps found = hand::PlanHandGrasps(object, options, model_, placement, &obstacle);
    HandSearch out;
    out.summary = hand::DescribeHandGrasps(found, options.grasps, options.time_limit_s);
    out.tried = found.tried;
    for (const hand::HandPlacement& p : found.placements) out.hands.push_back(Describe(p));
    out.result = std::move(found.result);
    return out;
  }

 private:
  PlacedHand Describe(const hand::HandPlacement& placed) const {
    PlacedHand out;
    out.palm = placed.palm;
    out.tip_error = placed.tip_error;
    for (int f : placed.finger) out.tips.push_back(model_.fingers()[static_cast<size_t>(f)].tip_link);
    for (size_t f = 0; f < model_.fingers().size(); ++f) {
      const hand::Finger& finger = model_.fingers()[f];
      for (size_t j = 0; j < finger.joints.size(); ++j) {
        out.joints.emplace_back(finger.joints[j], placed.joints[f](static_cast<Eigen::Index>(j)));
      }
    }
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
  throw std::runtime_error(
      "this build of fcgrasp has no hand library (hand/ is built with the project's own "
      "build, ./dev.sh build, not in a catkin workspace)");
}
#endif

}  // namespace fcgrasp::apps
