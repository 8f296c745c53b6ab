#include "fcgrasp/hand/hand_model.h"

#include "chains.h"

#include <console_bridge/console.h>
#include <kdl/chain.hpp>
#include <kdl/chainfksolverpos_recursive.hpp>
#include <urdf_parser/urdf_parser.h>

#include <algorithm>
#include <cctype>
#include <fstream>
#include <cmath>
#include <map>
#include <mutex>
#include <set>
#include <sstream>
#include <stdexcept>

namespace fcgrasp::hand {

namespace {

constexpr int kMinFingers = 4;

[[noreturn]] void Fail(const std::string& what) { throw std::invalid_argument("hand URDF: " + what); }

// urdfdom reports through console_bridge, on stderr. While it parses, its messages are kept
// instead (the first error is the reason a document is refused), so that a bad document gives the
// one line of our exception. console_bridge's handler and level are the process's: one parse at a
// time sets and restores them.
class KeepFirstError : public console_bridge::OutputHandler {
 public:
  void log(const std::string& text, console_bridge::LogLevel level, const char*, int) override {
    if (level >= console_bridge::CONSOLE_BRIDGE_LOG_ERROR && first.empty()) first = text;
  }
  std::string first;
};

urdf::ModelInterfaceSharedPtr ParseQuietly(const std::string& urdf, std::string* error) {
  static std::mutex parsing;
  const std::lock_guard<std::mutex> lock(parsing);
  KeepFirstError kept;
  const console_bridge::LogLevel level = console_bridge::getLogLevel();
  console_bridge::useOutputHandler(&kept);
  console_bridge::setLogLevel(console_bridge::CONSOLE_BRIDGE_LOG_ERROR);
  urdf::ModelInterfaceSharedPtr model;
  try {
    model = urdf::parseURDF(urdf);
  } catch (const std::exception& e) {
    model = nullptr;
    if (kept.first.empty()) kept.first = e.what();
  }
  console_bridge::restorePreviousOutputHandler();
  console_bridge::setLogLevel(level);
  *error = kept.first;
  while (!error->empty() && (error->back() == '\n' || error->back() == ' ')) error->pop_back();
  for (char& c : *error) {
    if (c == '\n') c = ' ';
  }
  return model;
}

KDL::Frame ToKdl(const urdf::Pose& p) {
  return KDL::Frame(KDL::Rotation::Quaternion(p.rotation.x, p.rotation.y, p.rotation.z, p.rotation.w),
                    KDL::Vector(p.position.x, p.position.y, p.position.z));
}

// A URDF joint as KDL's: the axis and the origin in the parent link's frame (kdl_parser's rule).
KDL::Joint ToKdl(const urdf::Joint& j) {
  const KDL::Frame origin = ToKdl(j.parent_to_joint_origin_transform);
  const KDL::Vector axis(j.axis.x, j.axis.y, j.axis.z);
  switch (j.type) {
    case urdf::Joint::REVOLUTE:
      return KDL::Joint(j.name, origin.p, origin.M * axis, KDL::Joint::RotAxis);
    case urdf::Joint::PRISMATIC:
      return KDL::Joint(j.name, origin.p, origin.M * axis, KDL::Joint::TransAxis);
    default:
      return KDL::Joint(j.name, KDL::Joint::None);
  }
}

// Names in natural order: runs of digits compare as numbers ("link_3_tip" before "link_11_tip").
bool NaturalLess(const std::string& a, const std::string& b) {
  size_t i = 0, j = 0;
  while (i < a.size() && j < b.size()) {
    if (std::isdigit(static_cast<unsigned char>(a[i])) && std::isdigit(static_cast<unsigned char>(b[j]))) {
      size_t ei = i, ej = j;
      while (ei < a.size() && std::isdigit(static_cast<unsigned char>(a[ei]))) ++ei;
      while (ej < b.size() && std::isdigit(static_cast<unsigned char>(b[ej]))) ++ej;
      const std::string da = a.substr(i, ei - i), db = b.substr(j, ej - j);
      const size_t za = da.find_first_not_of('0'), zb = db.find_first_not_of('0');
      const std::string na = za == std::string::npos ? "" : da.substr(za);
      const std::string nb = zb == std::string::npos ? "" : db.substr(zb);
      if (na.size() != nb.size()) return na.size() < nb.size();
      if (na != nb) return na < nb;
      i = ei;
      j = ej;
    } else {
      if (a[i] != b[j]) return a[i] < b[j];
      ++i;
      ++j;
    }
  }
  return a.size() - i < b.size() - j || (a.size() - i == b.size() - j && a < b);
}

// urdfdom keeps the links by name (a std::map), not in the document's order.
std::vector<std::string> LeafLinks(const urdf::ModelInterface& model) {
  std::vector<std::string> leaves;
  for (const auto& [name, link] : model.links_) {
    if (link->child_joints.empty() && link->getParent()) leaves.push_back(name);
  }
  std::sort(leaves.begin(), leaves.end(), NaturalLess);
  return leaves;
}

// The joints from the root down to `tip`, each checked for what a finger's chain needs.
std::vector<urdf::JointConstSharedPtr> JointsTo(const urdf::ModelInterface& model,
                                                const std::string& tip) {
  const urdf::LinkConstSharedPtr link = model.getLink(tip);
  if (!link) Fail("no link '" + tip + "' for a fingertip");
  if (!link->child_joints.empty()) {
    Fail("fingertip link '" + tip + "' is not a leaf (joint '" + link->child_joints.front()->name +
         "' hangs from it)");
  }
  std::vector<urdf::JointConstSharedPtr> joints;
  for (urdf::LinkConstSharedPtr l = link; l->parent_joint; l = model.getLink(l->parent_joint->parent_link_name)) {
    const urdf::JointConstSharedPtr& j = l->parent_joint;
    if (j->mimic) Fail("joint '" + j->name + "' mimics '" + j->mimic->joint_name + "': mimic joints are not supported");
    switch (j->type) {
      case urdf::Joint::REVOLUTE:
      case urdf::Joint::PRISMATIC:
        if (!j->limits || !(j->limits->lower <= j->limits->upper)) {
          Fail("joint '" + j->name + "' has no limits (lower <= upper)");
        }
        if (!(std::sqrt(j->axis.x * j->axis.x + j->axis.y * j->axis.y + j->axis.z * j->axis.z) > 0)) {
          Fail("joint '" + j->name + "' has a zero axis");
        }
        break;
      case urdf::Joint::FIXED:
        break;
      case urdf::Joint::CONTINUOUS:
        Fail("joint '" + j->name + "' is continuous: a finger's joints need limits");
      default:
        Fail("joint '" + j->name + "' is floating or planar: a finger's joints turn or slide on one axis");
    }
    joints.push_back(j);
  }
  return {joints.rbegin(), joints.rend()};
}

Eigen::Isometry3d ToEigen(const urdf::Pose& p) {
  Eigen::Isometry3d t = Eigen::Isometry3d::Identity();
  t.linear() = Eigen::Quaterniond(p.rotation.w, p.rotation.x, p.rotation.y, p.rotation.z).toRotationMatrix();
  t.translation() = Eigen::Vector3d(p.position.x, p.position.y, p.position.z);
  return t;
}

Eigen::Isometry3d ToEigen(const KDL::Frame& f) {
  Eigen::Isometry3d t = Eigen::Isometry3d::Identity();
  for (int r = 0; r < 3; ++r) {
    for (int c = 0; c < 3; ++c) t.linear()(r, c) = f.M(r, c);
    t.translation()(r) = f.p(r);
  }
  return t;
}

// The link's collisions: its <collision> elements (urdfdom keeps the first apart as well).
std::vector<urdf::CollisionSharedPtr> CollisionsOf(const urdf::Link& link) {
  std::vector<urdf::CollisionSharedPtr> all = link.collision_array;
  if (all.empty() && link.collision) all.push_back(link.collision);
  return all;
}

// The link's collision boxes, in its frame.
std::vector<LinkBox> BoxesOf(const urdf::Link& link, int finger) {
  std::vector<LinkBox> out;
  for (const urdf::CollisionSharedPtr& c : CollisionsOf(link)) {
    if (!c || !c->geometry || c->geometry->type != urdf::Geometry::BOX) continue;
    const urdf::Vector3& d = static_cast<const urdf::Box&>(*c->geometry).dim;
    out.push_back({link.name, Eigen::Vector3d(d.x, d.y, d.z), ToEigen(c->origin), finger, false});
  }
  return out;
}

// The tip link's collision sphere: its radius and its centre in the link's frame.
bool TipSphere(const urdf::Link& link, double* radius, KDL::Frame* centre) {
  for (const urdf::CollisionSharedPtr& c : CollisionsOf(link)) {
    if (c && c->geometry && c->geometry->type == urdf::Geometry::SPHERE) {
      *radius = static_cast<const urdf::Sphere&>(*c->geometry).radius;
      *centre = ToKdl(c->origin);
      return true;
    }
  }
  return false;
}

// Finger f's joint values `q` as KDL's, checked against its chain.
KDL::JntArray JointsOf(const KDL::Chain& chain, size_t f, const Eigen::VectorXd& q) {
  if (q.size() != static_cast<Eigen::Index>(chain.getNrOfJoints())) {
    throw std::invalid_argument("finger " + std::to_string(f) + " has " + std::to_string(chain.getNrOfJoints()) +
                                " joints, got " + std::to_string(q.size()) + " values");
  }
  KDL::JntArray joints(chain.getNrOfJoints());
  joints.data = q;
  return joints;
}

}  // namespace

HandModel HandModel::FromUrdfFile(const std::string& path, const HandOptions& options) {
  std::ifstream in(path, std::ios::binary);
  if (!in) Fail("cannot read '" + path + "'");
  std::ostringstream text;
  text << in.rdbuf();
  if (in.bad()) Fail("cannot read '" + path + "'");
  try {
    return FromUrdfString(text.str(), options);
  } catch (const std::invalid_argument& e) {
    throw std::invalid_argument(std::string(e.what()) + " (in '" + path + "')");
  }
}

HandModel HandModel::FromUrdfString(const std::string& urdf, const HandOptions& options) {
  std::string error;
  const urdf::ModelInterfaceSharedPtr model = ParseQuietly(urdf, &error);
  if (!model || !model->getRoot()) {
    Fail("not a URDF urdfdom can read" + (error.empty() ? std::string(" (a robot with links and joints)")
                                                        : ": " + error));
  }
  const std::vector<std::string> tips = options.tips.empty() ? LeafLinks(*model) : options.tips;
  if (tips.empty()) Fail("no fingertips: the URDF has no leaf link");
  if (!options.tip_radii.empty() && options.tip_radii.size() != tips.size()) {
    Fail(std::to_string(options.tip_radii.size()) + " tip radii for " + std::to_string(tips.size()) + " tips");
  }
  if (static_cast<int>(tips.size()) < kMinFingers) {
    Fail(std::to_string(tips.size()) + " fingertips; the method needs at least " + std::to_string(kMinFingers));
  }
  HandModel hand;
  hand.name_ = model->getName();
  hand.root_ = model->getRoot()->name;
  auto chains = std::make_shared<Chains>();
  std::map<std::string, std::string> finger_of_joint;
  // Links on more than one finger's chain (a fixed mount between the root and the fingers) are
  // the palm's: their boxes are added once, at their fixed pose, not to each finger.
  std::map<std::string, int> chains_through;
  for (const std::string& tip : tips) {
    for (const urdf::JointConstSharedPtr& j : JointsTo(*model, tip)) ++chains_through[j->child_link_name];
  }
  std::set<std::string> palm_links;
  for (size_t t = 0; t < tips.size(); ++t) {
    Finger f;
    f.tip_link = tips[t];
    KDL::Chain chain;
    std::vector<double> lower, upper;
    std::vector<std::vector<LinkBox>> boxes;
    const int finger = static_cast<int>(t);
    int distal = -1;
    for (const urdf::JointConstSharedPtr& j : JointsTo(*model, tips[t])) {
      chain.addSegment(KDL::Segment(j->child_link_name, ToKdl(*j), ToKdl(j->parent_to_joint_origin_transform)));
      const bool shared = chains_through[j->child_link_name] > 1;
      boxes.push_back(shared ? std::vector<LinkBox>() : BoxesOf(*model->getLink(j->child_link_name), finger));
      if (shared && palm_links.insert(j->child_link_name).second) {
        // Above every moving joint of this finger (a shared moving joint was refused): fixed.
        KDL::Frame at;
        KDL::ChainFkSolverPos_recursive(chain).JntToCart(KDL::JntArray(chain.getNrOfJoints()), at);
        for (LinkBox box : BoxesOf(*model->getLink(j->child_link_name), -1)) {
          box.pose = ToEigen(at) * box.pose;
          chains->root_boxes.push_back(std::move(box));
        }
      }
      if (j->type == urdf::Joint::FIXED) continue;
      distal = static_cast<int>(boxes.size()) - 1;
      const auto [at, fresh] = finger_of_joint.emplace(j->name, tips[t]);
      if (!fresh) Fail("joint '" + j->name + "' moves two fingertips, '" + at->second + "' and '" + tips[t] + "'");
      f.joints.push_back(j->name);
      lower.push_back(j->limits->lower);
      upper.push_back(j->limits->upper);
    }
    if (f.joints.empty()) Fail("fingertip '" + tips[t] + "' has no moving joint");
    double radius = 0.0;
    KDL::Frame centre = KDL::Frame::Identity();
    const bool sphere = TipSphere(*model->getLink(tips[t]), &radius, &centre);
    if (!options.tip_radii.empty()) {
      radius = options.tip_radii[t];
      if (!(radius > 0)) Fail("tip radius of '" + tips[t] + "' must be > 0, got " + std::to_string(radius));
    } else if (!sphere || !(radius > 0)) {
      Fail("fingertip link '" + tips[t] + "' has no collision sphere: give its radius");
    }
    chain.addSegment(KDL::Segment(tips[t] + "/sphere", KDL::Joint(KDL::Joint::None), centre));
    boxes.emplace_back();
    for (size_t b = static_cast<size_t>(std::max(distal, 0)); b < boxes.size(); ++b) {
      for (LinkBox& box : boxes[b]) box.distal = true;
    }
    chains->boxes.push_back(std::move(boxes));
    f.tip_radius = radius;
    f.lower = Eigen::Map<const Eigen::VectorXd>(lower.data(), static_cast<Eigen::Index>(lower.size()));
    f.upper = Eigen::Map<const Eigen::VectorXd>(upper.data(), static_cast<Eigen::Index>(upper.size()));
    hand.fingers_.push_back(std::move(f));
    chains->chain.push_back(std::move(chain));
  }
  const std::vector<LinkBox> root = BoxesOf(*model->getRoot(), -1);
  chains->root_boxes.insert(chains->root_boxes.begin(), root.begin(), root.end());
  hand.chains_ = std::move(chains);
  return hand;
}

const std::string& HandModel::name() const { return name_; }
const std::string& HandModel::root_link() const { return root_; }
const std::vector<Finger>& HandModel::fingers() const { return fingers_; }

int HandModel::joint_count() const {
  int n = 0;
  for (const Finger& f : fingers_) n += static_cast<int>(f.joints.size());
  return n;
}

Eigen::Vector3d HandModel::TipCentre(int f, const Eigen::VectorXd& q) const {
  if (f < 0 || f >= static_cast<int>(fingers_.size())) {
    throw std::invalid_argument("finger " + std::to_string(f) + " of " + std::to_string(fingers_.size()));
  }
  const KDL::Chain& chain = chains_->chain[static_cast<size_t>(f)];
  const KDL::JntArray joints = JointsOf(chain, static_cast<size_t>(f), q);
  KDL::Frame tip;
  KDL::ChainFkSolverPos_recursive(chain).JntToCart(joints, tip);
  return Eigen::Vector3d(tip.p.x(), tip.p.y(), tip.p.z());
}

std::vector<LinkBox> HandModel::Boxes(const std::vector<Eigen::VectorXd>& q) const {
  if (q.size() != fingers_.size()) {
    throw std::invalid_argument(std::to_string(fingers_.size()) + " fingers, got joint values for " +
                                std::to_string(q.size()));
  }
  std::vector<LinkBox> out = chains_->root_boxes;
  for (size_t f = 0; f < fingers_.size(); ++f) {
    for (LinkBox& box : FingerBoxes(static_cast<int>(f), q[f])) out.push_back(std::move(box));
  }
  return out;
}

std::vector<LinkBox> HandModel::FingerBoxes(int f, const Eigen::VectorXd& q) const {
  if (f < 0 || f >= static_cast<int>(fingers_.size())) {
    throw std::invalid_argument("no finger " + std::to_string(f) + " (the hand has " +
                                std::to_string(fingers_.size()) + ")");
  }
  const size_t finger = static_cast<size_t>(f);
  const KDL::Chain& chain = chains_->chain[finger];
  const KDL::JntArray joints = JointsOf(chain, finger, q);
  KDL::ChainFkSolverPos_recursive fk(chain);
  std::vector<LinkBox> out;
  for (size_t s = 0; s < chains_->boxes[finger].size(); ++s) {
    if (chains_->boxes[finger][s].empty()) continue;
    KDL::Frame frame;
    fk.JntToCart(joints, frame, static_cast<int>(s) + 1);
    const Eigen::Isometry3d link = ToEigen(frame);
    for (LinkBox box : chains_->boxes[finger][s]) {
      box.pose = link * box.pose;
      out.push_back(std::move(box));
    }
  }
  return out;
}

}  // namespace fcgrasp::hand
