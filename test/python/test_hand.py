"""fcgrasp.Hand and plan(..., hand=...): the reference hand's grasps as arrays, checked with the
hand's own forward kinematics (each tip sphere's centre at p + r n, and 2 cm further back at the
pre-grasp), its joint limits, one finger per contact; bad URDFs and options are ValueErrors."""
import os

import numpy as np
import pytest

import fcgrasp

# CTest registers this file only with the hand library (test/CMakeLists.txt); run by hand
# against a build without it, it says so rather than failing on the missing class.
if not isinstance(fcgrasp.Hand, type):
    pytest.skip("this build of fcgrasp has no hand library", allow_module_level=True)


@pytest.fixture(scope="module")
def hand():
    return fcgrasp.Hand(os.path.join(os.environ["FCGRASP_SOURCE_DIR"], "data/hands/allegro_left.urdf"))


def rotation(xyzw):
    x, y, z, w = xyzw
    return np.array([[1 - 2 * (y * y + z * z), 2 * (x * y - z * w), 2 * (x * z + y * w)],
                     [2 * (x * y + z * w), 1 - 2 * (x * x + z * z), 2 * (y * z - x * w)],
                     [2 * (x * z - y * w), 2 * (y * z + x * w), 1 - 2 * (x * x + y * y)]])


def test_the_reference_hand(hand):
    assert hand.fingers == 4
    assert hand.tips == ["link_3_tip", "link_7_tip", "link_11_tip", "link_15_tip"]
    assert len(hand.joint_names) == 16 and hand.lower.shape == (16,) and hand.upper.shape == (16,)
    assert np.all(hand.lower < hand.upper)
    assert hand.tip_centres(0.5 * (hand.lower + hand.upper)).shape == (4, 3)


@pytest.fixture(scope="module")
def free_grasp(hand):
    """One grasp on the box, free-floating (the sphere's took 5 s here and 250 s in CI's
    instrumented build, most of it in palms whose reach holds no force-closure set), with a
    generous limit: the instrumented build places some 30 times slower. Planned once for the
    tests below."""
    points, normals = fcgrasp.builtin_object("box")
    return fcgrasp.plan(points, normals, hand=hand, grasps=1, seed=3, time_limit=300)


def test_grasps_the_hand_reaches_touch_every_contact(hand, free_grasp):
    points, normals = fcgrasp.builtin_object("box")
    r = free_grasp
    assert len(r) == 1, r.message
    assert "the hand reached 1 of the" in r.hand_summary
    assert r.palm_pose.shape == (1, 7)
    assert r.hand_joints.shape == (1, 16) and r.pre_grasp_joints.shape == (1, 16)
    assert r.finger_contacts.shape == (1, 4)
    for g in range(1):
        position, xyzw = r.palm_pose[g, :3], r.palm_pose[g, 3:]
        assert abs(np.linalg.norm(xyzw) - 1) < 1e-9
        palm = rotation(xyzw)
        assert sorted(r.finger_contacts[g]) == [0, 1, 2, 3]
        for joints in (r.hand_joints[g], r.pre_grasp_joints[g]):
            assert np.all(joints >= hand.lower - 1e-12) and np.all(joints <= hand.upper + 1e-12)
        closed = hand.tip_centres(r.hand_joints[g]) @ palm.T + position
        opened = hand.tip_centres(r.pre_grasp_joints[g]) @ palm.T + position
        for f in range(4):
            i = r.contacts[g, r.finger_contacts[g, f]]
            radius = hand.tip_radii[f]
            assert np.linalg.norm(closed[f] - (points[i] + radius * normals[i])) <= 1e-3 + 1e-9
            assert np.linalg.norm(opened[f] - (points[i] + (radius + 0.02) * normals[i])) <= 1e-3 + 1e-9


def test_without_a_hand_the_hand_arrays_are_empty():
    points, normals = fcgrasp.builtin_object("sphere")
    r = fcgrasp.plan(points, normals)
    assert r.palm_pose.shape == (0, 7) and r.hand_summary == ""


def test_bad_urdfs_and_options_are_value_errors(hand, tmp_path):
    with pytest.raises(ValueError, match="cannot read"):
        fcgrasp.Hand(str(tmp_path / "missing.urdf"))
    with pytest.raises(ValueError, match="fingertip"):
        fcgrasp.Hand("<robot name='one'><link name='palm'/></robot>")
    with pytest.raises(ValueError, match="no_such_link"):
        fcgrasp.Hand(os.path.join(os.environ["FCGRASP_SOURCE_DIR"], "data/hands/allegro_left.urdf"),
                     tips=["no_such_link", "b", "c", "d"])
    points, normals = fcgrasp.builtin_object("sphere")
    with pytest.raises(ValueError, match="5 but the hand"):
        fcgrasp.plan(points, normals, hand=hand, fingers=5)
    with pytest.raises(ValueError, match="hand_clearance"):
        fcgrasp.plan(points, normals, hand=hand, hand_clearance=-1.0)
    with pytest.raises(ValueError, match="16 joint values"):
        hand.tip_centres(np.zeros(3))


def test_the_table_and_the_obstacles_are_kept_clear(hand, free_grasp):
    # A table between the box and the free grasp's palm, and an obstacle point at that palm:
    # either way the same search must not return that grasp, and with the table a grasp it
    # returns has its palm above the plane. (The instrumented build, some 30 times slower, may
    # find none within the limit.)
    points, normals = fcgrasp.builtin_object("box")
    assert len(free_grasp) == 1, free_grasp.message
    palm = free_grasp.palm_pose[0, :3]
    toward = palm / np.linalg.norm(palm)
    # n . x + d = 0 halfway between the box's furthest point towards the palm and the palm.
    n, d = -toward, 0.5 * (np.max(points @ toward) + palm @ toward)
    assert np.all(points @ n + d > 0) and palm @ n + d < 0
    for kw in ({"table": (*n, d)}, {"obstacles": np.vstack([points, palm[None, :]])}):
        r = fcgrasp.plan(points, normals, hand=hand, grasps=1, seed=3, time_limit=30, **kw)
        assert len(r) <= 1
        if len(r):
            assert sorted(r.contacts[0]) != sorted(free_grasp.contacts[0]), kw
            assert np.linalg.norm(r.palm_pose[0, :3] - palm) > 0.01, kw
            if "table" in kw:
                assert r.palm_pose[0, :3] @ n + d > 0


def test_load_reports_the_table_and_the_object_at_full_resolution(tmp_path):
    # A 3 cm ball resting on a 20 cm table, seen from above.
    rng = np.random.default_rng(1)
    grid = np.linspace(-0.1, 0.1, 101)
    table = np.array([[x, y, 0.0] for x in grid for y in grid])
    v = rng.normal(size=(4000, 3))
    ball = v / np.linalg.norm(v, axis=1)[:, None] * 0.03 + [0, 0, 0.031]
    scene = tmp_path / "scene.xyz"
    np.savetxt(scene, np.vstack([table, ball[ball[:, 2] > 0.002]]))
    points, normals, report = fcgrasp.load(str(scene), remove_plane=True, cluster="largest",
                                           complete="none", viewpoint=(0, 0, 1),
                                           full_object=True)
    plane = report["table"]
    assert plane.shape == (4,) and abs(np.linalg.norm(plane[:3]) - 1) < 1e-9
    assert abs(plane[2]) > 0.999 and abs(plane[3]) < 1e-3  # z = 0
    assert np.all(points @ plane[:3] + plane[3] > 0)  # the object above its table
    full = report["full_object"]
    assert full.shape[1] == 3 and len(full) > len(points)  # not downsampled to 3000
    _, _, mesh = fcgrasp.load(os.path.join(os.environ["FCGRASP_SOURCE_DIR"], "data/025_mug.ply"))
    assert mesh["table"] is None and "full_object" not in mesh


def test_the_loaded_object_gives_the_hand_its_table_and_full_object(hand, tmp_path):
    # A 6 x 6 x 8 cm box standing on a 24 cm table, sampled all round: plan(obj, hand=) keeps
    # the hand above the loaded object's table and clear of its full resolution, as the
    # explicit keywords do. (Seed 3 reaches its grasp within a few palms.)
    rng = np.random.default_rng(1)
    grid = np.linspace(-0.12, 0.12, 121)
    table = np.array([[x, y, 0.0] for x in grid for y in grid])
    u, v = rng.uniform(-1, 1, size=(2, 6000))
    face = rng.integers(0, 5, size=6000)
    up = (v + 1) / 2 * 0.08
    box = np.select([face[:, None] == k for k in range(5)],
                    [np.c_[0.03 * u, 0.03 * v, np.full(6000, 0.08)], np.c_[np.full(6000, 0.03), 0.03 * u, up],
                     np.c_[np.full(6000, -0.03), 0.03 * u, up], np.c_[0.03 * u, np.full(6000, 0.03), up],
                     np.c_[0.03 * u, np.full(6000, -0.03), up]])
    scene = tmp_path / "standing_box.xyz"
    np.savetxt(scene, np.vstack([table, box[box[:, 2] > 0.003]]))
    obj = fcgrasp.load(str(scene), remove_plane=True, cluster="largest", complete="none",
                       full_object=True)
    assert obj.table is not None and obj.full_object is not None
    reached = fcgrasp.plan(obj, hand=hand, grasps=1, seed=3, time_limit=60)
    points, normals, report = obj
    explicit = fcgrasp.plan(points, normals, hand=hand, grasps=1, seed=3, time_limit=60,
                            table=report["table"], obstacles=report["full_object"],
                            torque_reference=report["torque_reference"],
                            torque_scale=report["torque_scale"],
                            normal_error_deg=report["normal_error_deg"],
                            orientation_confidence=report["orientation_confidence"],
                            observed=report["observed"])
    assert len(reached) == 1, reached.message
    assert np.array_equal(reached.contacts, explicit.contacts)
    assert np.array_equal(reached.palm_pose, explicit.palm_pose)
    # Without its table, the same search is another: the hand may go below the plane.
    free = fcgrasp.plan(points, normals, hand=hand, grasps=1, seed=3, time_limit=60,
                        torque_reference=report["torque_reference"],
                        torque_scale=report["torque_scale"],
                        normal_error_deg=report["normal_error_deg"],
                        orientation_confidence=report["orientation_confidence"])
    assert not np.array_equal(free.palm_pose, reached.palm_pose)


def test_table_and_obstacles_need_a_hand_and_a_plane(hand):
    points, normals = fcgrasp.builtin_object("sphere")
    with pytest.raises(ValueError, match="table: only with hand="):
        fcgrasp.plan(points, normals, table=(0, 0, 1, 0))
    with pytest.raises(ValueError, match="obstacles: only with hand="):
        fcgrasp.plan(points, normals, obstacles=points)
    with pytest.raises(ValueError, match="unit normal"):
        fcgrasp.plan(points, normals, hand=hand, table=(0, 0, 2, 0))
    with pytest.raises(ValueError, match="4 numbers"):
        fcgrasp.plan(points, normals, hand=hand, table=(0, 0, 1))
    with pytest.raises(ValueError, match="obstacles"):
        fcgrasp.plan(points, normals, hand=hand, obstacles=np.full((3, 3), np.nan))
