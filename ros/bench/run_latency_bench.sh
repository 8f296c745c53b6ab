#!/usr/bin/env bash
# Starts a ROS master on a free port, runs the planner latency benchmark, stops the master.
#   ros/bench/run_latency_bench.sh [BUILD_DIR] [SCAN.pcd] [--quick] [--json FILE]
set -euo pipefail
cd "$(dirname "$0")/../.."
build=$(cd "${1:-build}" && pwd)
scan=${2:-../shared/data/scans/table_scene_mug_stereo_textured.pcd}
export ROS_HOME="$build/ros_home" ROS_IP=127.0.0.1
export ROS_PACKAGE_PATH="$PWD" CMAKE_PREFIX_PATH="$build/devel${CMAKE_PREFIX_PATH:+:$CMAKE_PREFIX_PATH}"
port=$((20000 + RANDOM % 20000))
export ROS_MASTER_URI="http://127.0.0.1:$port"
rosmaster --core -p "$port" >/dev/null 2>&1 &
master=$!
trap 'kill -TERM $master 2>/dev/null || true' EXIT
sleep 1.5
"$build/devel/lib/fcgrasp/fcgrasp_latency_bench" "$scan" "${@:3}"
