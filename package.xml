<?xml version="1.0"?>
<package format="3">
  <name>fcgrasp</name>
  <version>0.1.0</version>
  <description>
    Robust n-finger (n &gt;= 4) force-closure grasps of 3D objects: the sufficient test, basis
    quality and synthesis loop of El-Khoury and Sahbani, a PCL front end, a command-line tool and
    a ROS 1 nodelet that plans grasps for sensor_msgs/PointCloud2.
  </description>
  <maintainer email="maintainers@fcgrasp.org">fcgrasp maintainers</maintainer>
  <license>BSD-3-Clause</license>

  <buildtool_depend>catkin</buildtool_depend>
  <buildtool_depend>cmake</buildtool_depend>

  <depend>eigen</depend>
  <depend>libpcl-all-dev</depend>
  <depend>cgal</depend>
  <depend>gmp</depend>
  <depend>mpfr</depend>
  <depend>qhull</depend>
  <depend>roscpp</depend>
  <depend>nodelet</depend>
  <depend>pluginlib</depend>
  <depend>sensor_msgs</depend>
  <depend>geometry_msgs</depend>
  <depend>std_msgs</depend>
  <depend>visualization_msgs</depend>
  <depend>dynamic_reconfigure</depend>
  <!-- ~fixed_frame: clouds moved into one frame and merged (ros/src/view_merging.cc) -->
  <depend>tf2_ros</depend>
  <depend>tf2_eigen</depend>
  <build_depend>message_generation</build_depend>
  <exec_depend>message_runtime</exec_depend>
  <exec_depend>rviz</exec_depend>

  <!-- the hand library (hand/: ~hand_description): URDF parsing, kinematic chains, collisions -->
  <depend>urdfdom</depend>
  <depend>liborocos-kdl-dev</depend>
  <depend>libfcl-dev</depend>
  <!-- Google Highway: the core's candidate kernels (run-time SIMD dispatch) -->
  <depend>libhwy-dev</depend>
  <!-- the fcgrasp tool's JSON and its option parser (FCGRASP_BUILD_TOOLS) -->
  <build_depend>nlohmann-json-dev</build_depend>
  <build_depend>libcli11-dev</build_depend>
  <test_depend>gtest</test_depend>
  <test_depend>rostest</test_depend>
  <test_depend>python3-catkin-pkg</test_depend>
  <!-- the Python module (FCGRASP_BUILD_PYTHON), its tests and its benchmark -->
  <build_depend>pybind11-dev</build_depend>
  <build_depend>python3-dev</build_depend>
  <test_depend>python3-numpy</test_depend>
  <test_depend>python3-pytest</test_depend>
  <test_depend>python3-scipy</test_depend>

  <export>
    <nodelet plugin="${prefix}/ros/nodelet_plugins.xml"/>
  </export>
</package>
