// The demo's grasps: the sample cloud arrives, the planner answers with force-closure grasps.
#include <fcgrasp/ForceClosureGraspArray.h>
#include <gtest/gtest.h>
#include <ros/ros.h>

TEST(Demo, PublishesGraspsForTheSample) {
  ros::NodeHandle nh;
  const auto a = ros::topic::waitForMessage<fcgrasp::ForceClosureGraspArray>(
      "/planner/grasps", nh, ros::Duration(60));
  ASSERT_TRUE(a != nullptr) << "no grasp array on /planner/grasps within 60 s";
  EXPECT_EQ(a->status, fcgrasp::ForceClosureGraspArray::OK) << a->message;
  EXPECT_EQ(a->grasps.size(), 5u);
  EXPECT_EQ(a->header.frame_id, "object");
  for (const auto& g : a->grasps) {
    EXPECT_EQ(g.contacts.size(), 4u);
    EXPECT_GT(g.epsilon, 0.0);  // the exact checker's epsilon: force closure
  }
}

int main(int argc, char** argv) {
  ::testing::InitGoogleTest(&argc, argv);
  ros::init(argc, argv, "demo_rostest");
  return RUN_ALL_TESTS();
}
