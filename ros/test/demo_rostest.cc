// The demo's grasps: the sample cloud arrives, the planner answers with force-closure grasps.
#include <fcgrasp/ForceClosureGraspArray.h>
#include <gtest/gtest.h>
#include <ros/ros.h>

#include "fcgrasp/exact_checker.h"
#include "fcgrasp/wrench.h"

TEST(Demo, PublishesGraspsForTheSample) {
  ros::NodeHandle nh;
  const auto a = ros::topic::waitForMessage<fcgrasp::ForceClosureGraspArray>(
      "/planner/grasps", nh, ros::Duration(60));
  ASSERT_TRUE(a != nullptr) << "no grasp array on /planner/grasps within 60 s";
  EXPECT_EQ(a->status, fcgrasp::ForceClosureGraspArray::OK) << a->message;
  EXPECT_EQ(a->grasps.size(), 5u);
  EXPECT_EQ(a->header.frame_id, "object");
  const Eigen::Vector3d c(a->torque_reference.x, a->torque_reference.y, a->torque_reference.z);
  for (const auto& g : a->grasps) {
    EXPECT_EQ(g.contacts.size(), 4u);
    EXPECT_GT(g.epsilon, 0.0);  // the exact checker's epsilon: force closure
    // And the exact verdict again, from the message's own numbers.
    std::vector<fcgrasp::Wrench> columns;
    for (const auto& contact : g.contacts) {
      const Eigen::Vector3d p(contact.position.x, contact.position.y, contact.position.z);
      for (const auto& f : contact.force_edges) {
        columns.push_back(
            fcgrasp::PrimitiveWrench(p, Eigen::Vector3d(f.x, f.y, f.z), c, a->torque_scale));
      }
    }
    fcgrasp::WrenchMatrix w(6, columns.size());
    for (size_t j = 0; j < columns.size(); ++j) w.col(j) = columns[j];
    EXPECT_TRUE(fcgrasp::ExactClosureChecker().Check(w).force_closure);
  }
}

int main(int argc, char** argv) {
  ::testing::InitGoogleTest(&argc, argv);
  ros::init(argc, argv, "demo_rostest");
  return RUN_ALL_TESTS();
}
