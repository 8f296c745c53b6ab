"""fcgrasp: robust n-finger force-closure grasps of 3D objects, on numpy arrays.

El-Khoury & Sahbani, "On Computing Robust N-Finger Force-Closure Grasps of 3D Objects": a
sufficient force-closure test (a 6D wrench basis of the first n-1 fingers, then B^-1 gamma < 0
for the nth, prop. 7), the hypertetrahedron quality of that basis (eq. 4) and a randomised
synthesis loop (section VI); with an exact checker (CGAL) for verdicts and epsilon.

    import fcgrasp
    mug = fcgrasp.load("025_mug.ply")       # a LoadedObject: points, normals, report
    result = fcgrasp.plan(mug, grasps=5)    # as `fcgrasp plan 025_mug.ply --grasps 5`
    print(result.normal_tolerance_deg, result.min_mu)
    verdicts = fcgrasp.check(mug, result.contacts)
    hand = fcgrasp.Hand("data/hands/allegro_left.urdf")
    full = fcgrasp.load("025_mug.ply", full_object=True)   # the hand keeps clear of all of it
    reached = fcgrasp.plan(full, hand=hand, grasps=2)
    print(reached.palm_pose, reached.hand_joints, reached.pre_grasp_joints)
    points, normals, report = mug           # arrays, e.g. for plan(points, normals, ...)
"""
# catkin generates the ROS messages as a Python package of the same name (fcgrasp.msg, .srv,
# .cfg): merge with it when it is on sys.path too, so that both import from one name.
__path__ = __import__("pkgutil").extend_path(__path__, __name__)

from ._fcgrasp import (CheckResult, Hand, LoadedObject, PlanResult, __version__, builtin_object,
                       check, epsilon, is_force_closure, load, plan)

__all__ = ["CheckResult", "Hand", "LoadedObject", "PlanResult", "builtin_object", "check",
           "epsilon", "is_force_closure", "load", "plan", "__version__"]
