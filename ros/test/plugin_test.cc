// The nodelet is found and constructed through pluginlib, with no ROS master running.
#include <gtest/gtest.h>
#include <nodelet/nodelet.h>
#include <pluginlib/class_loader.hpp>

TEST(Plugin, LoadsThroughPluginlibWithoutAMaster) {
  pluginlib::ClassLoader<nodelet::Nodelet> loader("nodelet", "nodelet::Nodelet");
  const auto classes = loader.getDeclaredClasses();
  ASSERT_NE(std::find(classes.begin(), classes.end(), "fcgrasp/GraspPlannerNodelet"),
            classes.end())
      << "fcgrasp/GraspPlannerNodelet is not declared (ROS_PACKAGE_PATH, nodelet_plugins.xml)";
  boost::shared_ptr<nodelet::Nodelet> instance =
      loader.createInstance("fcgrasp/GraspPlannerNodelet");
  EXPECT_TRUE(instance != nullptr);
}
