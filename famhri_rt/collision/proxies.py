"""Capsule proxies of the Panda's links, fitted to the URDF's collision geometry.

One capsule per body: ``panda_link0`` ... ``panda_link7`` and ``panda_hand``
from their collision STL meshes, and one per finger from the corners of its
collision boxes. Every mesh vertex (every box corner) lies inside its capsule
(see :mod:`famhri_rt.collision.capsule`), so a positive capsule distance
implies a positive mesh distance. Capsules are expressed in the body frame of
the reduced 7-DoF model, where both fingers are locked at 0; a finger's capsule
is shifted by ``+-w/2`` along its joint axis (hand y) for an opening ``w`` (m)
when posed.

Self-collision pairs: all pairs except those the example-robot-data SRDF
disables (adjacent or never colliding) and those whose capsules already touch
at the ready pose (the conservative proxies of neighbouring links overlap).
"""

from __future__ import annotations

import xml.etree.ElementTree as ET
from dataclasses import dataclass
from functools import cache

import numpy as np
import pinocchio as pin

from famhri_rt.assets import panda_urdf, share_dir
from famhri_rt.collision.capsule import Capsule, fit_capsule
from famhri_rt.collision.stl import read_binary_stl, unique_vertices

BODIES: tuple[str, ...] = tuple(f"panda_link{i}" for i in range(8)) + ("panda_hand", "panda_leftfinger",
                                                                        "panda_rightfinger")
SRDF_RELATIVE = "example-robot-data/robots/panda_description/srdf/panda.srdf"
FINGER_SIGN = {"panda_leftfinger": 1.0, "panda_rightfinger": -1.0}


@dataclass(frozen=True)
class LinkProxy:
    """A capsule attached to the body frame ``frame`` (name in the Pinocchio model).

    ``finger_sign`` is +1/-1 for the fingers (shifted by ``sign * w / 2`` along the
    frame's y axis for an opening ``w``), 0 otherwise. ``vertices`` (m, body
    frame) are the geometry points the capsule was fitted to.
    """

    frame: str
    capsule: Capsule
    finger_sign: float
    vertices: np.ndarray


def _box_corners(half: np.ndarray) -> np.ndarray:
    s = np.array([[x, y, z] for x in (-1, 1) for y in (-1, 1) for z in (-1, 1)], dtype=float)
    return s * half


def body_vertices() -> dict[str, np.ndarray]:
    """Collision-geometry points of each body, in its body frame (m)."""
    model = pin.buildModelFromUrdf(str(panda_urdf()))
    geom = pin.buildGeomFromUrdf(model, str(panda_urdf()), pin.GeometryType.COLLISION,
                                 package_dirs=[str(share_dir())])
    out: dict[str, list[np.ndarray]] = {name: [] for name in BODIES}
    for g in geom.geometryObjects:
        frame = model.frames[g.parentFrame]
        if frame.name not in out:
            continue
        if g.meshPath and str(g.meshPath).lower().endswith(".stl"):
            pts = unique_vertices(read_binary_stl(g.meshPath)) * np.asarray(g.meshScale)
        else:
            pts = _box_corners(np.asarray(g.geometry.halfSide))
        # geometry placement is relative to the parent joint; express in the body frame
        M = frame.placement.inverse() * g.placement
        out[frame.name].append(pts @ M.rotation.T + M.translation)
    return {k: np.vstack(v) for k, v in out.items() if v}


@cache
def panda_proxies(pad: float = 0.0) -> tuple[LinkProxy, ...]:
    """The fitted capsules of every body (cached; ``pad`` in m)."""
    verts = body_vertices()
    return tuple(LinkProxy(name, fit_capsule(verts[name], pad), FINGER_SIGN.get(name, 0.0), verts[name])
                 for name in BODIES)


def srdf_disabled_pairs() -> set[frozenset[str]]:
    """Pairs of bodies the SRDF of example-robot-data disables."""
    root = ET.parse(share_dir() / SRDF_RELATIVE).getroot()
    return {frozenset((e.get("link1"), e.get("link2"))) for e in root.iter("disable_collisions")}
