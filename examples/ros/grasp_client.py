#!/usr/bin/env python3
"""A client of the fcgrasp nodelet: takes one cloud from a topic, asks the planner's service for
grasps on it, and prints them.

    roslaunch launch/planner.launch input:=/camera/depth/points     # the planner, in a manager
    python3 examples/ros/grasp_client.py cloud:=/camera/depth/points _grasps:=5

The service is /planner/plan (fcgrasp/PlanForceClosureGrasps); the same answer is also
published on /planner/grasps (fcgrasp/ForceClosureGraspArray) for every cloud on the planner's
input, with RViz markers on /planner/markers. Exit status 0 when grasps came back, 1 when the
planner found none (its message says why), 2 when no cloud or no service came within ~timeout
seconds (default 30). CI runs it against demo.launch (test/ros_example_client.sh).
"""
import sys

import rospy
from fcgrasp.msg import ForceClosureGraspArray
from fcgrasp.srv import PlanForceClosureGrasps
from sensor_msgs.msg import PointCloud2


def main():
    rospy.init_node("grasp_client", anonymous=True)
    timeout = rospy.get_param("~timeout", 30.0)
    grasps = rospy.get_param("~grasps", 5)
    try:
        cloud = rospy.wait_for_message("cloud", PointCloud2, timeout=timeout)
        rospy.wait_for_service("/planner/plan", timeout=timeout)
    except rospy.ROSException as e:
        print(f"grasp_client: {e}", file=sys.stderr)
        return 2
    plan = rospy.ServiceProxy("/planner/plan", PlanForceClosureGrasps)
    try:
        # Zero fields keep the planner's own parameters (~fingers, ~mu, ~time_limit); seed -1 too.
        answer = plan(cloud=cloud, fingers=0, mu=0.0, grasps=grasps, seed=-1, time_limit=0.0).result
    except rospy.ServiceException as e:
        print(f"grasp_client: the service call failed: {e}", file=sys.stderr)
        return 2
    print(f"{len(answer.grasps)} grasps on {answer.points} points in {answer.planning_time:.3f} s "
          f"(completion: {answer.completion}): {answer.message}")
    for g, grasp in enumerate(answer.grasps):
        where = ", ".join(f"({c.position.x:.3f}, {c.position.y:.3f}, {c.position.z:.3f})"
                          for c in grasp.contacts)
        print(f"  grasp {g + 1} in {answer.header.frame_id}: {where}; withstands "
              f"{grasp.normal_tolerance_deg:.1f} deg of normal error, needs mu >= {grasp.min_mu:.3f}")
        if grasp.has_hand:
            p = grasp.palm_pose.position
            print(f"    palm ({grasp.hand_root_link}) at ({p.x:.3f}, {p.y:.3f}, {p.z:.3f})")
    if answer.status == ForceClosureGraspArray.BAD_INPUT:
        return 2
    return 0 if answer.grasps else 1


if __name__ == "__main__":
    sys.exit(main())
