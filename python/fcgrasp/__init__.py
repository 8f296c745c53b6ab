"""fcgrasp: robust n-finger force-closure grasps of 3D objects, on numpy arrays.

El-Khoury & Sahbani, "On Computing Robust N-Finger Force-Closure Grasps of 3D Objects": a
sufficient force-closure test (a 6D wrench basis of the first n-1 fingers, then B^-1 gamma < 0
for the nth, prop. 7), the hypertetrahedron quality of that basis (eq. 4) and a randomised
synthesis loop (section VI); with an exact checker (CGAL) for verdicts and epsilon.

    import fcgrasp
    points, normals, report = fcgrasp.load("025_mug.ply")
    result = fcgrasp.plan(points, normals, grasps=5, torque_reference=report["torque_reference"],
                          torque_scale=report["torque_scale"],
                          normal_error_deg=report["normal_error_deg"],
                          orientation_confidence=report["orientation_confidence"])
    print(result.normal_tolerance_deg, result.min_mu)
    verdicts = fcgrasp.check(points, normals, result.contacts)
    hand = fcgrasp.Hand("data/hands/allegro_left.urdf")
    reached = fcgrasp.plan(points, normals, hand=hand, grasps=2)
    print(reached.palm_pose, reached.hand_joints, reached.pre_grasp_joints)
"""
# catkin generates the ROS messages as a Python package of the same name (fcgrasp.msg, .srv,
# .cfg): merge with it when it is on sys.path too, so that both import from one name.
__path__ = __import__("pkgutil").extend_path(__path__, __name__)

from ._fcgrasp import (CheckResult, Hand, PlanResult, __version__, builtin_object, check,
                       epsilon, is_force_closure, load, plan)

__all__ = ["CheckResult", "Hand", "PlanResult", "builtin_object", "check", "epsilon",
           "is_force_closure", "load", "plan", "__version__"]
