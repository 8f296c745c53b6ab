"""fcgrasp.check, epsilon and is_force_closure: the exact verdicts of the C++ checker."""
import json

import numpy as np
import pytest

import fcgrasp
from conftest import random_contact_sets, read_json


@pytest.mark.parametrize("name,fingers,mu,edges,count", [
    ("sphere", 4, 0.5, 3, 300), ("box", 4, 0.3, 3, 150), ("cylinder", 5, 0.6, 4, 60)])
def test_verdicts_equal_the_tools_exact_checker(cli, tmp_path, name, fingers, mu, edges, count):
    points, normals = fcgrasp.builtin_object(name)
    sets = random_contact_sets(points, count, fingers, seed=fingers * 1000 + count)
    result = fcgrasp.check(points, normals, sets, mu=mu, edges=edges, exact_epsilon=True)
    fast = fcgrasp.check(points, normals, sets, mu=mu, edges=edges)
    # The same sets as a plan file (positions and normals, no edges): `fcgrasp check` builds
    # each cone from mu and cone_edges and decides with the exact checker.
    plan = tmp_path / "sets.json"
    frame = fcgrasp.plan(points, normals)  # the library's default frame, to the bit
    c, rho = frame.torque_reference, frame.torque_scale
    plan.write_text(json.dumps({
        "mu": mu, "cone_edges": edges, "torque_reference": c.tolist(), "torque_scale": rho,
        "grasps": [{"contacts": [{"position": points[i].tolist(), "normal": normals[i].tolist()}
                                 for i in s]} for s in sets.tolist()]}))
    out = tmp_path / "verdicts.json"
    rc, _, err = cli("check", plan, "--json", out)
    assert rc in (0, 1), err
    verdicts = read_json(out)["grasps"]
    assert [v["force_closure"] for v in verdicts] == result.force_closure.tolist()
    assert [v["epsilon"] for v in verdicts] == result.epsilon.tolist()
    assert [v["rank"] for v in verdicts] == result.rank.tolist()
    # The default epsilon: the same verdicts, epsilon to round-off.
    assert np.array_equal(fast.force_closure, result.force_closure)
    assert np.allclose(fast.epsilon, result.epsilon, rtol=1e-10, atol=1e-14)
    closing = result.force_closure.mean()
    assert 0.05 < closing < 0.95, f"{closing:.2f} of the sets close: the sample decides little"


def test_epsilon_agrees_with_an_independent_qhull_hull():
    spatial = pytest.importorskip("scipy.spatial", reason="scipy (python3-scipy) is not installed")
    points, normals = fcgrasp.builtin_object("sphere")
    sets = random_contact_sets(points, 200, 4, seed=17)
    result = fcgrasp.check(points, normals, sets)
    # check's default frame is ObjectModel's: the centroid and the largest distance from it.
    c = points.mean(axis=0)
    rho = float(np.max(np.linalg.norm(points - c, axis=1)))
    for k, s in enumerate(sets):
        w = wrenches(points, normals, s, 0.5, 3, c, rho)
        hull = spatial.ConvexHull(w.T)
        qhull_epsilon = max(0.0, float(np.min(-hull.equations[:, -1])))
        assert abs(qhull_epsilon - result.epsilon[k]) < 1e-9, f"set {k}: {s}"
        if abs(qhull_epsilon) > 1e-9:
            assert result.force_closure[k] == (qhull_epsilon > 0)


def wrenches(points, normals, contacts, mu, m, c, rho):
    """The primitive wrenches (f; (p - c) x f / rho) of the m-edge pyramids, in numpy, with the
    library's tangent basis (friction_cone.cc): t1 = n x e_a / |n x e_a| for the axis a least
    aligned with n, t2 = n x t1."""
    columns = []
    for i in contacts:
        n = normals[i]
        t1 = np.cross(n, np.eye(3)[np.argmin(np.abs(n))])
        t1 /= np.linalg.norm(t1)
        t2 = np.cross(n, t1)
        for j in range(m):
            theta = 2 * np.pi * j / m
            f = -n + mu * (np.cos(theta) * t1 + np.sin(theta) * t2)
            columns.append(np.concatenate([f, np.cross(points[i] - c, f) / rho]))
    return np.array(columns).T


def test_raw_wrenches_single_and_batched():
    points, normals = fcgrasp.builtin_object("cylinder")
    sets = random_contact_sets(points, 120, 4, seed=3)
    result = fcgrasp.check(points, normals, sets)
    c = points.mean(axis=0)
    rho = float(np.max(np.linalg.norm(points - c, axis=1)))
    batch = np.array([wrenches(points, normals, s, 0.5, 3, c, rho) for s in sets])
    eps = fcgrasp.epsilon(batch)
    closing = fcgrasp.is_force_closure(batch)
    assert eps.shape == (120,) and closing.dtype == np.bool_
    # numpy's wrenches differ from the library's in the last bits at most.
    assert np.allclose(eps, result.epsilon, rtol=0, atol=1e-12)
    clear = np.abs(result.epsilon) > 1e-9
    assert np.array_equal(closing[clear], result.force_closure[clear])
    lp = fcgrasp.is_force_closure(batch, exact=False, threads=2)
    assert np.array_equal(lp[result.epsilon > 1e-6], result.force_closure[result.epsilon > 1e-6])
    # One 6 x k matrix gives a scalar, C or Fortran order.
    assert np.allclose(fcgrasp.epsilon(batch, exact=True), eps, rtol=1e-10, atol=1e-14)
    assert isinstance(fcgrasp.epsilon(batch[0]), float)
    assert fcgrasp.epsilon(np.asfortranarray(batch[0])) == eps[0]
    assert fcgrasp.is_force_closure(batch[1]) == closing[1]


def test_threads_and_options_give_the_same_verdicts():
    points, normals = fcgrasp.builtin_object("sphere")
    sets = random_contact_sets(points, 500, 4, seed=8)
    one = fcgrasp.check(points, normals, sets)
    two = fcgrasp.check(points, normals, sets, threads=2)
    every_core = fcgrasp.check(points, normals, sets, threads=0)
    verdict_only = fcgrasp.check(points, normals, sets, epsilon=False)
    for other in (two, every_core):
        assert np.array_equal(one.force_closure, other.force_closure)
        assert np.array_equal(one.epsilon, other.epsilon)
    assert np.array_equal(one.force_closure, verdict_only.force_closure)
    assert (verdict_only.epsilon == 0).all()
    # One set as a 1-D array; integer dtypes other than int64.
    single = fcgrasp.check(points, normals, sets[7].astype(np.int32))
    assert len(single) == 1 and single.epsilon[0] == one.epsilon[7]
    assert repr(one).startswith("<fcgrasp.CheckResult: ")
