// Latency of the planner nodelet, from a cloud published to its grasp array received, and memory
// under a 30 Hz stream. The nodelet runs in this process (nodelet::Loader), as in a manager.
// Needs a ROS master: ros/bench/run_latency_bench.sh starts one.
//   latency_bench [SCAN.pcd] [--quick] [--json FILE]
//     SCAN.pcd  default: ../shared/data/scans/table_scene_mug_stereo_textured.pcd
//     --quick   10 clouds of each kind and a 5 s stream (for CTest: the figures are rough)
//     --json    the figures as JSON
// Prints each of the latency issue's targets, met or not. Exits 1 when a cloud goes unanswered,
// or an answer at planner.launch's defaults holds no grasp (every such cloud here has grasps; the
// scan with complete:=none, one view as seen, has none), so a quick run checks that the nodelet
// still answers.
#include <fcgrasp/ForceClosureGraspArray.h>
#include <nodelet/loader.h>
#include <ros/ros.h>
#include <sensor_msgs/PointCloud2.h>

#include <boost/make_shared.hpp>

#include <algorithm>
#include <atomic>
#include <cstdio>
#include <fstream>
#include <map>
#include <nlohmann/json.hpp>
#include <mutex>
#include <random>
#include <string>

#include "cloud_conversion.h"
#include "fcgrasp/builtin_objects.h"
#include "fcgrasp/frontend/surface.h"

namespace {

long RssKb() {
  std::ifstream f("/proc/self/status");
  std::string line;
  while (std::getline(f, line)) {
    if (line.rfind("VmRSS:", 0) == 0) return std::stol(line.substr(6));
  }
  return -1;
}

struct Latency {
  std::mutex mutex;
  std::map<std::uint64_t, ros::WallTime> sent;  // stamp (ns) -> wall time published
  std::vector<double> ms;
  std::vector<double> grasps;                              // per answer
  std::vector<double> in_nodelet;  // ms from the cloud's arrival in the nodelet to its answer
  std::vector<std::pair<std::string, std::vector<double>>> stages;  // ms per answer, in order
  std::atomic<int> received{0};
  void Clear() {
    std::lock_guard<std::mutex> lock(mutex);
    ms.clear();
    grasps.clear();
    in_nodelet.clear();
    stages.clear();
  }
  void OnGrasps(const fcgrasp::ForceClosureGraspArray::ConstPtr& a) {
    const ros::WallTime now = ros::WallTime::now();
    std::lock_guard<std::mutex> lock(mutex);
    auto it = sent.find(a->header.stamp.toNSec());
    if (it != sent.end()) {
      ms.push_back((now - it->second).toSec() * 1e3);
      grasps.push_back(static_cast<double>(a->grasps.size()));
      in_nodelet.push_back(a->planning_time * 1e3);
      for (size_t k = 0; k < a->stage_names.size() && k < a->stage_times.size(); ++k) {
        auto s = std::find_if(stages.begin(), stages.end(),
                              [&](const auto& e) { return e.first == a->stage_names[k]; });
        if (s == stages.end()) s = stages.insert(stages.end(), {a->stage_names[k], {}});
        s->second.push_back(a->stage_times[k] * 1e3);
      }
      sent.erase(it);
    }
    ++received;
  }
};

double Quantile(std::vector<double> v, double q) {
  if (v.empty()) return 0.0;
  std::sort(v.begin(), v.end());
  return v[static_cast<size_t>(q * (v.size() - 1))];
}

// Sends `count` clouds one after the other (each waits for its answer, so none is dropped), and
// returns the figures: latency median and p95, grasps per answer, each stage's median.
nlohmann::ordered_json Measure(const std::string& name, sensor_msgs::PointCloud2 cloud, int count,
                               ros::Publisher& pub, Latency& lat) {
  lat.Clear();
  for (int i = 0; i < count && ros::ok(); ++i) {
    const int before = lat.received;
    // As a driver in the same manager publishes: a shared message, which the nodelet receives
    // without a copy (a message published by value is serialised and read back, 45 ms for the
    // 300k scan, which no nodelet pipeline pays). Each message is a new one: a published
    // message must not change.
    const auto msg = boost::make_shared<sensor_msgs::PointCloud2>(cloud);
    msg->header.stamp = ros::Time(1000 + i, 0);
    {
      std::lock_guard<std::mutex> lock(lat.mutex);
      lat.sent[msg->header.stamp.toNSec()] = ros::WallTime::now();
    }
    pub.publish(msg);
    const ros::WallTime deadline = ros::WallTime::now() + ros::WallDuration(30);
    while (lat.received == before && ros::WallTime::now() < deadline) {
      ros::WallDuration(0.0005).sleep();
    }
  }
  std::lock_guard<std::mutex> lock(lat.mutex);
  std::printf("%-48s %3zu clouds: median %8.1f ms, 95th percentile %8.1f ms, %.1f grasps per "
              "answer (median)\n",
              name.c_str(), lat.ms.size(), Quantile(lat.ms, 0.5), Quantile(lat.ms, 0.95),
              Quantile(lat.grasps, 0.5));
  std::printf("  in the nodelet, from the cloud's arrival to its answer: median %.1f ms\n",
              Quantile(lat.in_nodelet, 0.5));
  std::printf("  stages (median ms):");
  nlohmann::ordered_json stages = nlohmann::ordered_json::object();
  for (const auto& [stage, times] : lat.stages) {
    std::printf(" %s %.2f", stage.c_str(), Quantile(times, 0.5));
    stages[stage] = Quantile(times, 0.5);
  }
  std::printf("\n");
  const double fewest = lat.grasps.empty() ? 0.0 : *std::min_element(lat.grasps.begin(), lat.grasps.end());
  return {{"clouds", lat.ms.size()},
          {"median_ms", Quantile(lat.ms, 0.5)},
          {"in_nodelet_median_ms", Quantile(lat.in_nodelet, 0.5)},
          {"p95_ms", Quantile(lat.ms, 0.95)},
          {"grasps_per_answer", Quantile(lat.grasps, 0.5)},
          {"fewest_grasps", fewest},
          {"stage_median_ms", stages}};
}

const char* Met(bool ok) { return ok ? "met" : "NOT met"; }

}  // namespace

int main(int argc, char** argv) {
  ros::init(argc, argv, "fcgrasp_latency_bench");
  std::string scan = "../shared/data/scans/table_scene_mug_stereo_textured.pcd", json_path;
  bool quick = false;
  for (int a = 1; a < argc; ++a) {
    const std::string arg = argv[a];
    if (arg == "--quick") {
      quick = true;
    } else if (arg == "--json" && a + 1 < argc) {
      json_path = argv[++a];
    } else if (!arg.empty() && arg[0] != '-') {
      scan = arg;
    } else {
      std::fprintf(stderr, "usage: latency_bench [SCAN.pcd] [--quick] [--json FILE]\n");
      return 2;
    }
  }
  const int count = quick ? 10 : 100;
  const double stream_s = quick ? 5.0 : 60.0;
  nlohmann::ordered_json figures;
  bool all_answered = true;
  auto write = [&] {
    if (json_path.empty()) return;
    std::ofstream(json_path) << figures.dump(2) << "\n";
  };
  ros::NodeHandle nh;
  ros::AsyncSpinner spinner(2);
  spinner.start();
  nh.setParam("/bench_planner/grasps", 5);
  nh.setParam("/bench_planner/time_limit", 2.0);
  // A tabletop configuration: the table removed and the object clustered (clouds that carry
  // normals, such as the first one, skip both).
  nh.setParam("/bench_planner/remove_plane", true);
  nh.setParam("/bench_planner/cluster", std::string("largest"));
  // The same with complete:=none, for the scan as seen.
  for (const char* key : {"grasps", "time_limit", "remove_plane", "cluster"}) {
    XmlRpc::XmlRpcValue value;
    nh.getParam(std::string("/bench_planner/") + key, value);
    nh.setParam(std::string("/bench_seen/") + key, value);
  }
  nh.setParam("/bench_seen/complete", std::string("none"));
  nodelet::Loader loader(false);
  for (const char* name : {"/bench_planner", "/bench_seen"}) {
    if (!loader.load(name, "fcgrasp/GraspPlannerNodelet", {}, {})) {
      std::fprintf(stderr, "latency_bench: cannot load fcgrasp/GraspPlannerNodelet\n");
      return 1;
    }
  }
  Latency lat, lat_seen;
  ros::Publisher pub = nh.advertise<sensor_msgs::PointCloud2>("/bench_planner/input", 2);
  ros::Subscriber sub = nh.subscribe("/bench_planner/grasps", 10, &Latency::OnGrasps, &lat);
  ros::Publisher pub_seen = nh.advertise<sensor_msgs::PointCloud2>("/bench_seen/input", 2);
  ros::Subscriber sub_seen =
      nh.subscribe("/bench_seen/grasps", 10, &Latency::OnGrasps, &lat_seen);
  while ((pub.getNumSubscribers() == 0 || pub_seen.getNumSubscribers() == 0) && ros::ok()) {
    ros::WallDuration(0.01).sleep();
  }

  // A 10k-point cloud with normals: the sphere sampled densely.
  const fcgrasp::ObjectModel sphere = fcgrasp::MakeSphere(0.05, 100, 100);
  fcgrasp::frontend::Surface s;
  s.points = sphere.points();
  s.normals = sphere.normals();
  figures["cloud_10k"] =
      Measure("10k-point cloud with normals (" + std::to_string(sphere.size()) + " points)",
              fcgrasp::ros1::CloudFromSurface(s, "camera"), count, pub, lat);
  const auto& small = figures["cloud_10k"];
  all_answered = all_answered && small["clouds"] == count && small["fewest_grasps"] > 0;
  std::printf("target: 10k cloud median <= 10 ms (%s), p95 <= 15 ms (%s)\n",
              Met(small["median_ms"] <= 10.0), Met(small["p95_ms"] <= 15.0));

  // A 300k-point organised scan without normals.
  sensor_msgs::PointCloud2 big;
  try {
    big = fcgrasp::ros1::CloudFromSurface(fcgrasp::frontend::LoadSurface(scan), "camera");
  } catch (const std::exception& e) {
    std::fprintf(stderr, "latency_bench: %s (skipping the scan)\n", e.what());
    write();
    return all_answered ? 0 : 1;
  }
  figures["scan_300k"] =
      Measure("300k organised scan at planner.launch's defaults: table, cluster, completion (" +
                  std::to_string(big.width * big.height) + " points)",
              big, count, pub, lat);
  const auto& scene = figures["scan_300k"];
  all_answered = all_answered && scene["clouds"] == count && scene["fewest_grasps"] > 0;
  std::printf("target: 300k scan median <= 150 ms (%s), p95 <= 200 ms (%s)\n",
              Met(scene["median_ms"] <= 150.0), Met(scene["p95_ms"] <= 200.0));
  figures["scan_300k_seen"] =
      Measure("the same with complete:=none (table, cluster)", big, count, pub_seen, lat_seen);
  const auto& seen = figures["scan_300k_seen"];
  // One view as seen holds no force-closure grasp (its cones all face the camera): every cloud
  // must be answered, with none.
  all_answered = all_answered && seen["clouds"] == count;
  std::printf("target: 300k scan with complete:=none median <= 100 ms (%s)\n",
              Met(seen["median_ms"] <= 100.0));

  // Memory while 300k-point clouds arrive at 30 Hz for a minute (the queue of one drops the
  // clouds that arrive while a plan runs).
  const long rss0 = RssKb();
  long rss10 = 0;
  ros::Rate rate(30);
  const ros::WallTime start = ros::WallTime::now();
  int sent = 0;
  const int answered0 = lat.received;
  while (ros::ok() && (ros::WallTime::now() - start).toSec() < stream_s) {
    const auto msg = boost::make_shared<sensor_msgs::PointCloud2>(big);
    msg->header.stamp = ros::Time(5000 + sent, 0);
    pub.publish(msg);
    ++sent;
    if (rss10 == 0 && (ros::WallTime::now() - start).toSec() >= 10) rss10 = RssKb();
    rate.sleep();
  }
  ros::WallDuration(3).sleep();
  const long rss_end = RssKb();
  const int answered = lat.received - answered0;
  std::printf("30 Hz stream of 300k-point clouds for %.0f s: %d sent, %d answered; RSS %ld MB at "
              "start, %ld MB after 10 s, %ld MB at the end\n",
              stream_s, sent, answered, rss0 / 1024, rss10 / 1024, rss_end / 1024);
  figures["stream"] = {{"seconds", stream_s}, {"sent", sent}, {"answered", answered},
                       {"rss_start_mb", rss0 / 1024.0}, {"rss_10s_mb", rss10 / 1024.0},
                       {"rss_end_mb", rss_end / 1024.0}};
  if (!quick) {
    std::printf("target: >= 400 of 1,800 answered (%s); RSS at 60 s within 10%% of RSS at 10 s "
                "(%s)\n",
                Met(answered >= 400), Met(rss10 > 0 && std::abs(rss_end - rss10) <= 0.1 * rss10));
  }
  write();
  spinner.stop();
  if (!all_answered) std::fprintf(stderr, "latency_bench: an answer held no grasp\n");
  return all_answered ? 0 : 1;
}
