"""Every bad input is a Python exception with a one-line message naming the problem and the
offending value; nothing crashes."""
import numpy as np
import pytest

import fcgrasp

P, N = fcgrasp.builtin_object("sphere")
SETS = np.array([[1, 2, 3, 4], [10, 200, 400, 600]])
W = np.random.default_rng(1).normal(size=(6, 12))


def nan_points():
    p = P.copy()
    p[5, 1] = np.nan
    return p


def zero_normal():
    n = N.copy()
    n[9] = 0
    return n


BAD = [
    # (call, exception, words the message must contain)
    (lambda: fcgrasp.plan(P[:, :2], N), ValueError, "points: expected an N x 3 array, got shape (762, 2)"),
    (lambda: fcgrasp.plan(P.ravel(), N), ValueError, "got shape (2286,)"),
    (lambda: fcgrasp.plan(P, N[:100]), ValueError, "100 normals for 762 points"),
    (lambda: fcgrasp.plan(np.zeros((0, 3)), np.zeros((0, 3))), ValueError, "empty array"),
    (lambda: fcgrasp.plan(nan_points(), N), ValueError, "point 5 has a non-finite coordinate"),
    (lambda: fcgrasp.plan(P, zero_normal()), ValueError, "normal 9 has zero length"),
    (lambda: fcgrasp.plan(P[::2], N[::2]), ValueError, "not contiguous"),
    (lambda: fcgrasp.plan(P[::-1], N), ValueError, "strides (-24, 8)"),
    (lambda: fcgrasp.plan(P.astype(np.float32), N), ValueError, "dtype float32, expected float64"),
    (lambda: fcgrasp.plan(None, N), ValueError, "points: expected an array, got None"),
    (lambda: fcgrasp.plan([["a", "b", "c"]], N), ValueError, "points: dtype <U1"),
    (lambda: fcgrasp.plan(P, N, mu=0), ValueError, "mu must be finite and > 0, got 0"),
    (lambda: fcgrasp.plan(P, N, mu=-1), ValueError, "got -1"),
    (lambda: fcgrasp.plan(P, N, mu=float("nan")), ValueError, "mu must be finite"),
    (lambda: fcgrasp.plan(P, N, fingers=3), ValueError, "fingers must be >= 4, got 3"),
    (lambda: fcgrasp.plan(P, N, edges=2), ValueError, "at least 3 edges, got 2"),
    (lambda: fcgrasp.plan(P, N, grasps=0), ValueError, "grasps must be >= 1, got 0"),
    (lambda: fcgrasp.plan(P, N, alpha=2), ValueError, "alpha must be in [0, 1], got 2"),
    (lambda: fcgrasp.plan(P, N, time_limit=0), ValueError, "time limit must be > 0"),
    (lambda: fcgrasp.plan(P, N, test="hull"), ValueError, "unknown test 'hull'"),
    (lambda: fcgrasp.plan(P[:3], N[:3]), ValueError, "3 points, fewer than the 4 fingers"),
    (lambda: fcgrasp.plan(P, N, region=[1, 2, 5000]), ValueError, "5000 is not a point index"),
    (lambda: fcgrasp.plan(P, N, torque_scale=0), ValueError, "torque scale must be finite and > 0"),
    (lambda: fcgrasp.check(P, N, SETS, torque_scale="big"), ValueError, "torque_scale: expected a number"),
    (lambda: fcgrasp.plan(P, N, torque_reference=[1, 2]), ValueError, "torque_reference: expected 3"),
    (lambda: fcgrasp.plan(P, N, fingers=40, edges=4, verify=True), ValueError, "verify needs"),
    (lambda: fcgrasp.plan(P, N, colour=1), TypeError, "colour"),
    (lambda: fcgrasp.check(P, N, SETS, mu=0), ValueError, "mu must be finite and > 0"),
    (lambda: fcgrasp.check(P, N, [[1, 2, 3, 762]]), ValueError, "[0, 3] = 762 is not a point index"),
    (lambda: fcgrasp.check(P, N, [[1, 2, 3, -1]]), ValueError, "= -1 is not a point index"),
    (lambda: fcgrasp.check(P, N, SETS.astype(float)), ValueError, "expected integer point indices"),
    (lambda: fcgrasp.check(P, N, SETS[:, ::2]), ValueError, "not contiguous"),
    (lambda: fcgrasp.check(P, N, np.zeros((0, 4), int)), ValueError, "no contacts"),
    (lambda: fcgrasp.check(P, N, np.zeros((2, 2, 2), int)), ValueError, "K x n array"),
    (lambda: fcgrasp.check(P, N, np.zeros((1, 50), int), edges=3), ValueError, "150 wrenches"),
    (lambda: fcgrasp.check(P, N, SETS, threads=-1), ValueError, "threads: must be >= 0"),
    (lambda: fcgrasp.check(nan_points(), N, SETS), ValueError, "point 5 has a non-finite"),
    (lambda: fcgrasp.epsilon(W[:5]), ValueError, "expected 6 rows"),
    (lambda: fcgrasp.epsilon(np.zeros((6, 0))), ValueError, "no wrenches"),
    (lambda: fcgrasp.epsilon(np.zeros((0, 6, 12))), ValueError, "no wrenches"),
    (lambda: fcgrasp.epsilon(W[:, ::2]), ValueError, "not contiguous"),
    (lambda: fcgrasp.epsilon(np.zeros((6, 200))), ValueError, "200 wrenches, more than the 128"),
    (lambda: fcgrasp.is_force_closure(W.astype(np.float32)), ValueError, "dtype float32"),
    (lambda: fcgrasp.is_force_closure(np.zeros(6)), ValueError, "6 x k wrench matrix"),
    (lambda: fcgrasp.epsilon(np.where(np.arange(72).reshape(6, 12) == 13, np.nan, W)), ValueError,
     "wrenches: entry [1, 1] is nan: wrenches must be finite"),
    (lambda: fcgrasp.is_force_closure(np.where(np.arange(72).reshape(6, 12) == 0, np.inf, W)),
     ValueError, "wrenches: entry [0, 0] is inf"),
    (lambda: fcgrasp.is_force_closure(np.stack([W, np.full((6, 12), -np.inf)])), ValueError,
     "wrenches: entry [1, 0, 0] is -inf"),
    (lambda: fcgrasp.builtin_object("teapot"), ValueError, "teapot"),
    (lambda: fcgrasp.load("/nonexistent/mug.ply"), FileNotFoundError, "/nonexistent/mug.ply"),
    (lambda: fcgrasp.load([]), ValueError, "empty list of files"),
    (lambda: fcgrasp.load(3), ValueError, "expected a file path"),
]


@pytest.mark.parametrize("call,error,words", BAD, ids=[b[2][:40] for b in BAD])
def test_bad_input_raises_with_a_clear_message(call, error, words):
    with pytest.raises(error) as caught:
        call()
    message = str(caught.value)
    assert words in message, message
    if error is not TypeError:  # pybind11's own for unknown keywords lists the signature
        assert "\n" not in message.strip()


def test_coincident_points_are_a_result_not_an_error():
    result = fcgrasp.plan(np.tile(P[:1], (10, 1)), N[:10])
    assert len(result) == 0 and result.stop_reason == "one_sided_forces"


def test_a_malformed_file_names_the_file_and_the_problem(tmp_path):
    bad = tmp_path / "broken.ply"
    bad.write_bytes(b"ply\nformat ascii 1.0\nelement vertex 3\nproperty float x\nend_header\n1\n")
    with pytest.raises(ValueError) as caught:
        fcgrasp.load(bad)
    assert str(bad) in str(caught.value) or "broken.ply" in str(caught.value)


def test_bad_front_end_options(tmp_path, mug_path):
    for kwargs, words in [({"normals": "magic"}, "normals: unknown choice 'magic'"),
                          ({"cluster": "all"}, "cluster: unknown choice 'all'"),
                          ({"orientation": "up"}, "orientation: unknown choice 'up'"),
                          ({"viewpoint": [0, 0]}, "viewpoint: expected 3 numbers"),
                          ({"crop_box": [[1, 1, 1], [0, 0, 0]]}, "minimum corner exceeds"),
                          ({"crop_sphere": ([0, 0, 0], -1.0)}, "radius must be > 0"),
                          ({"normal_k": 1}, "1")]:
        with pytest.raises(ValueError) as caught:
            fcgrasp.load(mug_path, **kwargs)
        assert words in str(caught.value), (kwargs, str(caught.value))


def test_a_cloud_of_three_points_cannot_hold_four_fingers(tmp_path):
    xyz = tmp_path / "three.xyz"
    xyz.write_text("0 0 0 0 0 1\n1 0 0 0 0 1\n0 1 0 1 0 0\n")
    points, normals, _ = fcgrasp.load(xyz, points=0)
    assert points.shape == (3, 3)
    with pytest.raises(ValueError, match="3 points, fewer than the 4 fingers"):
        fcgrasp.plan(points, normals)
