#!/usr/bin/python3
"""package.xml parses and validates as a catkin package and matches the CMake project version."""
import sys

from catkin_pkg.package import parse_package

package = parse_package(sys.argv[1])  # raises InvalidPackage on any error
package.validate()
assert package.name == "fcgrasp", package.name
assert package.version == sys.argv[2], (package.version, sys.argv[2])
deps = {d.name for d in package.build_depends + package.build_export_depends + package.test_depends}
for needed in ("eigen", "gtest", "roscpp", "nodelet", "pluginlib", "sensor_msgs",
               "visualization_msgs", "message_generation", "rostest", "urdfdom",
               "liborocos-kdl-dev", "libfcl-dev"):
    assert needed in deps, f"package.xml does not declare {needed}"
print(f"package.xml: {package.name} {package.version}, format {package.package_format}, valid")
