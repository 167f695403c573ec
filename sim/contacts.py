"""Contact query for the safety monitor: what touches what, and how hard.

Things are named as the monitor thinks of them: robot links (``panda_link0`` ...
``panda_link7``, ``panda_hand``, ``panda_leftfinger``, ``panda_rightfinger``),
object ids (``cup_1``), ``"table"`` (table top and robot mount), ``"floor"``,
``"liquid"`` for any sphere, and obstacle names (``obstacle_1``).

Forces come from MuJoCo's solved contact impulses of the last step
(``mj_contactForce``: normal and friction components in the contact frame);
a point's force is the norm of that 3D vector (N), a pair's force the sum over
its points. Contacts inside sleeping islands (objects at rest on each other or
on the table, untouched) are not computed by MuJoCo and are not listed;
anything that touches the awake arm is.
"""

from __future__ import annotations

from dataclasses import dataclass

import mujoco
import numpy as np

from .world import World

ROBOT_PREFIX = "panda_"


@dataclass(frozen=True)
class ContactPoint:
    """One contact point: the two things, position (m, base frame), depth (m, > 0 = overlap), force (N)."""

    a: str
    b: str
    position: np.ndarray
    depth: float
    force: float


@dataclass(frozen=True)
class ContactPair:
    """All contact points between two things: names sorted, summed force (N), point count."""

    a: str
    b: str
    force: float
    points: int

    def involves(self, name: str) -> bool:
        """True when either side is ``name``."""
        return name in (self.a, self.b)

    def involves_robot(self) -> bool:
        """True when either side is a robot link or finger."""
        return self.a.startswith(ROBOT_PREFIX) or self.b.startswith(ROBOT_PREFIX)


def contact_points(world: World) -> list[ContactPoint]:
    """Every active contact point of the last step."""
    m, d = world.model, world.data
    out = []
    f6 = np.zeros(6)
    for i in range(d.ncon):
        c = d.contact[i]
        mujoco.mj_contactForce(m, d, i, f6)
        a, b = world.geom_thing[c.geom1], world.geom_thing[c.geom2]
        out.append(ContactPoint(a, b, c.pos.copy(), float(-c.dist), float(np.linalg.norm(f6[:3]))))
    return out


def contact_pairs(world: World, min_force: float = 0.0) -> list[ContactPair]:
    """Contacts grouped by pair of things (names in sorted order), pairs with total force >= ``min_force``."""
    acc: dict[tuple[str, str], list[float]] = {}
    for p in contact_points(world):
        if p.a == p.b:
            continue
        key = (p.a, p.b) if p.a <= p.b else (p.b, p.a)
        acc.setdefault(key, []).append(p.force)
    pairs = [ContactPair(a, b, float(sum(f)), len(f)) for (a, b), f in acc.items()]
    return sorted((p for p in pairs if p.force >= min_force), key=lambda p: (p.a, p.b))


def robot_contacts(world: World, min_force: float = 0.0) -> list[ContactPair]:
    """Pairs with a robot link or finger on one side."""
    return [p for p in contact_pairs(world, min_force) if p.involves_robot()]
