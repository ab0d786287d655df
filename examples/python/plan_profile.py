#!/usr/bin/env python3
"""The paper's planner (soft constraint: only alpha * r(n) keeps a route low) at a few
height-penalty weights, and each route's elevation profile.

    PYTHONPATH=build/python python3 examples/python/plan_profile.py [SCENE [VEHICLE [OUT.png]]]

Defaults: paper-s2:small, ugv-small, profile.png. The x axis is the distance along the draped
path, the y axis the height of the ground under it; climbs are marked, filled where they exceed
the vehicle's step limit. On the default scene alpha 0 climbs 4 boxes taller than the step,
alpha 10 none.
"""

import sys

import matplotlib

matplotlib.use("Agg")  # no display needed
import matplotlib.pyplot as plt
import numpy as np

import groundstar as gs


def main(argv):
    scene = argv[1] if len(argv) > 1 else "paper-s2:small"
    vehicle = gs.Vehicle.load(argv[2] if len(argv) > 2 else "ugv-small")
    out = argv[3] if len(argv) > 3 else "profile.png"
    world = gs.World.load(scene)
    shared = world.voxelize()
    fig, ax = plt.subplots(figsize=(10, 4))
    for alpha in (0.0, 1.0, 10.0):
        p = gs.plan(world, vehicle, constraints="soft", alpha=alpha, map=shared)
        if not p.ok:
            print(f"alpha {alpha:g}: {p.status} ({p.reason})")
            continue
        s = np.concatenate([[0.0], np.cumsum(np.linalg.norm(np.diff(p.path, axis=0), axis=1))])
        over = sum(c["exceeds_limit"] for c in p.climbs)
        label = f"alpha {alpha:g}: {p.length_m:.2f} m, {len(p.climbs)} climbs ({over} over the limit)"
        (line,) = ax.plot(s, p.path[:, 2], label=label)
        for c in p.climbs:
            ax.scatter([c["at_m"]], [c["to"][2]], marker="^", color=line.get_color(),
                       facecolors=line.get_color() if c["exceeds_limit"] else "none")
        print(label)
    ax.set_xlabel("distance along the path (m)")
    ax.set_ylabel("height (m)")
    ax.set_title(f"{world.source}, {vehicle.name} (step limit {vehicle.max_step_m} m), soft constraint")
    ax.legend()
    fig.tight_layout()
    fig.savefig(out, dpi=100)
    print(f"profile -> {out}")
    return 0


if __name__ == "__main__":
    sys.exit(main(sys.argv))
