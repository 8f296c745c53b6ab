#!/usr/bin/env bash
# fcgrasp's one entry point for set-up: installs the Debian packages that are missing, configures
# and builds, then runs what was asked.
#   ./dev.sh demo   plan 4-finger grasps on a real object (the YCB mug in data/) and show them
#   ./dev.sh test   run the whole test suite (CI runs this through .ci/run): the normal build's
#                   tests, the same suite built with ASan + UBSan in build-asan/, and a short
#                   fuzz run (fuzz/run.sh, FCGRASP_FUZZ_SECONDS per target, default 30);
#                   FCGRASP_HARDENING=0 runs the normal build's tests alone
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
  libdynamic-reconfigure-config-init-mutex-dev python3-dynamic-reconfigure
  # clang's libFuzzer and sanitizer runtimes: the fuzzers (fuzz/run.sh).
  clang libclang-rt-14-dev)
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
    start=$SECONDS
    ctest --test-dir "$build" --output-on-failure -j2
    echo "dev.sh: tests of $build/ passed in $((SECONDS - start)) s"
    [ "${FCGRASP_HARDENING:-1}" = 0 ] && exit 0
    # The same suite under AddressSanitizer + UndefinedBehaviorSanitizer (gcc, FCGRASP_SANITIZE):
    # -O2 without NDEBUG, so Eigen's and CGAL's assertions check indices and preconditions too.
    # The rostests preload the ASan runtime (ros/CMakeLists.txt says why); catkin_make_test is
    # not registered there (it builds an uninstrumented copy of its own).
    start=$SECONDS
    asan=${FCGRASP_ASAN_BUILD_DIR:-build-asan}
    export ROS_HOME="$PWD/$asan/ros_home"
    cmake -S . -B "$asan" -G Ninja -DCMAKE_BUILD_TYPE=None -DCMAKE_C_FLAGS="-O2 -g1" \
      -DCMAKE_CXX_FLAGS="-O2 -g1" -DFCGRASP_SANITIZE=ON -DFCGRASP_WERROR="$werror" \
      -DPYTHON_EXECUTABLE=/usr/bin/python3 -DPython3_EXECUTABLE=/usr/bin/python3 >/dev/null
    cmake --build "$asan" -j2
    echo "dev.sh: sanitizer build in $((SECONDS - start)) s"
    start=$SECONDS
    UBSAN_OPTIONS=print_stacktrace=1 ctest --test-dir "$asan" --output-on-failure -j2
    echo "dev.sh: tests of $asan/ (ASan + UBSan) passed in $((SECONDS - start)) s"
    # A short run of every fuzz target (clang, build-fuzz/); any crash fails.
    start=$SECONDS
    fuzz/run.sh "${FCGRASP_FUZZ_SECONDS:-30}"
    echo "dev.sh: fuzz run (build and ${FCGRASP_FUZZ_SECONDS:-30} s per target) in $((SECONDS - start)) s"
    ;;
esac
