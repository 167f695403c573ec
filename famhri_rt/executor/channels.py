"""What the executor reads besides the robot state: perception, contacts, probes.

A backend adapter (the MuJoCo simulation by default, sensors on hardware)
implements these; the executor never imports it.
"""

from __future__ import annotations

from dataclasses import dataclass
from typing import Protocol

import numpy as np

from famhri_rt.dsl.scene import Scene


class Perception(Protocol):
    """The perception channel: the newest scene (object poses) replaces the old one.

    A new delivery is a new :class:`Scene` object; returning the same object
    again means nothing new arrived, and while the arm moves a scene older
    than ``ExecutorConfig.scene_max_age`` is a fault (FLT525). A channel over
    a static world must still hand out a fresh object per delivery (e.g.
    ``scene.model_copy()``).
    """

    def latest(self) -> Scene:
        """The current scene (a new object for each new delivery)."""
        ...


@dataclass(frozen=True)
class Contact:
    """Two things touching (robot link names, object ids, ``table``, ``liquid``) and the force (N)."""

    a: str
    b: str
    force: float


class ContactSensor(Protocol):
    """Contacts of the robot and of what it holds."""

    def contacts(self) -> list[Contact]:
        """Current contacts involving the robot or the held object."""
        ...


class TcpProbe(Protocol):
    """Where the TCP really is (measured), for tracking-error metrics."""

    def tcp_position(self) -> np.ndarray:
        """Measured TCP position (m, base frame)."""
        ...
