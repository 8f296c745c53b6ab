#!/usr/bin/python3
"""The Python module's two figures, in one run (README, "Python"):

1. check: fcgrasp.check on random 4-contact sets (m = 3) against the pure scipy loop a Python
   user writes today: per set, scipy.spatial.ConvexHull of the 12 primitive wrenches and epsilon
   as the smallest facet offset. The scipy loop gets its wrenches built beforehand (vectorised,
   not timed), so only its hulls are timed; fcgrasp.check's time includes building its wrenches.
   One thread for both. Throughput is sets divided by wall time.
2. plan: fcgrasp.plan for 1 grasp on the bundled mug, seeds 1..R, the wall time of each call
   from Python against the planner's own wall time inside C++ (stats["elapsed_ms"], the
   PlanGrasps call): what the binding adds (array checks and copies, the object model, the
   result arrays).

usage: python_bench.py [--sets N] [--scipy-sets S] [--plans R] [--quick] [--json FILE]
"""
import argparse
import json
import os
import sys
import time

import numpy as np

import fcgrasp

HERE = os.path.dirname(os.path.abspath(__file__))
MUG = os.path.join(HERE, "..", "..", "data", "025_mug.ply")


def primitive_wrenches(points, normals, sets, mu, m, c, rho):
    """B x 6 x (n m) wrenches of the m-edge pyramids (friction_cone.cc's tangent basis)."""
    n = normals[sets]  # B x n x 3
    axis = np.argmin(np.abs(n), axis=2)
    t1 = np.cross(n, np.eye(3)[axis])
    t1 /= np.linalg.norm(t1, axis=2)[..., None]
    t2 = np.cross(n, t1)
    theta = 2 * np.pi * np.arange(m) / m
    f = (-n[:, :, None, :] + mu * (np.cos(theta)[None, None, :, None] * t1[:, :, None, :] +
                                   np.sin(theta)[None, None, :, None] * t2[:, :, None, :]))
    p = points[sets][:, :, None, :] - c
    torque = np.cross(np.broadcast_to(p, f.shape), f) / rho
    w = np.concatenate([f, torque], axis=3)  # B x n x m x 6
    return w.reshape(len(sets), -1, 6).transpose(0, 2, 1)


def scipy_epsilon(w, spatial):
    try:
        hull = spatial.ConvexHull(w.T)
    except Exception:  # QH6154 (flat) and precision errors: not force closure
        return 0.0
    return max(0.0, float(np.min(-hull.equations[:, -1])))


def bench_check(sets_count, scipy_count, seed):
    from scipy import spatial
    points, normals = fcgrasp.builtin_object("sphere")
    rng = np.random.default_rng(seed)
    sets = np.array([rng.choice(len(points), 4, replace=False) for _ in range(sets_count)])
    t0 = time.perf_counter()
    ours = fcgrasp.check(points, normals, sets, threads=1)
    ours_s = time.perf_counter() - t0

    c = points.mean(axis=0)
    rho = float(np.max(np.linalg.norm(points - c, axis=1)))
    w = primitive_wrenches(points, normals, sets[:scipy_count], 0.5, 3, c, rho)
    t0 = time.perf_counter()
    theirs = np.array([scipy_epsilon(x, spatial) for x in w])
    scipy_s = time.perf_counter() - t0
    difference = np.abs(theirs - ours.epsilon[:scipy_count])
    return {
        "object": "sphere (762 points)", "fingers": 4, "cone_edges": 3, "mu": 0.5,
        "sets": sets_count, "force_closure_share": float(ours.force_closure.mean()),
        "fcgrasp_check_seconds": ours_s, "fcgrasp_sets_per_second": sets_count / ours_s,
        "fcgrasp_us_per_set": ours_s / sets_count * 1e6,
        "scipy_sets": scipy_count, "scipy_seconds": scipy_s,
        "scipy_sets_per_second": scipy_count / scipy_s,
        "scipy_us_per_set": scipy_s / scipy_count * 1e6,
        "throughput_ratio": (sets_count / ours_s) / (scipy_count / scipy_s),
        "max_epsilon_difference": float(difference.max()),
    }


def bench_plan(plans):
    points, normals, report = fcgrasp.load(MUG)
    frame = {"torque_reference": report["torque_reference"], "torque_scale": report["torque_scale"]}
    fcgrasp.plan(points, normals, **frame)  # warm-up
    calls, inside = [], []
    for seed in range(1, plans + 1):
        t0 = time.perf_counter()
        result = fcgrasp.plan(points, normals, seed=seed, **frame)
        calls.append(time.perf_counter() - t0)
        inside.append(result.stats["elapsed_ms"] / 1e3)
    calls, inside = np.array(calls), np.array(inside)
    return {
        "object": f"mug ({len(points)} points)", "plans": plans, "grasps_per_plan": 1,
        "python_call_us": {"mean": calls.mean() * 1e6, "median": np.median(calls) * 1e6},
        "cpp_plan_us": {"mean": inside.mean() * 1e6, "median": np.median(inside) * 1e6},
        "overhead": {"mean": calls.mean() / inside.mean() - 1,
                     "median": float(np.median(calls / inside) - 1)},
    }


def main():
    parser = argparse.ArgumentParser(description=__doc__.split("\n")[0])
    parser.add_argument("--sets", type=int, default=100000)
    parser.add_argument("--scipy-sets", type=int, default=100000,
                        help="sets of the scipy loop (its first S sets; default: all)")
    parser.add_argument("--plans", type=int, default=2000)
    parser.add_argument("--seed", type=int, default=1)
    parser.add_argument("--quick", action="store_true", help="2,000 sets, 200 scipy sets, 50 plans")
    parser.add_argument("--json", help="write the figures as JSON to this file")
    args = parser.parse_args()
    if args.quick:
        args.sets, args.scipy_sets, args.plans = 2000, 200, 50
    args.scipy_sets = min(args.scipy_sets, args.sets)

    check = bench_check(args.sets, args.scipy_sets, args.seed)
    plan = bench_plan(args.plans)
    print(f"check, {check['object']}, 4 contacts, m = 3, one thread:")
    print(f"  fcgrasp.check: {check['sets']} sets in {check['fcgrasp_check_seconds']:.2f} s, "
          f"{check['fcgrasp_sets_per_second']:.0f} sets/s ({check['fcgrasp_us_per_set']:.1f} us "
          f"per set, exact verdict and epsilon; {100 * check['force_closure_share']:.1f}% force "
          "closure)")
    print(f"  scipy ConvexHull loop: {check['scipy_sets']} sets in {check['scipy_seconds']:.2f} s, "
          f"{check['scipy_sets_per_second']:.0f} sets/s ({check['scipy_us_per_set']:.1f} us per "
          f"set); epsilons agree to {check['max_epsilon_difference']:.1e}")
    ratio = check["throughput_ratio"]
    print(f"  throughput ratio {ratio:.1f}x (target >= 50x: {'met' if ratio >= 50 else 'NOT met'})")
    o = plan["overhead"]
    print(f"plan, {plan['object']}, 1 grasp, {plan['plans']} seeds:")
    print(f"  call from Python: mean {plan['python_call_us']['mean']:.1f} us, median "
          f"{plan['python_call_us']['median']:.1f} us; PlanGrasps inside: mean "
          f"{plan['cpp_plan_us']['mean']:.1f} us, median {plan['cpp_plan_us']['median']:.1f} us")
    print(f"  binding overhead: mean {100 * o['mean']:.1f}%, median {100 * o['median']:.1f}% "
          f"(target < 20%: {'met' if o['mean'] < 0.2 else 'NOT met'})")
    if args.json:
        with open(args.json, "w") as f:
            json.dump({"check": check, "plan": plan}, f, indent=2)
            f.write("\n")
    return 0


if __name__ == "__main__":
    sys.exit(main())
