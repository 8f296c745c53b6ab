// The tool's hand (hand_placer.h) over fcgrasp::hand, in the plugin; a build without the hand
// library (a catkin workspace's) says so.
#include "apps/hand_placer.h"

#include <stdexcept>

#ifdef FCGRASP_WITH_HAND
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

  std::optional<PlacedHand> Place(const Eigen::Matrix3Xd& points, const Eigen::Matrix3Xd& normals,
                                  const Eigen::Matrix3Xd& object,
                                  const std::optional<Eigen::Vector4d>& table,
                                  std::string* why) const override {
    hand::PlacementOptions options;
    options.collision.table = table;
    const std::optional<hand::HandPlacement> placed =
        hand::PlaceHand(model_, points, normals, options, &object, why);
    if (!placed) return std::nullopt;
    PlacedHand out;
    out.palm = placed->palm;
    out.tip_error = placed->tip_error;
    for (int f : placed->finger) out.tips.push_back(model_.fingers()[static_cast<size_t>(f)].tip_link);
    for (size_t f = 0; f < model_.fingers().size(); ++f) {
      const hand::Finger& finger = model_.fingers()[f];
      for (size_t j = 0; j < finger.joints.size(); ++j) {
        out.joints.emplace_back(finger.joints[j], placed->joints[f](static_cast<Eigen::Index>(j)));
      }
    }
    return out;
  }

 private:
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
