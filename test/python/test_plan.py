"""fcgrasp.plan gives the tool's grasps for the same seed and options, to the bit."""
import os

import numpy as np
import pytest

import fcgrasp
from conftest import read_json

# (object, CLI flags, the same options as keywords)
CASES = [
    ("sphere", [], {}),
    ("sphere", ["--grasps", "6", "--seed", "7", "--verify"], {"grasps": 6, "seed": 7, "verify": True}),
    ("box", ["--fingers", "5", "--mu", "0.4", "--edges", "4", "--grasps", "4", "--seed", "3"],
     {"fingers": 5, "mu": 0.4, "edges": 4, "grasps": 4, "seed": 3}),
    ("cylinder", ["--test", "cone", "--grasps", "3", "--seed", "9", "--alpha", "0.2"],
     {"test": "cone", "grasps": 3, "seed": 9, "alpha": 0.2}),
    ("sphere", ["--test", "cone-full", "--threshold", "0.05", "--nbpoints", "30", "--grasps", "3"],
     {"test": "cone-full", "threshold": 0.05, "nbpoints": 30, "grasps": 3}),
    ("box", ["--min-distance", "0.03", "--deepest", "--grasps", "2", "--seed", "11"],
     {"min_distance": 0.03, "deepest": True, "grasps": 2, "seed": 11}),
    ("sphere", ["--allow-closing-first", "--fingers", "6", "--grasps", "3", "--threads", "2"],
     {"allow_closing_first": True, "fingers": 6, "grasps": 3, "threads": 2}),
]


def assert_same_grasps(result, doc, points, normals):
    assert len(result) == len(doc["grasps"])
    assert np.array_equal(result.torque_reference, doc["torque_reference"])
    assert result.torque_scale == doc["torque_scale"]
    for g, grasp in enumerate(doc["grasps"]):
        indices = [c["index"] for c in grasp["contacts"]]
        assert result.contacts[g].tolist() == indices, f"grasp {g}"
        for c, contact in enumerate(grasp["contacts"]):
            # JSON doubles read back bit for bit (the CI issue's json_test), so == is exact.
            assert points[indices[c]].tolist() == contact["position"]
            assert normals[indices[c]].tolist() == contact["normal"]
            assert result.edges[g, c].tolist() == contact["edges"], f"grasp {g} contact {c}"
        assert result.basis_quality[g] == grasp["basis_quality"]
        assert result.test_margin[g] == grasp["test_margin"]
        assert result.tests[g] == grasp["test"]
        if grasp["epsilon"] is None:
            assert np.isnan(result.epsilon[g])
        else:
            assert result.epsilon[g] == grasp["epsilon"]
    assert result.message == doc["stop_reason"]


@pytest.mark.parametrize("name,flags,options", CASES)
def test_same_grasps_as_the_tool_on_builtin_objects(cli, tmp_path, name, flags, options):
    out = tmp_path / "plan.json"
    rc, _, err = cli("plan", "--object", name, *flags, "--json", out)
    assert rc == 0, err
    points, normals = fcgrasp.builtin_object(name)
    result = fcgrasp.plan(points, normals, **options)
    assert_same_grasps(result, read_json(out), points, normals)


def test_same_grasps_as_the_tool_on_the_mug_file(cli, tmp_path, mug_path):
    out = tmp_path / "plan.json"
    rc, _, err = cli("plan", mug_path, "--grasps", "5", "--seed", "4", "--verify", "--json", out)
    assert rc == 0, err
    points, normals, report = fcgrasp.load(mug_path)
    result = fcgrasp.plan(points, normals, grasps=5, seed=4, verify=True,
                          torque_reference=report["torque_reference"],
                          torque_scale=report["torque_scale"])
    doc = read_json(out)
    assert_same_grasps(result, doc, points, normals)
    for key in ("input_points", "object_points", "output_points", "normals", "single_view"):
        assert report[key] == doc["pipeline"][key], key
    for g, grasp in enumerate(doc["grasps"]):
        assert [c["source_index"] for c in grasp["contacts"]] == \
            report["source_index"][result.contacts[g]].tolist()


def test_threads_and_layouts_do_not_change_the_grasps(sphere):
    points, normals = sphere
    one = fcgrasp.plan(points, normals, grasps=8, seed=5)
    two = fcgrasp.plan(points, normals, grasps=8, seed=5, threads=2)
    fortran = fcgrasp.plan(np.asfortranarray(points), np.asfortranarray(normals), grasps=8, seed=5)
    lists = fcgrasp.plan(points.tolist(), normals.tolist(), grasps=8, seed=5)
    for other in (two, fortran, lists):
        assert np.array_equal(one.contacts, other.contacts)
        assert np.array_equal(one.edges, other.edges)
    # The input arrays are not modified.
    assert np.array_equal(points, fcgrasp.builtin_object("sphere")[0])


def test_every_grasp_is_force_closure_by_the_exact_checker():
    points, normals = fcgrasp.builtin_object("box")
    result = fcgrasp.plan(points, normals, grasps=40, seed=2, mu=0.3)
    assert len(result) == 40 and result.stop_reason == "found_all"
    verdict = fcgrasp.check(points, normals, result.contacts, mu=0.3)
    assert verdict.force_closure.all()
    assert (verdict.epsilon > 0).all()
    # The result's wrenches are the checker's: the same epsilon from the raw matrices.
    assert np.array_equal(fcgrasp.epsilon(result.wrenches), verdict.epsilon)
    assert result.contacts.shape == (40, 4) and result.edges.shape == (40, 4, 3, 3)
    assert result.wrenches.shape == (40, 6, 12)
    assert len({tuple(sorted(c)) for c in result.contacts.tolist()}) == 40  # distinct sets


def test_region_restricts_the_contacts(sphere):
    points, normals = sphere
    region = np.flatnonzero(points[:, 0] > -0.02)
    result = fcgrasp.plan(points, normals, grasps=5, region=region)
    assert len(result) == 5
    assert np.isin(result.contacts, region).all()


def test_one_sided_cones_say_no_grasp_exists(sphere):
    points, normals = sphere
    cap = points[:, 2] > 0.035  # every cone of the top cap pushes down
    result = fcgrasp.plan(points[cap], normals[cap])
    assert result.stop_reason == "one_sided_forces"
    assert len(result) == 0 and result.contacts.shape == (0, 4)
    assert result.one_sided_direction[2] < -0.9


def test_limits_end_the_search_with_a_reason(sphere):
    points, normals = sphere
    result = fcgrasp.plan(points, normals, grasps=1000, max_iterations=3, mu=0.2)
    assert result.stop_reason == "iteration_limit"
    assert "iteration limit" in result.message
    assert result.stats["iterations"] >= 3
    assert repr(result).startswith("<fcgrasp.PlanResult: ")
