"""The compiled world: Panda, table, cameras, objects, liquid and obstacles.

:func:`build_world` turns a scenario name and seed into a :class:`World`
(MuJoCo model + data + the index that maps ids to bodies and geoms). The arm
starts at the Franka ready pose with the gripper open; the world is then
settled for ``SETTLE_TIME`` s (the spheres drop a fraction of a millimetre
into place) and the clock reset to 0.

Geom groups: 0 robot, table, floor; 1 object meshes (drawn, no collision);
2 liquid and obstacles; 3 object collision primitives (not drawn). Renders and
ray casts use groups 0-2 (``VISIBLE_GROUPS``).
"""

from __future__ import annotations

import math
from dataclasses import dataclass, field

import mujoco
import numpy as np

from famhri_rt.robot import ARM_JOINTS, GRIPPER_MAX_WIDTH, READY_Q

from . import liquid, panda_model
from .objects import KINDS, ObjectKind, add_object
from .obstacles import DEFAULT_OBSTACLES, ObstacleSpec, add_obstacles
from .scenarios import Layout, layout
from .stage import GLASSES_CAMERA, GLASSES_HEAD, ROBOT_CAMERA, add_cameras, add_stage

SETTLE_TIME: float = 0.3
SLEEP_TOLERANCE: float = 1e-3
VISIBLE_GROUPS: tuple[int, ...] = (1, 1, 1, 0, 0, 0)
__all__ = ["GLASSES_CAMERA", "GLASSES_HEAD", "ROBOT_CAMERA", "VISIBLE_GROUPS", "World", "build_world"]


@dataclass(frozen=True)
class ObjectHandle:
    """Where one scene object lives in the model."""

    id: str
    kind: ObjectKind
    body: int
    qpos_adr: int
    qvel_adr: int
    geoms: np.ndarray  # every geom of the body (collision and visual)
    collision_geoms: np.ndarray


@dataclass(frozen=True)
class RobotIndex:
    """Addresses of the arm and gripper in the model."""

    qpos: np.ndarray  # (7,) arm joint qpos addresses
    dof: np.ndarray  # (7,) arm joint dof addresses
    servo: np.ndarray  # (7,) position servo actuator ids
    ff: np.ndarray  # (7,) feed-forward motor actuator ids
    gripper: int  # gripper actuator id
    tendon: int  # finger distance tendon id
    fingers_qpos: np.ndarray  # (2,)
    finger_bodies: tuple[int, int]
    tcp_site: int
    bodies: np.ndarray  # every robot body id (links and fingers)


@dataclass
class World:
    """A compiled scene. ``model``/``data`` are MuJoCo's; the rest indexes them."""

    model: mujoco.MjModel
    data: mujoco.MjData
    layout: Layout
    objects: dict[str, ObjectHandle]
    robot: RobotIndex
    liquid_geoms: np.ndarray
    liquid_bodies: np.ndarray
    liquid_home: dict[str, np.ndarray]  # cup id -> its sphere body ids
    obstacles: dict[str, int]  # name -> mocap id
    geom_thing: list[str]  # per geom: robot link, object id, "table", "liquid", obstacle, "floor"
    geom_object: np.ndarray  # per geom: index into ``object_ids`` or -1
    object_ids: list[str]
    rest_positions: dict[str, np.ndarray] = field(default_factory=dict)

    @property
    def time(self) -> float:
        """Simulated time (s)."""
        return float(self.data.time)

    def step(self, n: int = 1) -> None:
        """Advance the physics by ``n`` timesteps (1 ms each)."""
        mujoco.mj_step(self.model, self.data, nstep=n)

    def forward(self) -> None:
        """Recompute positions, contacts and sensors without advancing time."""
        mujoco.mj_forward(self.model, self.data)

    def object_pose(self, object_id: str) -> tuple[np.ndarray, np.ndarray]:
        """Centre (m) and rotation matrix of an object in the base frame."""
        b = self.objects[object_id].body
        return self.data.xpos[b].copy(), self.data.xmat[b].reshape(3, 3).copy()

    def object_velocity(self, object_id: str) -> tuple[np.ndarray, np.ndarray]:
        """Linear (m/s) and angular (rad/s) velocity of an object's free joint."""
        a = self.objects[object_id].qvel_adr
        return self.data.qvel[a:a + 3].copy(), self.data.qvel[a + 3:a + 6].copy()

    def set_object_pose(self, object_id: str, position: tuple[float, float, float], yaw: float = 0.0) -> None:
        """Teleport an object (at rest, upright) and recompute the kinematics."""
        h = self.objects[object_id]
        self.data.qpos[h.qpos_adr:h.qpos_adr + 3] = position
        self.data.qpos[h.qpos_adr + 3:h.qpos_adr + 7] = [math.cos(yaw / 2), 0.0, 0.0, math.sin(yaw / 2)]
        self.data.qvel[h.qvel_adr:h.qvel_adr + 6] = 0.0
        self.forward()

    def tcp_pose(self) -> tuple[np.ndarray, np.ndarray]:
        """TCP position (m) and rotation matrix in the base frame."""
        s = self.robot.tcp_site
        return self.data.site_xpos[s].copy(), self.data.site_xmat[s].reshape(3, 3).copy()

    def gripper_width(self) -> float:
        """Distance between the fingers (m)."""
        return float(self.data.ten_length[self.robot.tendon])

    def liquid_positions(self, cup_id: str | None = None) -> np.ndarray:
        """Centres (N, 3) of the spheres (of one cup's load, or all)."""
        ids = self.liquid_bodies if cup_id is None else self.liquid_home[cup_id]
        return self.data.xpos[ids].copy()


def _robot_index(m: mujoco.MjModel) -> RobotIndex:
    jid = [m.joint(n).id for n in ARM_JOINTS]
    fj = [m.joint(n).id for n in panda_model.FINGER_JOINTS]
    bodies = [m.body(n).id for n in panda_model.ARM_BODIES + panda_model.FINGER_BODIES]
    return RobotIndex(
        qpos=m.jnt_qposadr[jid].copy(),
        dof=m.jnt_dofadr[jid].copy(),
        servo=np.array([m.actuator(panda_model.servo_name(i)).id for i in range(7)]),
        ff=np.array([m.actuator(panda_model.feedforward_name(i)).id for i in range(7)]),
        gripper=m.actuator(panda_model.GRIPPER_ACTUATOR).id,
        tendon=m.tendon(panda_model.GRIPPER_TENDON).id,
        fingers_qpos=m.jnt_qposadr[fj].copy(),
        finger_bodies=(m.body(panda_model.FINGER_BODIES[0]).id, m.body(panda_model.FINGER_BODIES[1]).id),
        tcp_site=m.site(panda_model.TCP_SITE).id,
        bodies=np.array(bodies),
    )


def _geom_things(m: mujoco.MjModel, objects: dict[str, ObjectHandle], obstacles: tuple[ObstacleSpec, ...]) -> list[str]:
    owner = {int(h.body): oid for oid, h in objects.items()}
    obstacle_names = {o.name for o in obstacles}
    things = []
    for g in range(m.ngeom):
        name = mujoco.mj_id2name(m, mujoco.mjtObj.mjOBJ_GEOM, g) or ""
        body = int(m.geom_bodyid[g])
        if body in owner:
            things.append(owner[body])
        elif name.startswith("liquid_"):
            things.append("liquid")
        elif name in obstacle_names:
            things.append(name)
        elif name in ("table", "mount"):
            things.append("table")
        elif name.startswith("panda_leftfinger") or name.startswith("panda_rightfinger"):
            things.append(name.rsplit("_", 1)[0])
        else:
            things.append(name or f"geom{g}")
    return things


def build_world(scenario: str, seed: int, obstacles: tuple[ObstacleSpec, ...] = DEFAULT_OBSTACLES,
                settle: float = SETTLE_TIME, sleep: bool = True) -> World:
    """Compile the world of ``scenario`` and ``seed`` (see the module docstring).

    ``sleep`` enables MuJoCo's sleeping islands: objects at rest (speed below
    ``SLEEP_TOLERANCE`` m/s for 10 steps) leave the pipeline until something
    awake touches them, which cuts a step of S4 from about 0.8 ms to tens of
    microseconds. The arm (actuated) never sleeps.
    """
    lay = layout(scenario, seed)
    spec = panda_model.panda_spec()
    if sleep:
        spec.option.enableflags |= mujoco.mjtEnableBit.mjENBL_SLEEP
        spec.option.sleep_tolerance = SLEEP_TOLERANCE
    add_stage(spec)
    add_cameras(spec)
    for p in lay.placements:
        add_object(spec, p.id, p.category, p.position, p.yaw, p.label)
    cups = [p for p in lay.placements if p.category == "cup"]
    for p in cups:
        liquid.add_liquid(spec, p.id, p.position, p.yaw)
    if cups:
        wet = {p.id for p in lay.placements} - {p.id for p in cups}
        liquid.wet_surfaces(spec, ["table"] + [g.name for b in spec.bodies if b.name in wet for g in b.geoms if g.contype != 0])
    add_obstacles(spec, obstacles)
    spec.add_exclude(bodyname1=panda_model.FINGER_BODIES[0], bodyname2=panda_model.FINGER_BODIES[1])
    m = spec.compile()
    d = mujoco.MjData(m)
    objects: dict[str, ObjectHandle] = {}
    for p in lay.placements:
        b = m.body(p.id).id
        geoms = np.flatnonzero(m.geom_bodyid == b)
        jnt = m.body_jntadr[b]
        objects[p.id] = ObjectHandle(p.id, KINDS[p.category], b, int(m.jnt_qposadr[jnt]), int(m.jnt_dofadr[jnt]),
                                     geoms, geoms[m.geom_contype[geoms] != 0])
    object_ids = [p.id for p in lay.placements]
    geom_object = np.full(m.ngeom, -1, dtype=int)
    for i, oid in enumerate(object_ids):
        geom_object[objects[oid].geoms] = i
    home = {p.id: np.array([m.body(liquid.sphere_name(p.id, k)).id for k in range(liquid.COUNT)]) for p in cups}
    lb = np.concatenate(list(home.values())) if home else np.zeros(0, dtype=int)
    lg = np.array([m.body_geomadr[b] for b in lb], dtype=int)
    world = World(
        model=m, data=d, layout=lay, objects=objects, robot=_robot_index(m), liquid_geoms=lg, liquid_bodies=lb,
        liquid_home=home, obstacles={o.name: int(m.body_mocapid[m.body(o.name).id]) for o in obstacles},
        geom_thing=_geom_things(m, objects, obstacles), geom_object=geom_object, object_ids=object_ids,
    )
    _start_pose(world)
    if settle > 0:
        world.step(int(round(settle / m.opt.timestep)))
    d.time = 0.0
    world.forward()
    world.rest_positions = {oid: world.object_pose(oid)[0] for oid in object_ids}
    return world


def _start_pose(world: World) -> None:
    """Ready pose, gripper open, servos holding it."""
    m, d, r = world.model, world.data, world.robot
    d.qpos[r.qpos] = READY_Q
    d.qpos[r.fingers_qpos] = GRIPPER_MAX_WIDTH / 2.0
    d.ctrl[r.servo] = READY_Q
    d.ctrl[r.ff] = 0.0
    d.ctrl[r.gripper] = GRIPPER_MAX_WIDTH
    mujoco.mj_forward(m, d)
