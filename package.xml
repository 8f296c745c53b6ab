<?xml version="1.0"?>
<package format="3">
  <name>fcgrasp</name>
  <version>0.1.0</version>
  <description>
    Robust n-finger (n &gt;= 4) force-closure grasps of 3D objects: the sufficient test, basis
    quality and synthesis loop of El-Khoury and Sahbani, with a command-line tool.
  </description>
  <maintainer email="maintainers@fcgrasp.org">fcgrasp maintainers</maintainer>
  <license>BSD-3-Clause</license>

  <buildtool_depend>catkin</buildtool_depend>
  <buildtool_depend>cmake</buildtool_depend>

  <depend>eigen</depend>

  <test_depend>gtest</test_depend>
  <test_depend>python3-catkin-pkg</test_depend>

  <export>
    <build_type>cmake</build_type>
  </export>
</package>
