#!/usr/bin/env python3
"""Plans 4-finger force-closure grasps on a mesh or a point cloud as `fcgrasp plan FILE` does,
checks each exactly, and with --hand places a hand from its URDF on them:

    python3 examples/python/plan_file.py data/025_mug.ply
    python3 examples/python/plan_file.py data/025_mug.ply --hand data/hands/allegro_left.urdf

Exit status 0 when every grasp asked for was found, 1 when fewer were, 2 on bad input.
Against an installed module (`cmake --install build --prefix ~/.local`) it needs no PYTHONPATH;
in the build tree, PYTHONPATH=build/python. CI runs it against an installed prefix.
"""
import argparse
import sys

import fcgrasp


def main():
    parser = argparse.ArgumentParser(description=__doc__.split("\n\n")[0])
    parser.add_argument("file")
    parser.add_argument("--grasps", type=int, default=5)
    parser.add_argument("--hand", help="a URDF: only grasps that hand reaches")
    args = parser.parse_args()
    try:
        # A LoadedObject: the points, their outward normals and the front end's report.
        # With a hand, the object at full resolution too: the hand keeps clear of every point
        # of it, as the tool's --hand does, not only of the planner's downsampled ones.
        obj = fcgrasp.load(args.file, full_object=args.hand is not None)
        # Planned as the tool plans the file: the report's torque frame and normal bounds.
        hand = fcgrasp.Hand(args.hand) if args.hand else None
        result = fcgrasp.plan(obj, grasps=args.grasps, hand=hand)
    except (FileNotFoundError, ValueError) as e:
        print(f"plan_file.py: {e}", file=sys.stderr)
        return 2
    print(f"{args.file}: {len(obj.points)} points ({obj.report['normals']} normals), "
          f"{len(result)} of {args.grasps} grasps: {result.message}")
    verdicts = fcgrasp.check(obj, result.contacts)  # exact, in the same frame
    for g, contacts in enumerate(result.contacts):
        print(f"  grasp {g + 1}: contacts {contacts.tolist()}  "
              f"tolerance {result.normal_tolerance_deg[g]:.2f} deg  "
              f"exact: {'force closure' if verdicts.force_closure[g] else 'NOT force closure'}, "
              f"epsilon {verdicts.epsilon[g]:.5f}")
        if hand is not None:
            x, y, z = result.palm_pose[g, :3]
            print(f"    palm at ({x:.3f}, {y:.3f}, {z:.3f}) m, joints "
                  f"{', '.join(f'{q:.2f}' for q in result.hand_joints[g])} rad")
    return 0 if len(result) == args.grasps else 1


if __name__ == "__main__":
    sys.exit(main())
