"""The table the robot stands on, and the workspace the plans may use.

Frame: the robot base (x forward, y left, z up), metres. The Panda stands on a
mount (``MOUNT_X`` by ``MOUNT_Y``) flush with the table top, the plane
``z = TABLE_HEIGHT = 0``; the table top spans ``TABLE_X`` by ``TABLE_Y`` in
front of it. Objects are placed in ``PLACE_X`` by ``PLACE_Y``
and at horizontal distance ``REACH`` from the base axis, well inside the arm's
reach for a top-down grasp (about 0.8 m).
"""

from __future__ import annotations

from famhri_rt.dsl.scene import Workspace

TABLE_HEIGHT: float = 0.0
#: Extent of the table top (m, base frame).
TABLE_X: tuple[float, float] = (0.12, 0.88)
TABLE_Y: tuple[float, float] = (-0.55, 0.55)
#: Footprint of the robot mount behind the table (m, base frame).
MOUNT_X: tuple[float, float] = (-0.25, 0.12)
MOUNT_Y: tuple[float, float] = (-0.20, 0.20)
#: Thickness of the table slab (m) and height of the floor under it (m).
TABLE_THICKNESS: float = 0.04
FLOOR_Z: float = -0.75

#: Where object centres may go (m) and how far from the base axis (m).
PLACE_X: tuple[float, float] = (0.28, 0.74)
PLACE_Y: tuple[float, float] = (-0.44, 0.44)
REACH: tuple[float, float] = (0.36, 0.70)

#: Box every plan target and TCP must stay in (the DSL's ``Workspace``).
WORKSPACE = Workspace(min=(0.15, -0.55, TABLE_HEIGHT), max=(0.88, 0.55, 0.80))


def table_centre() -> tuple[float, float, float]:
    """Centre of the table top (m)."""
    return (0.5 * (TABLE_X[0] + TABLE_X[1]), 0.5 * (TABLE_Y[0] + TABLE_Y[1]), TABLE_HEIGHT)


