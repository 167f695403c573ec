"""Table objects of the paper's scenarios: pawns, cups, exotic fruits, plates.

Each object is one free MuJoCo body whose frame sits at the centre of its
bounding upright cylinder (diameter ``kind.diameter``, height ``kind.height``,
m), which is also the DSL shape (``shape="cylinder"``, ``size = (d, d, h)``).
It collides through primitives (geom group ``COLLISION_GROUP``, hidden in
renders) and is drawn with textured meshes (group ``VISUAL_GROUP``, no
collision); mass and inertia are explicit (kg, kg m^2, closed-form for the
shape, see each builder).

Flags: cups are graspable and pourable; fruits and pawns graspable; plates are
receptacles and not graspable (21 cm does not fit the 8 cm gripper).

The builders take a ``label`` (the instance number drawn on its stickers) and a
yaw; the stickers face the object's +x and -x axes.
"""

from __future__ import annotations

import math
from dataclasses import dataclass

import mujoco
import numpy as np

from . import meshes, textures
from .meshes import MeshData

COLLISION_GROUP = 3
VISUAL_GROUP = 1
#: Lathe angle offset that turns texture u = 0.25 / 0.75 towards +x / -x.
_ANGLE0 = -math.pi / 2.0

RGB = tuple[float, float, float]


@dataclass(frozen=True)
class ObjectKind:
    """What all instances of a category share (m, kg)."""

    category: str
    diameter: float
    height: float
    mass: float
    graspable: bool
    receptacle: bool
    pourable: bool
    colour: RGB
    palette: tuple[RGB, ...]


PAWN = ObjectKind("pawn", 0.030, 0.0555, 0.020, True, False, False, (0.72, 0.16, 0.13),
                  ((0.95, 0.80, 0.20), (0.45, 0.08, 0.06), (0.98, 0.95, 0.90)))
CUP = ObjectKind("cup", 0.060, 0.095, 0.150, True, False, True, (0.93, 0.93, 0.90),
                 ((0.15, 0.30, 0.70), (0.35, 0.55, 0.85), (0.80, 0.30, 0.20)))
FRUIT = ObjectKind("fruit", 0.056, 0.050, 0.080, True, False, False, (0.86, 0.22, 0.50),
                   ((0.25, 0.65, 0.25), (0.98, 0.55, 0.75), (0.55, 0.08, 0.30)))
PLATE = ObjectKind("plate", 0.210, 0.020, 0.300, False, True, False, (0.60, 0.80, 0.88),
                   ((0.10, 0.35, 0.55), (0.95, 0.95, 0.92), (0.85, 0.65, 0.20)))

KINDS: dict[str, ObjectKind] = {k.category: k for k in (PAWN, CUP, FRUIT, PLATE)}

#: Cup wall thickness and bottom thickness (m), number of wall segments.
CUP_WALL = 0.004
CUP_BOTTOM = 0.006
CUP_SEGMENTS = 16
#: Plate floor radius (m), floor top below the plate's centre (m), rim segments.
PLATE_FLOOR_RADIUS = 0.088
PLATE_FLOOR_TOP = -0.004
PLATE_RIM_SEGMENTS = 24


@dataclass(frozen=True)
class VisualPart:
    """A textured mesh of an object (object frame)."""

    mesh: MeshData
    texture: np.ndarray


def _yaw_quat(yaw: float) -> list[float]:
    return [math.cos(yaw / 2.0), 0.0, 0.0, math.sin(yaw / 2.0)]


def _add_visual(spec: mujoco.MjSpec, body: mujoco.MjsBody, name: str, part: VisualPart) -> None:
    img = part.texture
    tex = spec.add_texture(name=name, type=mujoco.mjtTexture.mjTEXTURE_2D, width=img.shape[1], height=img.shape[0],
                           nchannel=3)
    tex.data = np.ascontiguousarray(img).tobytes()
    mat = spec.add_material(name=name, specular=0.15, shininess=0.2)
    mat.textures[mujoco.mjtTextureRole.mjTEXROLE_RGB] = name
    mesh = spec.add_mesh(
        name=name,
        uservert=part.mesh.vertices.ravel().tolist(),
        usertexcoord=part.mesh.texcoords.ravel().tolist(),
        usernormal=part.mesh.normals.ravel().tolist(),
        userface=part.mesh.faces.ravel().tolist(),
    )
    mesh.inertia = mujoco.mjtMeshInertia.mjMESH_INERTIA_SHELL
    body.add_geom(name=name, type=mujoco.mjtGeom.mjGEOM_MESH, meshname=name, material=name, contype=0,
                  conaffinity=0, group=VISUAL_GROUP, mass=0.0)


def _collide(body: mujoco.MjsBody, name: str, gtype: mujoco.mjtGeom, size: list[float], pos: list[float],
             quat: list[float] | None = None) -> None:
    body.add_geom(name=name, type=gtype, size=size, pos=pos, quat=quat or [1.0, 0.0, 0.0, 0.0],
                  group=COLLISION_GROUP, rgba=[0.5, 0.5, 0.5, 0.3], mass=0.0)


def _inertial(body: mujoco.MjsBody, mass: float, com_z: float, ixx: float, izz: float) -> None:
    body.explicitinertial = True
    body.mass = mass
    body.ipos = [0.0, 0.0, com_z]
    body.iquat = [1.0, 0.0, 0.0, 0.0]
    body.inertia = [ixx, ixx, izz]


def _object_texture(kind: ObjectKind, label: str, size: tuple[int, int] = (256, 512)) -> np.ndarray:
    return textures.object_texture(kind.category, label, kind.colour, kind.palette, size=size)


def _build_pawn(spec: mujoco.MjSpec, body: mujoco.MjsBody, name: str, label: str) -> None:
    """Pawn: base disc r 15 mm, neck r 7.5 mm, collar, head sphere r 8.5 mm; 55.5 mm tall.

    Inertia of a solid cylinder of radius 12 mm: ``Izz = m r^2 / 2``,
    ``Ixx = m (3 r^2 + h^2) / 12``; centre of mass 8 mm below the centre.
    """
    h2 = PAWN.height / 2.0
    cyl, sph = mujoco.mjtGeom.mjGEOM_CYLINDER, mujoco.mjtGeom.mjGEOM_SPHERE
    _collide(body, f"{name}_base", cyl, [0.015, 0.005, 0.0], [0.0, 0.0, -h2 + 0.005])
    _collide(body, f"{name}_neck", cyl, [0.0075, 0.015, 0.0], [0.0, 0.0, -h2 + 0.025])
    _collide(body, f"{name}_collar", cyl, [0.0095, 0.0015, 0.0], [0.0, 0.0, -h2 + 0.0405])
    _collide(body, f"{name}_head", sph, [0.0085, 0.0, 0.0], [0.0, 0.0, h2 - 0.0085])
    zc = h2 - 0.0085
    theta = np.linspace(0.0, math.radians(135.0), 10)
    head = [(0.0085 * math.sin(t), zc + 0.0085 * math.cos(t)) for t in theta]
    profile = head + [(0.0095, -h2 + 0.0420), (0.0095, -h2 + 0.0390), (0.0075, -h2 + 0.0370),
                      (0.0080, -h2 + 0.0200), (0.0100, -h2 + 0.0120), (0.0150, -h2 + 0.0100),
                      (0.0150, -h2), (0.0, -h2)]
    _add_visual(spec, body, f"{name}_vis0", VisualPart(meshes.lathe(profile, angle0=_ANGLE0),
                                                      _object_texture(PAWN, label, (256, 256))))
    top = meshes.disc(0.0055, h2 + 0.0002, n=24)
    _add_visual(spec, body, f"{name}_vis1", VisualPart(top, textures.sticker_texture(label, PAWN.colour, 64)))
    r = 0.012
    _inertial(body, PAWN.mass, -0.008, PAWN.mass * (3 * r * r + PAWN.height ** 2) / 12.0, PAWN.mass * r * r / 2.0)


def _build_cup(spec: mujoco.MjSpec, body: mujoco.MjsBody, name: str, label: str) -> None:
    """Cup: open cylinder, outer radius 30 mm, 95 mm tall, 4 mm wall of 16 boxes.

    Thin-walled cylinder inertia: ``Izz = m r^2``, ``Ixx = m (r^2 / 2 + h^2 / 12)``;
    centre of mass 10 mm below the centre (heavier bottom).
    """
    R, h2 = CUP.diameter / 2.0, CUP.height / 2.0
    _collide(body, f"{name}_bottom", mujoco.mjtGeom.mjGEOM_CYLINDER, [R, CUP_BOTTOM / 2.0, 0.0],
             [0.0, 0.0, -h2 + CUP_BOTTOM / 2.0])
    half_wall = (CUP.height - CUP_BOTTOM) / 2.0
    half_width = R * math.tan(math.pi / CUP_SEGMENTS) * 1.05
    for k in range(CUP_SEGMENTS):
        a = 2.0 * math.pi * k / CUP_SEGMENTS
        rc = R - CUP_WALL / 2.0
        _collide(body, f"{name}_wall{k}", mujoco.mjtGeom.mjGEOM_BOX, [CUP_WALL / 2.0, half_width, half_wall],
                 [rc * math.cos(a), rc * math.sin(a), -h2 + CUP_BOTTOM + half_wall], _yaw_quat(a))
    outer = meshes.lathe([(R, h2), (R, -h2)], angle0=_ANGLE0)
    r_in, floor = R - CUP_WALL, -h2 + CUP_BOTTOM
    rest = meshes.lathe([(0.0, floor), (r_in, floor), (r_in, h2), (R, h2)], angle0=_ANGLE0)
    bottom = meshes.disc(R, -h2, up=False)
    _add_visual(spec, body, f"{name}_vis0", VisualPart(outer, _object_texture(CUP, label)))
    inner_tex = textures.object_texture("cup_inside", "", CUP.colour, (CUP.colour,), size=(64, 256), label_band=(0, 0))
    _add_visual(spec, body, f"{name}_vis1", VisualPart(meshes.merge(rest, bottom), inner_tex))
    m = CUP.mass
    _inertial(body, m, -0.010, m * (R * R / 2.0 + CUP.height ** 2 / 12.0), m * R * R)


def _build_fruit(spec: mujoco.MjSpec, body: mujoco.MjsBody, name: str, label: str) -> None:
    """Exotic fruit: oblate ellipsoid 56 mm across and 48 mm tall on a flat 14 mm foot.

    Solid ellipsoid inertia with semi-axes ``(a, a, c)``: ``Ixx = m (a^2 + c^2) / 5``,
    ``Izz = 2 m a^2 / 5``.
    """
    a, c, h2 = FRUIT.diameter / 2.0, 0.024, FRUIT.height / 2.0
    zc = -h2 + 0.0005 + c  # ellipsoid centre: its bottom 0.5 mm above the foot's bottom
    _collide(body, f"{name}_flesh", mujoco.mjtGeom.mjGEOM_ELLIPSOID, [a, a, c], [0.0, 0.0, zc])
    _collide(body, f"{name}_foot", mujoco.mjtGeom.mjGEOM_CYLINDER, [0.014, 0.002, 0.0], [0.0, 0.0, -h2 + 0.002])
    theta = np.linspace(0.0, math.pi, 24)
    profile = [(a * math.sin(t), zc + c * math.cos(t)) for t in theta]
    _add_visual(spec, body, f"{name}_vis0", VisualPart(meshes.lathe(profile, angle0=_ANGLE0),
                                                      _object_texture(FRUIT, label)))
    top = zc + c
    sticker = meshes.disc(0.009, top + 0.0002, n=32)
    _add_visual(spec, body, f"{name}_vis1", VisualPart(sticker, textures.sticker_texture(label, (0.95, 0.95, 0.9))))
    stem = meshes.lathe([(0.0, h2), (0.0025, h2), (0.0025, top - 0.001)], n=12)
    green = textures.object_texture("fruit_stem", "", (0.3, 0.5, 0.15), ((0.2, 0.35, 0.1),), (32, 64), (0, 0))
    _add_visual(spec, body, f"{name}_vis2", VisualPart(stem, green))
    m = FRUIT.mass
    _inertial(body, m, zc, m * (a * a + c * c) / 5.0, 2.0 * m * a * a / 5.0)


def _build_plate(spec: mujoco.MjSpec, body: mujoco.MjsBody, name: str, label: str) -> None:
    """Plate: 210 mm across, 20 mm tall; floor disc r 90 mm and a 43 deg rim of 24 boxes.

    Thin disc inertia: ``Izz = m r^2 / 2``, ``Ixx = m r^2 / 4``.
    """
    R, h2 = PLATE.diameter / 2.0, PLATE.height / 2.0
    floor_r = PLATE_FLOOR_RADIUS + 0.002
    _collide(body, f"{name}_floor", mujoco.mjtGeom.mjGEOM_CYLINDER, [floor_r, (PLATE_FLOOR_TOP + h2) / 2.0, 0.0],
             [0.0, 0.0, (PLATE_FLOOR_TOP - h2) / 2.0])
    r0, z0, r1, z1 = PLATE_FLOOR_RADIUS, PLATE_FLOOR_TOP, R, h2
    phi = math.atan2(z1 - z0, r1 - r0)
    half_len = 0.5 * math.hypot(r1 - r0, z1 - z0)
    half_w = 0.5 * 2.0 * math.pi * (0.5 * (r0 + r1)) / PLATE_RIM_SEGMENTS * 1.15
    t = 0.002
    for k in range(PLATE_RIM_SEGMENTS):
        a = 2.0 * math.pi * k / PLATE_RIM_SEGMENTS
        rm = 0.5 * (r0 + r1) + t * math.sin(phi)  # push the box below the slope by its half thickness
        zm = 0.5 * (z0 + z1) - t * math.cos(phi)
        qz = np.array(_yaw_quat(a))
        qy = np.array([math.cos(-phi / 2.0), 0.0, math.sin(-phi / 2.0), 0.0])
        q = np.empty(4)
        mujoco.mju_mulQuat(q, qz, qy)
        _collide(body, f"{name}_rim{k}", mujoco.mjtGeom.mjGEOM_BOX, [half_len, half_w, t],
                 [rm * math.cos(a), rm * math.sin(a), zm], q.tolist())
    floor = meshes.disc(PLATE_FLOOR_RADIUS, PLATE_FLOOR_TOP, n=64)
    floor_tex = textures.object_texture(PLATE.category, label, PLATE.colour, PLATE.palette, (256, 256),
                                        label_band=(0.62, 0.82))
    _add_visual(spec, body, f"{name}_vis0", VisualPart(floor, floor_tex))
    rim = meshes.lathe([(r0, z0), (r1, z1), (r1, z1 - 0.004), (floor_r, -h2), (0.0, -h2)], n=64, angle0=_ANGLE0)
    _add_visual(spec, body, f"{name}_vis1", VisualPart(rim, _object_texture(PLATE, label, (128, 1024))))
    m = PLATE.mass
    _inertial(body, m, -0.006, m * R * R / 4.0, m * R * R / 2.0)


_BUILDERS = {"pawn": _build_pawn, "cup": _build_cup, "fruit": _build_fruit, "plate": _build_plate}


def add_object(spec: mujoco.MjSpec, object_id: str, category: str, position: tuple[float, float, float],
               yaw: float, label: str) -> mujoco.MjsBody:
    """Add a free body ``object_id`` of ``category`` centred at ``position`` (m) with ``yaw`` (rad)."""
    body = spec.worldbody.add_body(name=object_id, pos=list(position), quat=_yaw_quat(yaw))
    body.add_freejoint(name=f"{object_id}_free")
    _BUILDERS[category](spec, body, object_id, label)
    return body
