"""The "liquid": small spheres that fill each cup and pour out when it tilts.

``COUNT`` spheres of radius ``RADIUS`` (m) and mass ``MASS`` (kg, water density)
start in three nested layers on the cup's floor (7 + 7 + 6: a centre and a ring
of radius 12.5 mm, alternate layers turned by 30 deg), so that none touches
another or the wall at the start. Their contacts use their own parameters
(``priority`` 1): low sliding friction so they flow, ``condim`` 6 with a rolling
friction of ``ROLLING`` m so that they come to rest on a flat surface instead of
rolling forever, and stiff contacts (``SOLREF``: 5 ms time constant instead of
MuJoCo's 20 ms) so that a sphere falling 20 cm stops on a 6 mm plate floor
instead of sinking through it.

Where it lands it stays, as a liquid does (it wets the surface; it does not
roll away like a marble): the table and every object but the cups are *wet
surfaces* (:func:`wet_surfaces`), with the liquid's contact priority, so that
MuJoCo takes the larger friction of the pair: a sphere meets sliding friction
1.0 and rolling friction ``WET_ROLLING`` m there (a landed drop stops within a
few centimetres instead of rolling off the plate), and keeps its low friction
against the cups, inside which it flows. The wet surfaces use the liquid's
stiff ``SOLREF`` as well (equal priorities mix the time constants), so their
contacts with each other are stiff too.
"""

from __future__ import annotations

import math

import mujoco
import numpy as np

from .objects import CUP, CUP_BOTTOM

COUNT: int = 20
RADIUS: float = 0.0055
MASS: float = 1000.0 * 4.0 / 3.0 * math.pi * RADIUS**3
FRICTION: float = 0.1
ROLLING: float = 0.0008
SOLREF: tuple[float, float] = (0.005, 1.0)
GROUP: int = 2
RGBA: tuple[float, float, float, float] = (0.96, 0.90, 0.72, 1.0)
PRIORITY: int = 1
WET_ROLLING: float = 0.005
WET_FRICTION: tuple[float, float, float] = (1.0, 0.005, WET_ROLLING)
_RING: float = 0.0125
_LAYER_DZ: float = 2.0 * RADIUS + 0.0005


def sphere_offsets() -> np.ndarray:
    """Start positions (COUNT, 3) of the spheres in the cup frame (m, cup centre at 0)."""
    z0 = -CUP.height / 2.0 + CUP_BOTTOM + RADIUS + 0.0005
    pts = []
    for layer in range(3):
        z = z0 + layer * _LAYER_DZ
        turn = math.radians(30.0) * layer
        if layer < 2:
            pts.append((0.0, 0.0, z))
        for k in range(6):
            a = turn + k * math.pi / 3.0
            pts.append((_RING * math.cos(a), _RING * math.sin(a), z))
    return np.asarray(pts[:COUNT])


def sphere_name(cup_id: str, k: int) -> str:
    """Body and geom name of sphere ``k`` (0-based) that starts in ``cup_id``."""
    return f"liquid_{cup_id}_{k}"


def add_liquid(spec: mujoco.MjSpec, cup_id: str, cup_position: tuple[float, float, float], cup_yaw: float) -> None:
    """Add the spheres of one cup (free bodies named by :func:`sphere_name`)."""
    c, s = math.cos(cup_yaw), math.sin(cup_yaw)
    inertia = 0.4 * MASS * RADIUS**2
    for k, (x, y, z) in enumerate(sphere_offsets()):
        pos = [cup_position[0] + c * x - s * y, cup_position[1] + s * x + c * y, cup_position[2] + z]
        body = spec.worldbody.add_body(name=sphere_name(cup_id, k), pos=pos)
        body.add_freejoint(name=f"{sphere_name(cup_id, k)}_free")
        body.explicitinertial = True
        body.mass = MASS
        body.ipos = [0.0, 0.0, 0.0]  # must be set: left unset (NaN) it corrupts the free body's weights
        body.iquat = [1.0, 0.0, 0.0, 0.0]
        body.inertia = [inertia, inertia, inertia]
        body.add_geom(name=sphere_name(cup_id, k), type=mujoco.mjtGeom.mjGEOM_SPHERE, size=[RADIUS, 0, 0],
                      rgba=list(RGBA), group=GROUP, priority=PRIORITY, condim=6, friction=[FRICTION, 0.005, ROLLING],
                      solref=list(SOLREF), mass=0.0)


def wet_surfaces(spec: mujoco.MjSpec, geom_names: list[str]) -> None:
    """Make the named geoms (the table, the non-cup objects' collision geoms) wet surfaces (see module doc)."""
    for name in geom_names:
        g = spec.geom(name)
        g.priority = PRIORITY
        g.friction = list(WET_FRICTION)
        g.solref = list(SOLREF)
