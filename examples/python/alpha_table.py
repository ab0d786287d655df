#!/usr/bin/env python3
"""The height penalty alpha against path length, climbs and the physics verdict, as a table.

    PYTHONPATH=build/python python3 examples/python/alpha_table.py [SCENE [VEHICLE]]

One map of the scene is built and shared by every plan; each plan is driven by the Bullet
vehicle. Defaults: paper-s2:small and ugv-small.
"""

import sys

import groundstar as gs


def main(argv):
    scene = argv[1] if len(argv) > 1 else "paper-s2:small"
    vehicle = gs.Vehicle.load(argv[2] if len(argv) > 2 else "ugv-small")
    world = gs.World.load(scene)
    shared = world.voxelize()
    print(f"{world.source}, {vehicle.name} (step {vehicle.max_step_m} m)")
    print(f"{'alpha':>6} {'status':>8} {'length m':>9} {'climbs':>6} {'expanded':>9} {'sim':>9}")
    for alpha in (0.0, 1.0, 5.0, 20.0):
        p = gs.plan(world, vehicle, alpha=alpha, map=shared)
        outcome = gs.simulate(world, vehicle, p)["outcome"] if p.ok else "-"
        print(f"{alpha:6g} {p.status:>8} {p.length_m:9.2f} {len(p.climbs):6d} "
              f"{p.stats['expanded']:9d} {outcome:>9}")
    return 0


if __name__ == "__main__":
    sys.exit(main(sys.argv))
