// Publishes a point-cloud or mesh file (any format the front end reads) as
// sensor_msgs/PointCloud2 on ~output at ~rate Hz, in frame ~frame_id: the demo's sensor.
#include <ros/ros.h>
#include <sensor_msgs/PointCloud2.h>

#include "cloud_conversion.h"
#include "fcgrasp/frontend/surface.h"

int main(int argc, char** argv) {
  ros::init(argc, argv, "cloud_file_publisher");
  ros::NodeHandle pnh("~");
  std::string file, frame;
  double rate = 1.0;
  pnh.param<std::string>("file", file, "");
  pnh.param<std::string>("frame_id", frame, "camera");
  pnh.param("rate", rate, 1.0);
  if (file.empty() || !(rate > 0)) {
    ROS_FATAL("cloud_file_publisher: needs ~file and ~rate > 0 (got file '%s', rate %g)",
              file.c_str(), rate);
    return 2;
  }
  sensor_msgs::PointCloud2 cloud;
  try {
    cloud = fcgrasp::ros1::CloudFromSurface(fcgrasp::frontend::LoadSurface(file), frame);
  } catch (const std::exception& e) {
    ROS_FATAL("cloud_file_publisher: %s", e.what());
    return 2;
  }
  ros::Publisher pub = pnh.advertise<sensor_msgs::PointCloud2>("output", 1, true);
  ROS_INFO("cloud_file_publisher: %s, %u points, at %g Hz on %s", file.c_str(),
           cloud.width * cloud.height, rate, pub.getTopic().c_str());
  ros::Rate r(rate);
  while (ros::ok()) {
    cloud.header.stamp = ros::Time::now();
    pub.publish(cloud);
    ros::spinOnce();
    r.sleep();
  }
  return 0;
}
