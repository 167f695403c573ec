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
    """The perception channel: the newest scene (object poses) replaces the old one."""

    def latest(self) -> Scene:
        """The current scene."""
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
