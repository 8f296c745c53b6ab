// The planner without a nodelet manager: this process loads the nodelet into itself.
#include <nodelet/loader.h>
#include <ros/ros.h>

int main(int argc, char** argv) {
  ros::init(argc, argv, "grasp_planner");
  nodelet::Loader loader;
  nodelet::M_string remappings(ros::names::getRemappings());
  nodelet::V_string args(argv + 1, argv + argc);
  if (!loader.load(ros::this_node::getName(), "fcgrasp/GraspPlannerNodelet", remappings, args)) {
    ROS_FATAL("grasp_planner: could not load fcgrasp/GraspPlannerNodelet");
    return 1;
  }
  ros::spin();
  return 0;
}
