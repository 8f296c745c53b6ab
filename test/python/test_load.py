"""fcgrasp.load prepares a file as `fcgrasp plan FILE` does."""
import os

import numpy as np
import pytest

import fcgrasp
from conftest import read_json

# ../shared/data beside the checkout (tests that read it skip without it).
SHARED_DATA = os.path.join(os.environ.get("FCGRASP_SOURCE_DIR", "."), "..", "shared", "data")


def test_the_mug_as_the_tool_prepares_it(mug_path):
    points, normals, report = fcgrasp.load(mug_path)
    assert points.shape == normals.shape == (report["output_points"], 3)
    assert points.dtype == np.float64 and points.flags["C_CONTIGUOUS"]
    assert np.allclose(np.linalg.norm(normals, axis=1), 1.0)
    assert report["normals"] == "faces" and not report["single_view"]
    assert report["input_points"] >= report["object_points"] >= report["output_points"] > 1000
    assert report["source_index"].shape == (len(points),)
    assert report["torque_scale"] > 0 and report["torque_reference"].shape == (3,)
    # Each front-end step's time, in the order they ran, within the whole.
    assert list(report["stage_ms"]) == ["finite", "face_normals", "crop", "downsampling"]
    assert 0 <= sum(report["stage_ms"].values()) <= report["total_ms"]


def test_front_end_options_take_effect(mug_path):
    full, _, full_report = fcgrasp.load(mug_path, points=0)
    few, _, few_report = fcgrasp.load(mug_path, points=500)
    assert len(full) == full_report["object_points"] > len(few)
    assert 300 < len(few) < 800
    centre = full_report["torque_reference"]
    ball, _, ball_report = fcgrasp.load(mug_path, crop_sphere=(centre, 0.04), points=0)
    assert np.all(np.linalg.norm(ball - centre, axis=1) <= 0.04 + 1e-12)
    # Cropping does not move the torque frame (DESIGN.md): grasps of a region stay comparable.
    assert np.array_equal(ball_report["torque_reference"], centre)
    sampled, _, sampled_report = fcgrasp.load(mug_path, mesh_samples=4000, points=0, seed=3)
    again, _, _ = fcgrasp.load(mug_path, mesh_samples=4000, points=0, seed=3)
    assert sampled_report["normals"] == "samples" and np.array_equal(sampled, again)


def test_estimated_normals_of_a_point_cloud(tmp_path):
    # A sphere written as bare points: the front end estimates and orients the normals outward.
    rng = np.random.default_rng(2)
    p = rng.normal(size=(3000, 3))
    p /= np.linalg.norm(p, axis=1)[:, None]
    path = tmp_path / "ball.xyz"
    np.savetxt(path, 0.05 * p)
    points, normals, report = fcgrasp.load(path, points=0)
    assert report["normals"].startswith("estimated")
    radial = points / np.linalg.norm(points, axis=1)[:, None]
    assert np.mean(np.einsum("ij,ij->i", radial, normals) > 0.95) > 0.97
    result = fcgrasp.plan(points, normals, grasps=3, torque_reference=report["torque_reference"],
                          torque_scale=report["torque_scale"])
    assert len(result) == 3


def test_the_normals_uncertainty_reaches_plan_as_the_tool_uses_it(tmp_path):
    # A noisy cube as bare points: the report bounds each estimated normal; plan() narrows each
    # contact's cone by its own bound, leaves out the edges, and gives each grasp's figures.
    rng = np.random.default_rng(4)
    face = rng.integers(0, 6, size=20000)
    p = rng.uniform(-0.03, 0.03, size=(20000, 3))
    p[np.arange(20000), face // 2] = np.where(face % 2, 0.03, -0.03)
    p += rng.normal(scale=0.001, size=p.shape)
    path = tmp_path / "cube.xyz"
    np.savetxt(path, p)
    points, normals, report = fcgrasp.load(path)
    error = report["normal_error_deg"]
    assert error.shape == report["orientation_confidence"].shape == (len(points),)
    assert 0 < np.median(error) < 26.57 and np.max(error) >= 26.57  # the edges reach atan(0.5)
    assert 0.0005 < report["noise"] < 0.002
    frame = dict(torque_reference=report["torque_reference"], torque_scale=report["torque_scale"])
    result = fcgrasp.plan(points, normals, grasps=4, normal_error_deg=error,
                          orientation_confidence=report["orientation_confidence"], **frame)
    assert len(result) == 4
    assert result.stats["excluded_normal_error"] == int(np.sum(error >= np.degrees(np.arctan(0.5))))
    assert np.all(error[result.contacts] < 26.57)
    assert np.allclose(result.normal_tolerance_deg,
                       np.degrees(np.arctan(0.5) - np.arctan(result.min_mu)))
    with pytest.raises(ValueError, match="normal_error_deg"):
        fcgrasp.plan(points, normals, normal_error_deg=error[:5], **frame)


def test_a_single_view_completed_and_its_predicted_contacts_flagged():
    scan = os.path.join(SHARED_DATA, "scans", "table_scene_mug_stereo_textured.pcd")
    if not os.path.exists(scan):
        pytest.skip(f"no shared data at {scan}")
    points, normals, report = fcgrasp.load(scan, remove_plane=True, cluster="largest",
                                           complete="auto")
    assert report["completion"] == "symmetry"
    observed = report["observed"]
    assert observed.dtype == np.bool_ and observed.shape == (len(points),)
    assert 0 < np.count_nonzero(~observed) < len(points)
    assert np.all(report["source_index"][~observed] == -1)
    result = fcgrasp.plan(points, normals, grasps=10, torque_reference=report["torque_reference"],
                          torque_scale=report["torque_scale"],
                          normal_error_deg=report["normal_error_deg"],
                          orientation_confidence=report["orientation_confidence"],
                          observed=observed, max_predicted=1, verify=True)
    assert len(result) == 10
    assert result.observed.shape == (10, 4)
    assert np.array_equal(result.observed, observed[result.contacts])
    assert np.all((~result.observed).sum(axis=1) <= 1)
    # The loaded object as it is: its observed flags too.
    obj = fcgrasp.load(scan, remove_plane=True, cluster="largest", complete="auto")
    same = fcgrasp.plan(obj, grasps=10, max_predicted=1, verify=True)
    assert np.array_equal(same.contacts, result.contacts)
    assert np.array_equal(same.observed, result.observed)
    with pytest.raises(ValueError, match="completion needs the up direction"):
        fcgrasp.load(scan, complete="auto")


def test_the_loaded_object_plans_as_the_tool_does(cli, tmp_path, mug_path):
    # plan(load(FILE)) is `fcgrasp plan FILE`: the report's frame and normal bounds, unasked.
    out = tmp_path / "plan.json"
    rc, _, err = cli("plan", mug_path, "--grasps", "5", "--seed", "4", "--json", out)
    assert rc == 0, err
    obj = fcgrasp.load(mug_path)
    assert isinstance(obj, fcgrasp.LoadedObject)
    result = fcgrasp.plan(obj, grasps=5, seed=4)
    doc = read_json(out)
    assert result.contacts.tolist() == [[c["index"] for c in g["contacts"]] for g in doc["grasps"]]
    assert np.array_equal(result.torque_reference, doc["torque_reference"])
    assert result.torque_scale == doc["torque_scale"]
    # The same as the explicit keywords, which stay for arrays from elsewhere.
    points, normals, report = obj  # the tuple it used to be
    explicit = fcgrasp.plan(points, normals, grasps=5, seed=4,
                            torque_reference=report["torque_reference"],
                            torque_scale=report["torque_scale"],
                            normal_error_deg=report["normal_error_deg"],
                            orientation_confidence=report["orientation_confidence"],
                            observed=report["observed"])
    assert np.array_equal(result.contacts, explicit.contacts)
    assert np.array_equal(result.normal_tolerance_deg, explicit.normal_tolerance_deg)
    assert len(obj) == 3 and obj[0] is obj.points and obj[-1] is obj.report
    for key in ("torque_reference", "torque_scale", "normal_error_deg", "orientation_confidence",
                "observed", "table"):
        assert getattr(obj, key) is report[key], key
    assert obj.full_object is None
    # check(obj, contacts) checks in the same frame as plan(obj).
    verdicts = fcgrasp.check(obj, result.contacts)
    framed = fcgrasp.check(points, normals, result.contacts,
                           torque_reference=report["torque_reference"],
                           torque_scale=report["torque_scale"])
    assert verdicts.force_closure.all()
    assert np.array_equal(verdicts.epsilon, framed.epsilon)
    assert np.array_equal(fcgrasp.check(obj, contacts=result.contacts).epsilon, framed.epsilon)
    # A keyword passed explicitly wins over the report's.
    rescaled = fcgrasp.plan(obj, grasps=1, seed=4, torque_scale=2 * report["torque_scale"])
    assert rescaled.torque_scale == 2 * report["torque_scale"]


def test_the_loaded_object_refuses_a_second_set_of_normals(mug_path):
    obj = fcgrasp.load(mug_path)
    with pytest.raises(TypeError, match="carries its own normals"):
        fcgrasp.plan(obj, obj.normals)
    with pytest.raises(TypeError, match="normals missing"):
        fcgrasp.plan(obj.points)
    with pytest.raises(TypeError, match="contacts missing"):
        fcgrasp.check(obj)
    with pytest.raises(TypeError, match="carries its own normals"):
        fcgrasp.check(obj, obj.normals, [[0, 1, 2, 3]])
    with pytest.raises(IndexError, match="points, normals, report"):
        obj[3]


def test_the_loaded_object_slices_and_pickles_as_its_tuple(mug_path):
    import pickle
    obj = fcgrasp.load(mug_path)
    points, normals = obj[:2]
    assert points is obj.points and normals is obj.normals
    again = pickle.loads(pickle.dumps(obj))
    assert isinstance(again, fcgrasp.LoadedObject)
    assert np.array_equal(again.points, obj.points) and again.torque_scale == obj.torque_scale
    assert np.array_equal(fcgrasp.plan(again, grasps=2).contacts, fcgrasp.plan(obj, grasps=2).contacts)
