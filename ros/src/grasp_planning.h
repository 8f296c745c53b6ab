#pragma once

// What the nodelet and its service do with one cloud, without the node plumbing, so that tests
// call it directly. roscpp types only; the maths stays in fcgrasp::core and fcgrasp::pcl.

#include <fcgrasp/ForceClosureGraspArray.h>
#include <ros/node_handle.h>
#include <ros/time.h>
#include <sensor_msgs/PointCloud2.h>
#include <visualization_msgs/MarkerArray.h>

#include <optional>
#include <string>
#include <vector>

#include "fcgrasp/frontend/cloud_pipeline.h"
#include "fcgrasp/hand/hand_model.h"
#include "fcgrasp/synthesis.h"

namespace fcgrasp::ros1 {

/// The planner's settings, read once from the private namespace.
struct PlannerParams {
  SynthesisOptions synthesis;          ///< ~fingers ~mu ~cone_edges ~grasps ~seed ~threads ...
  frontend::PipelineOptions pipeline;  ///< ~normals ~orientation ~remove_plane ~cluster ~points ...
  bool compute_epsilon = true;         ///< ~compute_epsilon: exact checker's epsilon per grasp
  double marker_scale = 0.0;           ///< ~marker_scale: force-edge length (0: 5% of the object)
  /// ~fixed_frame: when set, each cloud is moved into this frame with tf2 (its sensor at its own
  /// frame's origin) and the last ~views clouds are merged; empty: each cloud alone, in its frame.
  std::string fixed_frame;
  int views = 1;             ///< ~views: registered clouds merged (with ~fixed_frame)
  double tf_timeout = 0.5;   ///< ~tf_timeout: seconds to wait for a cloud's transform
  /// ~hand_description (a URDF string, as ROS stacks pass robot_description) or
  /// ~hand_description_file, with ~hand_tips: only grasps this hand reaches are answered, each
  /// with its palm pose, joints and pre-grasp; ~fingers follows its tips.
  std::optional<hand::HandModel> hand;
  double hand_clearance = 0.002;  ///< ~hand_clearance: palm and non-distal links from the object
};

/// Reads every parameter with its default (the tool's); throws std::invalid_argument naming the
/// parameter and the offending value ("~mu must be in (0, 1000], got -1").
PlannerParams ReadParams(const ros::NodeHandle& private_nh);

/// Plans grasps for one cloud. Never throws: a bad cloud or request gives status BAD_INPUT and a
/// one-line message. The result keeps the cloud's frame_id and stamp; planning_time counts from
/// `arrival`.
fcgrasp::ForceClosureGraspArray PlanForCloud(const sensor_msgs::PointCloud2& cloud, const PlannerParams& params,
                                 ros::WallTime arrival);

/// Plans grasps for registered views of one object, all in the frame of `header` (each with its
/// sensor origin as its viewpoint). Never throws, as PlanForCloud.
fcgrasp::ForceClosureGraspArray PlanForViews(const std::vector<frontend::Surface>& views,
                                             const std_msgs::Header& header,
                                             const PlannerParams& params, ros::WallTime arrival);

/// The answer to a cloud that cannot be planned: status BAD_INPUT and `message`.
fcgrasp::ForceClosureGraspArray BadInput(const std_msgs::Header& header, const std::string& message,
                                         ros::WallTime arrival);

/// RViz markers: a sphere per contact (a colour per grasp), the force edges as line segments
/// outside the object, and a text with each grasp's quality; with `hand`, each grasp that has
/// one also gets the hand's collision boxes and tip spheres at its palm pose and joints (ns
/// "hand_N"). The first marker is DELETEALL, so stale grasps disappear.
visualization_msgs::MarkerArray GraspMarkers(const fcgrasp::ForceClosureGraspArray& grasps, double scale,
                                             const hand::HandModel* hand = nullptr);

}  // namespace fcgrasp::ros1
