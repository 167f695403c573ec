"""The simulation's side of the executor's channels: perception, contacts, TCP probe.

- perception: the ground-truth scene (:func:`.perception.current_scene`), with
  dropped obstacle boxes added as non-graspable objects so the loop sees them;
- contacts: MuJoCo's contact pairs (:mod:`.contacts`) as executor contacts;
- probe: MuJoCo's TCP site, for tracking-error metrics.
"""

from __future__ import annotations

import math

import numpy as np

from famhri_rt.dsl.scene import Scene, SceneObject
from famhri_rt.executor.channels import Contact

from .contacts import contact_pairs
from .perception import current_scene
from .world import World

#: Obstacles parked below this height (m) are out of the scene.
PARKED_BELOW = -1.0


class SimChannels:
    """Perception, contact sensor and TCP probe over one :class:`World`."""

    def __init__(self, world: World) -> None:
        self.world = world

    def latest(self) -> Scene:
        """The scene now, including obstacles that have been dropped into it."""
        scene = current_scene(self.world)
        extra = self._obstacles()
        return scene.model_copy(update={"objects": [*scene.objects, *extra]}) if extra else scene

    def _obstacles(self) -> list[SceneObject]:
        """Dropped (not parked) obstacle boxes: mocap pose, yaw from the quaternion, full size of the box geom."""
        m, d = self.world.model, self.world.data
        out = []
        for name, mocap in self.world.obstacles.items():
            pos = d.mocap_pos[mocap]
            if pos[2] < PARKED_BELOW:
                continue
            w, x, y, z = d.mocap_quat[mocap]
            yaw = math.atan2(2.0 * (w * z + x * y), 1.0 - 2.0 * (y * y + z * z))
            geom = int(m.body_geomadr[m.body(name).id])
            size = 2.0 * m.geom_size[geom]
            out.append(SceneObject(id=name, category="obstacle", shape="box", position=(float(pos[0]), float(pos[1]), float(pos[2])),
                                   yaw=yaw, size=(float(size[0]), float(size[1]), float(size[2])), graspable=False))
        return out

    def contacts(self) -> list[Contact]:
        """Current contact pairs with their summed force (N)."""
        return [Contact(p.a, p.b, p.force) for p in contact_pairs(self.world)]

    def tcp_position(self) -> np.ndarray:
        """MuJoCo's TCP site position (m)."""
        return self.world.tcp_pose()[0]
