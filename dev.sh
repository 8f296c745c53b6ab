#!/usr/bin/env bash
# fcgrasp's one entry point for set-up: installs the Debian packages that are missing, configures
# and builds, then runs what was asked.
#   ./dev.sh demo   plan 4-finger grasps on a real object (the YCB mug in data/) and show them
#   ./dev.sh test   run the whole test suite (CI runs this through .ci/run)
#   ./dev.sh build  only set up and build
set -euo pipefail
cd "$(dirname "$0")"

what=${1:-demo}
case "$what" in demo | test | build) ;; *)
  echo "usage: ./dev.sh demo|test|build" >&2
  exit 2
  ;;
esac

packages=(cmake g++ ninja-build libeigen3-dev libgtest-dev libgmock-dev python3-catkin-pkg
  libcgal-dev libgmp-dev libmpfr-dev libqhull-dev libbenchmark-dev gnuplot-nox libpcl-dev
  # ROS 1 from Debian (ROS1_ON_DEBIAN.md): the nodelet, its messages and rostests.
  ros-core-dev libroscpp-dev libnodeletlib-dev libnodelet-dev libnodeletlib-tools pluginlib-dev
  libsensor-msgs-dev libgeometry-msgs-dev libvisualization-msgs-dev libstd-msgs-dev catkin
  ros-message-generation python3-genmsg python3-gencpp librostest-dev python3-rostest
  python3-rosmaster python3-roslaunch python3-rostopic python3-rosnode rosbash
  libdynamic-reconfigure-config-init-mutex-dev python3-dynamic-reconfigure)
missing=()
for p in "${packages[@]}"; do
  dpkg-query -W -f='${Status}' "$p" 2>/dev/null | grep -q "install ok installed" || missing+=("$p")
done
if ((${#missing[@]})); then
  echo "dev.sh: installing Debian packages: ${missing[*]}"
  sudo=""
  [ "$(id -u)" -eq 0 ] || sudo=sudo
  $sudo apt-get update -qq
  DEBIAN_FRONTEND=noninteractive $sudo apt-get install -y -qq --no-install-recommends "${missing[@]}"
fi

build=${FCGRASP_BUILD_DIR:-build}
werror=OFF
[ "${CI:-}" = "true" ] && werror=ON
# Debian's ROS Python is /usr/bin/python3 (a pyenv python3 on PATH lacks its modules); ROS logs
# and caches go into the build tree.
export ROS_HOME="$PWD/$build/ros_home"
cmake -S . -B "$build" -G Ninja -DCMAKE_BUILD_TYPE=Release -DFCGRASP_WERROR="$werror" \
  -DPYTHON_EXECUTABLE=/usr/bin/python3 -DPython3_EXECUTABLE=/usr/bin/python3 >/dev/null
cmake --build "$build" -j2

case "$what" in
  demo)
    # A real object: the YCB mug (data/025_mug.ply, CC BY 4.0, see data/PROVENANCE.txt).
    "$build/bin/fcgrasp" plan data/025_mug.ply --grasps 5 --verify --json "$build/mug_plan.json" \
      --svg "$build/mug_grasps.svg" --export-ply "$build/mug_grasps.ply"
    echo "--- first grasp of $build/mug_plan.json ---"
    sed -n '/"grasps"/,/"test"/p' "$build/mug_plan.json"
    ;;
  test)
    ctest --test-dir "$build" --output-on-failure -j2
    ;;
esac
