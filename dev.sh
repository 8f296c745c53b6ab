#!/usr/bin/env bash
# fcgrasp's one entry point for set-up: installs the Debian packages that are missing, configures
# and builds (all but docs), then runs what was asked.
#   ./dev.sh demo   plan 4-finger grasps on a real object (the YCB mug in data/) and show them;
#                   installs and builds only what the tool needs
#   ./dev.sh test   run the whole test suite (CI runs this through .ci/run): the normal build's
#                   tests, then the same suite in the one instrumented build (build-asan/: clang,
#                   ASan + UBSan, libFuzzer coverage), then a short run of every fuzz target from
#                   that build (fuzz/run.sh, FCGRASP_FUZZ_SECONDS per target, default 30);
#                   FCGRASP_HARDENING=0 runs the normal build's tests alone. It prints each stage's
#                   time at the end.
#   ./dev.sh build  only set up and build
#   ./dev.sh docs   the API reference of the public headers (Doxyfile) into build/docs/html, with
#                   the api_reference test's check: any Doxygen warning, an undocumented public
#                   name among them, fails it. Installs the packages; configures and builds nothing
#   ./dev.sh bench [--quick]  every figure the README quotes, measured again in one run
#                   (bench/figures.py: the paper, front-end, single-view, Python and latency
#                   benches and the whole-process timings; about 15 minutes) into docs/figures.md;
#                   --quick (about 2 minutes, rough figures) writes build/figures/figures.md
# ccache (installed with the rest) caches every compilation when it is there: a rerun on the same
# machine, from any clone, recompiles only what changed. FCGRASP_CCACHE=0 turns it off.
set -euo pipefail
cd "$(dirname "$0")"

what=${1:-demo}
case "$what" in demo | test | build | docs | bench) ;; *)
  echo "usage: ./dev.sh demo|test|build|docs|bench [--quick]" >&2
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
  # The rospy client of examples/ros (its messages' Python modules).
  python3-rospy python3-geometry-msgs python3-sensor-msgs
  libdynamic-reconfigure-config-init-mutex-dev python3-dynamic-reconfigure
  # tf2: the nodelet's views merged in ~fixed_frame.
  libtf2-ros-dev libtf2-eigen-dev
  # The plan and check JSON, and the tool's option parser.
  nlohmann-json3-dev libcli11-dev
  # Google Highway: the candidate kernels' run-time SIMD dispatch.
  libhwy-dev
  # The Python module, its tests and its benchmark against scipy's qhull.
  pybind11-dev python3-dev python3-numpy python3-pytest python3-scipy
  # clang's libFuzzer and sanitizer runtimes: the instrumented build and the fuzzers.
  clang libclang-rt-14-dev
  # Compiler cache: reruns on the same machine recompile only what changed.
  ccache
  # The hand library (hand/): URDF parsing, kinematic chains and collision tests.
  liburdfdom-dev liborocos-kdl-dev libfcl-dev
  # The API reference (Doxyfile): ./dev.sh docs and the api_reference test.
  doxygen)
# What the demo runs, the tool and its point-cloud plugin without the hand library and the
# benchmarks, needs only these (and only those targets are built for it): a fresh machine's demo
# took 9 min 21 s with every package above and every target, the tests' included. ./dev.sh test
# and build install and build the rest.
demo_packages=(cmake g++ ninja-build libeigen3-dev libcgal-dev libgmp-dev libmpfr-dev
  libqhull-dev libpcl-dev nlohmann-json3-dev libcli11-dev libhwy-dev ccache)
case "$what" in
  demo) packages=("${demo_packages[@]}") ;;
  docs) packages=(doxygen python3) ;;
esac
# Each stage's time, printed at the end (and when a stage fails, up to it).
stages=()
stage_start=$SECONDS
stage() {
  stages+=("$(printf '%-20s %5d s' "$1" $((SECONDS - stage_start)))")
  stage_start=$SECONDS
}
report() {
  [[ "$what" = test || "$what" = demo ]] && ((${#stages[@]})) || return 0
  echo "dev.sh: stage times"
  printf '  %s\n' "${stages[@]}"
  printf '  %-20s %5d s\n' total "$SECONDS"
}
trap report EXIT

missing=()
for p in "${packages[@]}"; do
  dpkg-query -W -f='${Status}' "$p" 2>/dev/null | grep -q "install ok installed" || missing+=("$p")
done
if ((${#missing[@]})); then
  echo "dev.sh: installing Debian packages: ${missing[*]}"
  sudo=""
  [ "$(id -u)" -eq 0 ] || sudo=sudo
  $sudo apt-get update -qq
  # dpkg's unsafe-io skips its fsync per file: on a fresh Debian 12 the demo's 739 packages
  # (620 MB, fetched in 39 s) took 151 s to install with it, against 185 s without.
  DEBIAN_FRONTEND=noninteractive $sudo apt-get install -y -qq --no-install-recommends \
    -o Dpkg::Options::=--force-unsafe-io "${missing[@]}"
fi
stage apt

build=${FCGRASP_BUILD_DIR:-build}
# The API reference needs Doxygen alone, not the build: the api_reference test's script runs it
# on the Doxyfile with $build/docs as the output directory.
if [ "$what" = docs ]; then
  mkdir -p "$build"
  /usr/bin/python3 test/api_reference_test.py doxygen . "$build/docs"
  exit 0
fi

launcher=()
if [ "${FCGRASP_CCACHE:-1}" != 0 ] && command -v ccache >/dev/null; then
  launcher=(-DCMAKE_C_COMPILER_LAUNCHER=ccache -DCMAKE_CXX_COMPILER_LAUNCHER=ccache)
  # Paths under the checkout are hashed relative to it, so another clone hits the same entries;
  # the instrumented build's line tables then name the first clone's paths, which is harmless.
  export CCACHE_BASEDIR="$PWD" CCACHE_NOHASHDIR=1
else
  # An earlier configure's launcher stays in the cache unless it is cleared.
  launcher=(-UCMAKE_C_COMPILER_LAUNCHER -UCMAKE_CXX_COMPILER_LAUNCHER)
fi

werror=OFF
[ "${CI:-}" = "true" ] && werror=ON
# Debian's ROS Python is /usr/bin/python3 (a pyenv python3 on PATH lacks its modules); ROS logs
# and caches go into the build tree.
export ROS_HOME="$PWD/$build/ros_home"
# The demo configures without the tests (their GoogleTest is not installed for it), the hand
# library and the benchmarks, and builds the tool alone, which brings its plugin; the other verbs
# configure and build everything.
tests=ON
targets=()
if [ "$what" = demo ]; then
  tests=OFF
  targets=(--target fcgrasp)
fi
cmake -S . -B "$build" -G Ninja -DCMAKE_BUILD_TYPE=Release -DFCGRASP_WERROR="$werror" \
  -DFCGRASP_BUILD_TESTS="$tests" -DFCGRASP_BUILD_HAND="$tests" -DFCGRASP_BUILD_BENCH="$tests" \
  "${launcher[@]}" -DPYTHON_EXECUTABLE=/usr/bin/python3 \
  -DPython3_EXECUTABLE=/usr/bin/python3 >/dev/null
stage configure
cmake --build "$build" -j2 "${targets[@]}"
stage build

case "$what" in
  demo)
    # A real object: the YCB mug (data/025_mug.ply, CC BY 4.0, see data/PROVENANCE.txt).
    "$build/bin/fcgrasp" plan data/025_mug.ply --grasps 5 --verify --json "$build/mug_plan.json" \
      --svg "$build/mug_grasps.svg" --export-ply "$build/mug_grasps.ply"
    echo "--- first grasp of $build/mug_plan.json ---"
    sed -n '/"grasps"/,/"test"/p' "$build/mug_plan.json"
    ;;
  bench)
    /usr/bin/python3 bench/figures.py --build "$build" "${@:2}"
    ;;
  test)
    ctest --test-dir "$build" --output-on-failure -j2
    stage tests
    [ "${FCGRASP_HARDENING:-1}" = 0 ] && exit 0
    # The one instrumented build (cmake/instrumented.cmake: clang, ASan + UBSan, assertions on,
    # libFuzzer coverage): the same suite, then the fuzz targets linked from the same objects.
    # The rostests preload the ASan runtime (ros/CMakeLists.txt says why); catkin_make_test is
    # not registered there (it builds an uninstrumented copy of its own).
    asan=${FCGRASP_ASAN_BUILD_DIR:-build-asan}
    export ROS_HOME="$PWD/$asan/ros_home"
    cmake -S . -B "$asan" -G Ninja -C cmake/instrumented.cmake -DFCGRASP_WERROR="$werror" \
      "${launcher[@]}" -DPYTHON_EXECUTABLE=/usr/bin/python3 \
      -DPython3_EXECUTABLE=/usr/bin/python3 >/dev/null
    cmake --build "$asan" -j2
    stage "instrumented build"
    UBSAN_OPTIONS=print_stacktrace=1 ctest --test-dir "$asan" --output-on-failure -j2
    stage "instrumented tests"
    # A short run of every fuzz target, two at a time; any crash fails.
    FCGRASP_FUZZ_BUILD_DIR="$asan" fuzz/run.sh "${FCGRASP_FUZZ_SECONDS:-30}"
    stage fuzz
    ;;
esac
