#!/usr/bin/env bash
# The ROS example (examples/ros/grasp_client.py) against the demo's planner: roslaunch
# launch/demo.launch rviz:=false (the mug played at 1 Hz into the nodelet) with its own master on
# a free port, then the client on the demo's cloud topic; passes when it prints 3 grasps.
#   test/ros_example_client.sh BUILD_DIR
set -euo pipefail
cd "$(dirname "$0")/.."
build=$(cd "${1:-build}" && pwd)
export ROS_HOME="$build/ros_home" ROS_IP=127.0.0.1
mkdir -p "$ROS_HOME"
export ROS_PACKAGE_PATH="$PWD" CMAKE_PREFIX_PATH="$build/devel${CMAKE_PREFIX_PATH:+:$CMAKE_PREFIX_PATH}"
export PYTHONPATH="$build/devel/lib/python3/dist-packages${PYTHONPATH:+:$PYTHONPATH}"
port=$((20000 + RANDOM % 20000))
export ROS_MASTER_URI="http://127.0.0.1:$port"
launch=
stop() {
  if [ -n "$launch" ]; then
    kill -INT "$launch" 2>/dev/null || true
    # roslaunch stops its nodes and its master on SIGINT; after 15 s, what is left is killed.
    for _ in $(seq 30); do kill -0 "$launch" 2>/dev/null || break; sleep 0.5; done
    kill -KILL "$launch" 2>/dev/null || true
    pkill -f "rosmaster --core -p $port " 2>/dev/null || true
  fi
}
trap stop EXIT
# roslaunch starts its own master on the port (a separate rosmaster's getParam hung here).
roslaunch -p "$port" launch/demo.launch rviz:=false \
  time_limit:="${FCGRASP_ROSTEST_TIME_LIMIT:-2.0}" >"$ROS_HOME/ros_example_launch.log" 2>&1 &
launch=$!
online=0
for _ in $(seq 60); do
  if /usr/bin/python3 -c 'import rosgraph, sys; sys.exit(not rosgraph.is_master_online())'; then
    online=1
    break
  fi
  sleep 0.5
done
if [ "$online" != 1 ]; then
  echo "ros_example_client: no master on port $port after 30 s"
  tail -20 "$ROS_HOME/ros_example_launch.log"
  exit 1
fi
out=$(/usr/bin/python3 examples/ros/grasp_client.py cloud:=/sample_cloud/output _grasps:=3 \
  _timeout:=60) || { rc=$?; echo "$out"; tail -20 "$ROS_HOME/ros_example_launch.log"; exit $rc; }
echo "$out"
grep -q "^3 grasps on" <<<"$out"
