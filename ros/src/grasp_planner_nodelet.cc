// fcgrasp/GraspPlannerNodelet: a thin adapter. It reads its parameters once (dynamic_reconfigure
// changes the run-time ones: mu, grasps, threshold, alpha, nbpoints, time limit, epsilon), keeps
// the newest cloud (a queue of one, so a slow plan drops stale clouds), plans on its own thread
// so the manager's threads never block, and publishes the grasps and their RViz markers.
#include <dynamic_reconfigure/server.h>
#include <fcgrasp/ForceClosureGraspArray.h>
#include <fcgrasp/PlanForceClosureGrasps.h>
#include <fcgrasp/PlannerConfig.h>
#include <nodelet/nodelet.h>
#include <pluginlib/class_list_macros.hpp>
#include <ros/ros.h>
#include <sensor_msgs/PointCloud2.h>
#include <tf2_ros/buffer.h>
#include <tf2_ros/transform_listener.h>
#include <visualization_msgs/MarkerArray.h>

#include <condition_variable>
#include <memory>
#include <mutex>
#include <sstream>
#include <thread>

#include "fcgrasp/process_memory.h"
#include "grasp_planning.h"
#include "view_merging.h"

namespace fcgrasp::ros1 {

class GraspPlannerNodelet : public nodelet::Nodelet {
 public:
  ~GraspPlannerNodelet() override {
    {
      std::lock_guard<std::mutex> lock(mutex_);
      stop_ = true;
    }
    wake_.notify_all();
    if (worker_.joinable()) worker_.join();
  }

 private:
  void onInit() override {
    ros::NodeHandle& pnh = getPrivateNodeHandle();
    try {
      params_ = ReadParams(pnh);
    } catch (const std::exception& e) {
      NODELET_FATAL("fcgrasp planner: bad parameter: %s", e.what());
      throw;
    }
    reconfigure_ =
        std::make_unique<dynamic_reconfigure::Server<fcgrasp::PlannerConfig>>(reconfigure_mutex_, pnh);
    reconfigure_->setCallback(
        [this](fcgrasp::PlannerConfig& c, std::uint32_t) { Reconfigure(c); });
    if (!params_.fixed_frame.empty()) {
      // The listener spins its own thread, so lookups with a timeout never wait on the
      // manager's callback queue.
      tf_buffer_ = std::make_unique<tf2_ros::Buffer>();
      tf_listener_ = std::make_unique<tf2_ros::TransformListener>(*tf_buffer_, getNodeHandle());
      history_ = ViewHistory(params_.views);
    }
    // Each cloud's buffers reuse the last one's memory instead of faulting in new pages
    // (process_memory.h: 306 -> 232 ms on the 300k scan); a process-wide policy, which a
    // manager shared with memory-tight nodelets may turn off.
    if (pnh.param("keep_memory", true) && !KeepFreedMemory()) {
      NODELET_WARN("fcgrasp planner: ~keep_memory: the C library keeps no such setting");
    }
    grasps_pub_ = pnh.advertise<fcgrasp::ForceClosureGraspArray>("grasps", 1);
    markers_pub_ = pnh.advertise<visualization_msgs::MarkerArray>("markers", 1);
    service_ = pnh.advertiseService("plan", &GraspPlannerNodelet::OnPlan, this);
    worker_ = std::thread([this] { Work(); });
    sub_ = pnh.subscribe("input", 1, &GraspPlannerNodelet::OnCloud, this);
    const PlannerParams p = Params();
    NODELET_INFO("fcgrasp planner: %d fingers, mu %g, %d grasps per cloud, on %s%s%s",
                 p.synthesis.fingers, p.synthesis.mu, p.synthesis.grasps, sub_.getTopic().c_str(),
                 p.hand ? ", for the hand " : "", p.hand ? p.hand->name().c_str() : "");
  }

  void OnCloud(const sensor_msgs::PointCloud2ConstPtr& cloud) {
    {
      std::lock_guard<std::mutex> lock(mutex_);
      if (pending_) ++dropped_;
      pending_ = cloud;
      arrival_ = ros::WallTime::now();
    }
    wake_.notify_one();
  }

  void Work() {
    for (;;) {
      sensor_msgs::PointCloud2ConstPtr cloud;
      ros::WallTime arrival;
      {
        std::unique_lock<std::mutex> lock(mutex_);
        wake_.wait(lock, [this] { return stop_ || pending_; });
        if (stop_) return;
        cloud = pending_;
        arrival = arrival_;
        pending_.reset();
      }
      const PlannerParams p = Params();
      const fcgrasp::ForceClosureGraspArray result =
          p.fixed_frame.empty() ? PlanForCloud(*cloud, p, arrival) : PlanInFixedFrame(*cloud, p, arrival);
      Report(result);
      grasps_pub_.publish(result);
      markers_pub_.publish(GraspMarkers(result, p.marker_scale, p.hand ? &*p.hand : nullptr));
    }
  }

  // The cloud moved into ~fixed_frame and merged with the views before it. A transform that
  // does not arrive in time is bad input naming both frames; the view is then not kept.
  fcgrasp::ForceClosureGraspArray PlanInFixedFrame(const sensor_msgs::PointCloud2& cloud,
                                                   const PlannerParams& p, ros::WallTime arrival) {
    geometry_msgs::TransformStamped transform;
    try {
      transform = tf_buffer_->lookupTransform(p.fixed_frame, cloud.header.frame_id,
                                              cloud.header.stamp, ros::Duration(p.tf_timeout));
    } catch (const tf2::TransformException& e) {
      std::ostringstream why;
      why << "no transform from the cloud's frame '" << cloud.header.frame_id
          << "' to the fixed frame '" << p.fixed_frame << "' at stamp " << cloud.header.stamp
          << " within " << p.tf_timeout << " s (~tf_timeout): " << e.what();
      return BadInput(cloud.header, why.str(), arrival);
    }
    frontend::Surface view;
    try {
      view = SurfaceInFrame(cloud, transform);
    } catch (const std::exception& e) {
      return BadInput(cloud.header, e.what(), arrival);
    }
    std_msgs::Header header = cloud.header;
    header.frame_id = p.fixed_frame;
    return PlanForViews(history_.Add(std::move(view)), header, p, arrival);
  }

  bool OnPlan(fcgrasp::PlanForceClosureGrasps::Request& req, fcgrasp::PlanForceClosureGrasps::Response& res) {
    PlannerParams p = Params();
    if (req.fingers != 0) p.synthesis.fingers = req.fingers;
    if (req.mu != 0) p.synthesis.mu = req.mu;
    if (req.grasps != 0) p.synthesis.grasps = req.grasps;
    if (req.seed >= 0) p.synthesis.seed = static_cast<std::uint64_t>(req.seed);
    if (req.time_limit != 0) p.synthesis.time_limit_s = req.time_limit;
    // Epsilon needs a hull of at most kMaxHullWrenches wrenches.
    p.compute_epsilon =
        p.compute_epsilon && p.synthesis.fingers * p.synthesis.cone_edges <= kMaxHullWrenches;
    res.result = PlanForCloud(req.cloud, p, ros::WallTime::now());
    Report(res.result);
    return true;
  }

  PlannerParams Params() {
    std::lock_guard<std::mutex> lock(params_mutex_);
    return params_;
  }

  // The run-time settings; the server clamps each to its range in Planner.cfg.
  void Reconfigure(const fcgrasp::PlannerConfig& c) {
    std::lock_guard<std::mutex> lock(params_mutex_);
    params_.synthesis.mu = c.mu;
    params_.synthesis.grasps = c.grasps;
    params_.synthesis.quality_threshold = c.threshold;
    params_.synthesis.alpha = c.alpha;
    params_.synthesis.nbpoints = c.nbpoints;
    params_.synthesis.time_limit_s = c.time_limit;
    params_.compute_epsilon =
        c.compute_epsilon &&
        params_.synthesis.fingers * params_.synthesis.cone_edges <= kMaxHullWrenches;
  }

  void Report(const fcgrasp::ForceClosureGraspArray& r) {
    if (r.status == fcgrasp::ForceClosureGraspArray::BAD_INPUT) {
      NODELET_WARN("fcgrasp planner: bad cloud (frame '%s'): %s", r.header.frame_id.c_str(),
                   r.message.c_str());
    } else {
      NODELET_DEBUG("fcgrasp planner: %s in %.1f ms", r.message.c_str(), 1e3 * r.planning_time);
    }
  }

  std::mutex params_mutex_;
  PlannerParams params_;
  std::unique_ptr<tf2_ros::Buffer> tf_buffer_;
  std::unique_ptr<tf2_ros::TransformListener> tf_listener_;
  ViewHistory history_;  // the worker thread's alone
  boost::recursive_mutex reconfigure_mutex_;
  std::unique_ptr<dynamic_reconfigure::Server<fcgrasp::PlannerConfig>> reconfigure_;
  ros::Subscriber sub_;
  ros::Publisher grasps_pub_;
  ros::Publisher markers_pub_;
  ros::ServiceServer service_;
  std::mutex mutex_;
  std::condition_variable wake_;
  sensor_msgs::PointCloud2ConstPtr pending_;
  ros::WallTime arrival_;
  long dropped_ = 0;
  bool stop_ = false;
  std::thread worker_;
};

}  // namespace fcgrasp::ros1

PLUGINLIB_EXPORT_CLASS(fcgrasp::ros1::GraspPlannerNodelet, nodelet::Nodelet)
