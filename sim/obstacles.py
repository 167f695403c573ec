"""Pre-allocated obstacles: mocap boxes parked out of sight until a test drops them.

A MuJoCo model cannot grow after compiling, so every world carries its
obstacles from the start: mocap bodies (moved by writing ``data.mocap_pos``,
unaffected by forces, like a hand or a box pushed into the scene) with one box
geom each, parked at ``PARK`` (below the floor, outside both cameras; static
bodies do not collide with the static floor). :mod:`.faults` moves them.
"""

from __future__ import annotations

from dataclasses import dataclass

import mujoco

#: Where parked obstacles wait (m, base frame), spaced along x.
PARK: tuple[float, float, float] = (3.0, 3.0, -2.0)
OBSTACLE_GROUP: int = 2
OBSTACLE_RGBA: tuple[float, float, float, float] = (0.85, 0.35, 0.10, 1.0)


@dataclass(frozen=True)
class ObstacleSpec:
    """A box obstacle: name and half sizes (m)."""

    name: str
    half_size: tuple[float, float, float] = (0.05, 0.05, 0.05)


#: The obstacles every world gets unless told otherwise.
DEFAULT_OBSTACLES: tuple[ObstacleSpec, ...] = (
    ObstacleSpec("obstacle_1", (0.05, 0.05, 0.05)),
    ObstacleSpec("obstacle_2", (0.10, 0.02, 0.15)),
)


def park_position(index: int) -> tuple[float, float, float]:
    """Parking spot of the ``index``-th obstacle (m), 1 m apart so they never touch."""
    return (PARK[0] + float(index), PARK[1], PARK[2])


def add_obstacles(spec: mujoco.MjSpec, obstacles: tuple[ObstacleSpec, ...]) -> None:
    """Add one parked mocap box per entry; the body and the geom carry the obstacle's name."""
    for i, ob in enumerate(obstacles):
        body = spec.worldbody.add_body(name=ob.name, mocap=True, pos=list(park_position(i)))
        body.add_geom(name=ob.name, type=mujoco.mjtGeom.mjGEOM_BOX, size=list(ob.half_size),
                      rgba=list(OBSTACLE_RGBA), group=OBSTACLE_GROUP)
