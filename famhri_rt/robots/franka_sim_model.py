"""The local FR3 MuJoCo model franka-sim runs on (``$FR3_MJCF``), built offline.

franka-sim downloads its physics model (MuJoCo Menagerie ``fr3_v2``) on first
use; this machine has no network at run time, so this module writes one from
two sources already on disk:

- **Kinematics, inertials, limits, friction**: franka-sim's own
  ``franka_sim/models/fr3.urdf`` (the FR3 URDF it serves libfranka through
  ``GetRobotModel``), so the model the client builds and the arm the sim steps
  agree.
- **Collision geometry**: example-robot-data 6.0.0's Panda collision meshes
  (``panda_description/meshes/collision/link0..7.stl``, from franka_ros,
  Apache-2.0). The FR3 has the Panda's kinematic chain and link frames; its
  housings are close to the Panda's, so these hulls stand in for the FR3's own
  (``package://franka_description`` meshes, not installed here).

Frames: every body frame is the URDF link frame (metres, radians); a URDF
joint origin ``(xyz, rpy)`` becomes the child body's ``pos``/``quat`` (w, x, y,
z; rpy is fixed-axis X-Y-Z, so ``q = q_z(yaw) q_y(pitch) q_x(roll)``).
Inertials keep the URDF's centre of mass and full inertia tensor (kg, kg m^2).

What franka-sim's MuJoCo backend needs, and gets: joints named ``joint1..7``
(``arm_prefix`` infers the empty prefix from ``joint1``), bodies ``link0..7``
(``link7`` is its end-effector body) and ``link8`` (the flange, 0.107 m along
link7's z), and one geom ``linkN_collision`` per link for its self-collision
reflex (pairs three or more links apart, 50 mm margin). Pairs two links apart
are excluded from contact: on the real arm the wrist's joint limits, not a
contact, keep them apart, and the Panda hulls touch there. ``link0``/``link1``
are excluded by franka-sim itself.

Joint ranges are the URDF's ``safety_controller`` soft limits (wider than the
``<limit>`` franka-sim enforces), so MuJoCo's joint stop never acts before the
sim's own limit reflex. Friction (0.2 N m) and damping (0.003 N m s/rad) are
the URDF's; the armature (:data:`ARMATURE_KG_M2`, not in the URDF) is sized so
franka-sim's explicit 1 kHz position servo is stable.

Stdlib only, so it runs in any interpreter; :func:`check_model` (run as
``python franka_sim_model.py --check MODEL`` in franka-sim's venv) imports
mujoco and franka_sim. Nothing here downloads.
"""

from __future__ import annotations

import argparse
import hashlib
import importlib.metadata
import json
import math
import os
import shutil
import sys
import tempfile
import xml.etree.ElementTree as ET
from dataclasses import dataclass
from pathlib import Path

#: Bumped whenever the generated MJCF changes, so cached models are rebuilt.
MODEL_FORMAT = 1
#: Armature (kg m^2) per joint, joint1..7: the stand-in for the rotor inertia
#: reflected through the gearbox, which the URDF does not carry. Chosen for
#: franka-sim's explicit 1 kHz position servo (K_d = 450, 450, 350, 350, 200,
#: 200, 200 N m s/rad on qfrc_applied): it is stable only while
#: ``max eig(M(q)^-1 K_d) dt < 2``. With the Menagerie's 0.1 everywhere that
#: figure is 3.4 at franka-sim's own start pose (joint 2 = 0 aligns joints 1
#: and 3, whose counter-rotation moves almost nothing) and the servo rings into
#: a torque-saturated limit cycle; these values give <= 1.28 over 300 random
#: in-range poses.
ARMATURE_KG_M2 = (0.3, 0.3, 0.3, 0.3, 0.2, 0.2, 0.2)
#: Links that carry a collision hull, ``link0`` .. ``link7``.
ARM_LINKS = tuple(f"link{i}" for i in range(8))
#: Pairs this many links apart are excluded from contact (see module docstring).
EXCLUDED_LINK_SEPARATION = 2
#: Where example-robot-data keeps the Panda collision meshes, under its ``cmeel.prefix/share``.
PANDA_MESHES_RELATIVE = Path("example-robot-data/robots/panda_description/meshes/collision")
#: franka-sim's start pose (rad), the pose the model must be collision-free in.
START_POSE_RAD = (0.0, 0.0, 0.0, -1.57, 0.0, 1.57, 0.785)


#: Poses (rad) the model must also be free of self-collision in: the Panda ready
#: pose and three spread over the FR3's ranges.
ORDINARY_POSES = {
    "ready": (0.0, -0.785, 0.0, -2.356, 0.0, 1.571, 0.785),
    "reach": (0.5, 0.3, -0.4, -1.2, 0.6, 2.2, -0.5),
    "folded": (-1.0, 0.6, 0.8, -2.0, -1.0, 1.2, 1.5),
    "stretched": (0.0, 0.2, 0.0, -0.4, 0.0, 0.8, 0.0),
}


class ModelBuildError(RuntimeError):
    """The FR3 model cannot be built: a source file is missing or malformed."""


@dataclass(frozen=True)
class UrdfJoint:
    """One URDF joint: origin in the parent link frame (m, rad), limits (rad)."""

    name: str
    kind: str
    parent: str
    child: str
    xyz: tuple[float, float, float]
    rpy: tuple[float, float, float]
    axis: tuple[float, float, float]
    range_rad: tuple[float, float] | None
    friction_nm: float
    damping_nms: float


@dataclass(frozen=True)
class UrdfInertial:
    """Mass (kg), centre of mass (m, link frame) and inertia (kg m^2)."""

    mass: float
    xyz: tuple[float, float, float]
    rpy: tuple[float, float, float]
    inertia: tuple[float, float, float, float, float, float]  # ixx iyy izz ixy ixz iyz


def _floats(text: str | None, default: str) -> tuple[float, ...]:
    return tuple(float(v) for v in (text or default).split())


def parse_urdf(path: Path) -> tuple[list[UrdfJoint], dict[str, UrdfInertial]]:
    """The joints and link inertials of a URDF file."""
    root = ET.parse(path).getroot()
    inertials: dict[str, UrdfInertial] = {}
    for link in root.findall("link"):
        node = link.find("inertial")
        if node is None:
            continue
        origin, inertia = node.find("origin"), node.find("inertia")
        mass = node.find("mass")
        if inertia is None or mass is None:
            raise ModelBuildError(f"{path}: link {link.get('name')} has an incomplete <inertial>")
        inertials[link.get("name", "")] = UrdfInertial(
            mass=float(mass.get("value", "0")),
            xyz=_floats(None if origin is None else origin.get("xyz"), "0 0 0"),  # type: ignore[arg-type]
            rpy=_floats(None if origin is None else origin.get("rpy"), "0 0 0"),  # type: ignore[arg-type]
            inertia=tuple(float(inertia.get(k, "0")) for k in ("ixx", "iyy", "izz", "ixy", "ixz", "iyz")),  # type: ignore[arg-type]
        )
    joints = []
    for joint in root.findall("joint"):
        origin, limit = joint.find("origin"), joint.find("limit")
        soft, dyn = joint.find("safety_controller"), joint.find("dynamics")
        range_rad = None
        if soft is not None:
            range_rad = (float(soft.get("soft_lower_limit", "0")), float(soft.get("soft_upper_limit", "0")))
        elif limit is not None:
            range_rad = (float(limit.get("lower", "0")), float(limit.get("upper", "0")))
        axis = joint.find("axis")
        joints.append(UrdfJoint(
            name=joint.get("name", ""), kind=joint.get("type", "fixed"),
            parent=joint.find("parent").get("link", ""), child=joint.find("child").get("link", ""),  # type: ignore[union-attr]
            xyz=_floats(None if origin is None else origin.get("xyz"), "0 0 0"),  # type: ignore[arg-type]
            rpy=_floats(None if origin is None else origin.get("rpy"), "0 0 0"),  # type: ignore[arg-type]
            axis=_floats(None if axis is None else axis.get("xyz"), "1 0 0"),  # type: ignore[arg-type]
            range_rad=range_rad,
            friction_nm=float(dyn.get("friction", "0")) if dyn is not None else 0.0,
            damping_nms=float(dyn.get("damping", "0")) if dyn is not None else 0.0,
        ))
    return joints, inertials


def rpy_to_quat(rpy: tuple[float, float, float]) -> tuple[float, float, float, float]:
    """URDF roll-pitch-yaw (fixed axes X, Y, Z; rad) as a unit quaternion (w, x, y, z)."""
    r, p, y = (0.5 * a for a in rpy)
    cr, sr, cp, sp, cy, sy = math.cos(r), math.sin(r), math.cos(p), math.sin(p), math.cos(y), math.sin(y)
    return (cr * cp * cy + sr * sp * sy, sr * cp * cy - cr * sp * sy,
            cr * sp * cy + sr * cp * sy, cr * cp * sy - sr * sp * cy)


def rotated_inertia(inertia: tuple[float, ...], rpy: tuple[float, float, float]) -> tuple[float, ...]:
    """``R I R^T`` for the inertial frame's rotation ``R(rpy)``; (ixx iyy izz ixy ixz iyz), kg m^2."""
    ixx, iyy, izz, ixy, ixz, iyz = inertia
    tensor = ((ixx, ixy, ixz), (ixy, iyy, iyz), (ixz, iyz, izz))
    (cr, sr), (cp, sp), (cy, sy) = ((math.cos(a), math.sin(a)) for a in rpy)
    rot = ((cy * cp, cy * sp * sr - sy * cr, cy * sp * cr + sy * sr),
           (sy * cp, sy * sp * sr + cy * cr, sy * sp * cr - cy * sr),
           (-sp, cp * sr, cp * cr))
    out = [[sum(rot[i][k] * tensor[k][m] * rot[j][m] for k in range(3) for m in range(3)) for j in range(3)] for i in range(3)]
    return (out[0][0], out[1][1], out[2][2], out[0][1], out[0][2], out[1][2])


def _num(values: tuple[float, ...]) -> str:
    return " ".join(f"{v:.10g}" for v in values)


def mjcf_text(urdf: Path, mesh_files: dict[str, str]) -> str:
    """The MJCF of the FR3 arm: URDF kinematics, ``mesh_files[link]`` as collision hulls.

    ``mesh_files`` maps ``link0..link7`` to file names under the model's
    ``meshes/`` folder. Accelerometer frames (massless, no geometry) are dropped.
    """
    joints, inertials = parse_urdf(urdf)
    children: dict[str, list[UrdfJoint]] = {}
    for joint in joints:
        if "accelerometer" not in joint.child:
            children.setdefault(joint.parent, []).append(joint)
    mujoco_el = ET.Element("mujoco", model="fr3_famhri")
    ET.SubElement(mujoco_el, "compiler", angle="radian", meshdir="meshes", autolimits="true")
    asset = ET.SubElement(mujoco_el, "asset")
    for link in ARM_LINKS:
        ET.SubElement(asset, "mesh", name=f"{link}_hull", file=mesh_files[link])
    world = ET.SubElement(mujoco_el, "worldbody")

    def add_body(parent_el: ET.Element, joint: UrdfJoint) -> None:
        body = ET.SubElement(parent_el, "body", name=joint.child, pos=_num(joint.xyz), quat=_num(rpy_to_quat(joint.rpy)))
        if joint.kind in ("revolute", "continuous"):
            index = int(joint.name[-1]) - 1 if joint.name[-1:].isdigit() else 0
            attrs = {"name": joint.name, "type": "hinge", "axis": _num(joint.axis),
                     "armature": f"{ARMATURE_KG_M2[min(index, 6)]:g}", "damping": f"{joint.damping_nms:g}",
                     "frictionloss": f"{joint.friction_nm:g}"}
            if joint.range_rad is not None:
                attrs["range"] = _num(joint.range_rad)
            ET.SubElement(body, "joint", attrs)
        inertial = inertials.get(joint.child)
        if inertial is not None:
            ET.SubElement(body, "inertial", pos=_num(inertial.xyz), mass=f"{inertial.mass:.10g}",
                          fullinertia=_num(rotated_inertia(inertial.inertia, inertial.rpy)))
        if joint.child in mesh_files:
            ET.SubElement(body, "geom", name=f"{joint.child}_collision", type="mesh", mesh=f"{joint.child}_hull",
                          rgba="0.9 0.9 0.92 1")
        for child in children.get(joint.child, []):
            add_body(body, child)

    roots = children.get("base", [])
    if not roots:
        raise ModelBuildError(f"{urdf}: no joint from the 'base' link")
    for joint in roots:
        add_body(world, joint)
    contact = ET.SubElement(mujoco_el, "contact")
    for i in range(len(ARM_LINKS) - EXCLUDED_LINK_SEPARATION):
        first, second = ARM_LINKS[i], ARM_LINKS[i + EXCLUDED_LINK_SEPARATION]
        ET.SubElement(contact, "exclude", name=f"{first}_{second}_apart", body1=first, body2=second)
    ET.indent(mujoco_el)
    return ET.tostring(mujoco_el, encoding="unicode") + "\n"


def panda_mesh_dir() -> Path:
    """example-robot-data's Panda collision-mesh folder (raises ModelBuildError when absent)."""
    try:
        dist = importlib.metadata.distribution("example-robot-data")
    except importlib.metadata.PackageNotFoundError as exc:
        raise ModelBuildError("example-robot-data is not installed (pip install example-robot-data==6.0.0)") from exc
    folder = Path(str(dist.locate_file("cmeel.prefix/share"))) / PANDA_MESHES_RELATIVE
    missing = [link for link in ARM_LINKS if not (folder / f"{link}.stl").is_file()]
    if missing:
        raise ModelBuildError(f"Panda collision meshes {missing} not found under {folder}")
    return folder


def default_cache_root() -> Path:
    """``$FAMHRI_CACHE_DIR``, else ``$XDG_CACHE_HOME/famhri``, else ``~/.cache/famhri``."""
    if os.environ.get("FAMHRI_CACHE_DIR"):
        return Path(os.environ["FAMHRI_CACHE_DIR"])
    base = os.environ.get("XDG_CACHE_HOME") or str(Path.home() / ".cache")
    return Path(base) / "famhri"


def model_key(mjcf: str, mesh_dir: Path) -> str:
    """A content hash of the generated MJCF and the hulls it uses (12 hex digits)."""
    digest = hashlib.sha256(mjcf.encode())
    for link in ARM_LINKS:
        digest.update((mesh_dir / f"{link}.stl").read_bytes())
    return digest.hexdigest()[:12]


def build_model(urdf: Path, mesh_dir: Path | None = None, cache_root: Path | None = None) -> Path:
    """Write (once) and return ``<cache>/franka-sim/fr3-<key>/fr3.xml``.

    The folder is self-contained (the MJCF and a copy of the eight hulls) and
    written atomically; an existing one with the same key is reused.
    """
    if not urdf.is_file():
        raise ModelBuildError(f"franka-sim's FR3 URDF not found: {urdf}")
    mesh_dir = mesh_dir or panda_mesh_dir()
    files = {link: f"{link}.stl" for link in ARM_LINKS}
    mjcf = mjcf_text(urdf, files)
    target = (cache_root or default_cache_root()) / "franka-sim" / f"fr3-{model_key(mjcf, mesh_dir)}"
    model = target / "fr3.xml"
    if model.is_file():
        return model
    target.parent.mkdir(parents=True, exist_ok=True)
    staging = Path(tempfile.mkdtemp(prefix=".fr3-", dir=target.parent))
    try:
        (staging / "meshes").mkdir()
        for link, name in files.items():
            shutil.copyfile(mesh_dir / f"{link}.stl", staging / "meshes" / name)
        (staging / "fr3.xml").write_text(mjcf, encoding="utf-8")
        (staging / "SOURCES.json").write_text(json.dumps(
            {"urdf": str(urdf), "collision_meshes": str(mesh_dir), "format": MODEL_FORMAT}, indent=2) + "\n")
        try:
            staging.rename(target)
        except OSError:  # another process won the race: keep its copy
            shutil.rmtree(staging, ignore_errors=True)
    except BaseException:
        shutil.rmtree(staging, ignore_errors=True)
        raise
    return model


def check_model(model: Path) -> dict[str, object]:
    """Compile ``model`` the way franka-sim does and measure it (franka-sim's venv only).

    Returns the self-collision contact franka-sim's backend reports at its
    start pose and at four ordinary poses (None is required: no monitored pair
    within its 50 mm margin), the settled start pose (rad), the servo's
    stability figure ``max eig(M^-1 K_d) dt`` over those poses (< 2 required),
    and its hold: after a 0.01 rad step on every joint, the largest tracking
    error (rad) and joint speed (rad/s) over the last 0.1 s of a 1 s hold.
    """
    import mujoco  # noqa: PLC0415 - franka-sim's venv
    import numpy as np  # noqa: PLC0415
    from franka_sim import mujoco_franka_sim as mfs  # noqa: PLC0415

    sim = mfs.MujocoFrankaSim(model_path=model)
    sim.initialize_simulation()
    start_q = [round(float(v), 4) for v in sim.data.qpos[sim.arm_qpos_adr]]
    hits = {"start": sim.self_collision()}
    probe = mujoco.MjData(sim.model)
    stability, arm = 0.0, np.ix_(sim.arm_dofs_idx, sim.arm_dofs_idx)
    for name, q in {"start": START_POSE_RAD, **ORDINARY_POSES}.items():
        probe.qpos[sim.arm_qpos_adr] = q
        mujoco.mj_forward(sim.model, probe)
        mass = np.zeros((sim.model.nv, sim.model.nv))
        mujoco.mj_fullM(sim.model, mass, probe.qM)
        gains = np.linalg.solve(mass[arm], np.diag(mfs.ARM_POSITION_KD))
        stability = max(stability, float(np.linalg.eigvals(gains).real.max()) * sim.dt)
        if name != "start":
            sim.data, saved = probe, sim.data
            hits[name] = sim.self_collision()
            sim.data = saved
    target = np.asarray(START_POSE_RAD) + 0.01
    sim.update_joint_positions(target)
    errors, speeds = [], []
    for _ in range(1000):
        sim.step()
        errors.append(np.abs(sim.data.qpos[sim.arm_qpos_adr] - target).max())
        speeds.append(np.abs(sim.data.qvel[sim.arm_dofs_idx]).max())
    return {"model": str(model), "start_q": start_q,
            "self_collision": {k: None if v is None else str(v) for k, v in hits.items()},
            "servo_stability": stability,
            "hold_error_rad": float(max(errors[-100:])), "hold_speed_rad_s": float(max(speeds[-100:]))}


def main(argv: list[str] | None = None) -> int:
    """``--urdf URDF [--mesh-dir DIR] [--cache DIR]`` prints the model path; ``--check MODEL`` prints JSON."""
    parser = argparse.ArgumentParser(description="Build or check famhri's local FR3 model for franka-sim")
    parser.add_argument("--urdf", type=Path, help="franka-sim's franka_sim/models/fr3.urdf")
    parser.add_argument("--mesh-dir", type=Path, default=None, help="collision meshes (default: example-robot-data's Panda)")
    parser.add_argument("--cache", type=Path, default=None, help="cache root (default: ~/.cache/famhri)")
    parser.add_argument("--check", type=Path, default=None, help="compile MODEL with franka-sim and measure it")
    args = parser.parse_args(argv)
    if args.check is not None:
        print(json.dumps(check_model(args.check)))
        return 0
    if args.urdf is None:
        parser.error("--urdf or --check is required")
    try:
        print(build_model(args.urdf, args.mesh_dir, args.cache))
    except ModelBuildError as exc:
        print(f"error: {exc}", file=sys.stderr)
        return 2
    return 0


if __name__ == "__main__":
    sys.exit(main())
