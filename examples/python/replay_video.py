#!/usr/bin/env python3
"""Plan a mission, drive it with the physics vehicle and render the run as a video, headless.

    PYTHONPATH=build/python python3 examples/python/replay_video.py [SCENE [VEHICLE [OUT.mp4]]]

Defaults: the built-in yard, ugv-small, replay.mp4 (the replay itself beside it, .jsonl).
"""

import os
import sys

import groundstar as gs


def main(argv):
    scene = argv[1] if len(argv) > 1 else "yard"
    vehicle = gs.Vehicle.load(argv[2] if len(argv) > 2 else "ugv-small")
    out = argv[3] if len(argv) > 3 else "replay.mp4"
    world = gs.World.load(scene)
    plan = gs.plan(world, vehicle)
    if not plan.ok:
        print(f"no route: {plan.status} ({plan.reason})")
        return 1
    replay = os.path.splitext(out)[0] + ".jsonl"
    report = gs.simulate(world, vehicle, plan, replay=replay)
    print(f"sim      {report['outcome']} after {report['sim_time_s']:.1f} s: {report['reason']}")
    for c in report["climbs"]:
        print(f"climb    at {c['at_m']:.1f} m, {c['planned_height_m']:.3f} m: {c['outcome']}")
    frames = gs.render_replay(replay, world, out, camera="chase", size=(640, 360), fps=15)
    print(f"video    {frames} frames -> {out}")
    return 0 if report["outcome"] == "reached" else 1


if __name__ == "__main__":
    sys.exit(main(sys.argv))
