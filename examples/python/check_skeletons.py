#!/usr/bin/env python3
"""Checking plan skeletons the way a PDDLStream stream tests them (docs/python.md).

A task planner proposes symbolic plans: here every way to carry two of the pick_place
scene's cups to the rack or the tray, in either order, with either hand. Each candidate is
first tested by `ctamp.filter` (constraint filtering, milliseconds: is it geometrically
possible at all?) and only the consistent ones are instantiated by `ctamp.solve` (grasps,
placements, configurations, paths), the way a PDDLStream test stream prunes plan
skeletons before its samplers run. The robot and its maps are loaded once.

Run from the repository after `make demo`:

    PYTHONPATH=build/python python3 examples/python/check_skeletons.py
"""

import argparse
import itertools
import time

import ctamp


def skeletons(cups, locations, hands):
    """Every plan moving `cups` (in either order) to one location with one hand."""
    for order in itertools.permutations(cups):
        for location in locations:
            for hand in hands:
                actions = []
                for cup in order:
                    actions.append(f"pick {hand} top Oz1 {cup}")
                    actions.append(f"place {hand} top {location} Oz1 {cup}")
                yield f"{hand} -> {location}: {' then '.join(order)}", actions


def consistent(robot, scene, actions):
    """The test stream: True when the skeleton's constraint network is consistent."""
    sequence = ctamp.Sequence.from_actions(actions, scene)
    result = ctamp.filter(robot, scene, sequence)
    return result.consistent, result, sequence


def main():
    parser = argparse.ArgumentParser(description=__doc__.splitlines()[0])
    parser.add_argument("--maps", help="kinematic map file (default: the cache)")
    parser.add_argument("--solve", type=int, default=2,
                        help="solve at most this many consistent skeletons")
    args = parser.parse_args()

    start = time.monotonic()
    robot = ctamp.Robot(maps=args.maps)
    print(f"robot {robot.name} and its maps loaded in {time.monotonic() - start:.2f} s")
    scene = ctamp.Scene.load("pick_place")

    solved = 0
    tested = 0
    for name, actions in skeletons(["cup1", "cup2"], ["rack", "tray"],
                                   ["left_hand", "right_hand"]):
        tested += 1
        ok, result, sequence = consistent(robot, scene, actions)
        if not ok:
            culprit = result.culprit_text or "the final goals"
            print(f"  pruned   {name:42s} culprit: {culprit} "
                  f"({result.time_s * 1000:.1f} ms)")
            continue
        if solved >= args.solve:
            print(f"  feasible {name:42s} (not solved: --solve {args.solve})")
            continue
        plan = ctamp.solve(robot, scene, sequence, algorithm="saf", seed=1, time_limit=60)
        solved += plan.solved
        detail = (f"{len(plan.steps)} steps, first path {len(plan.steps[0].path)} points, "
                  f"q1 = {plan.steps[0].q.round(2).tolist()}" if plan.solved else plan.message)
        print(f"  {plan.outcome:8s} {name:42s} {plan.configs} configs, "
              f"{plan.time_s:.2f} s: {detail}")
    print(f"{tested} skeletons tested, {solved} solved")
    return 0 if solved > 0 else 1


if __name__ == "__main__":
    raise SystemExit(main())
