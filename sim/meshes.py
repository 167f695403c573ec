"""Textured visual meshes: surfaces of revolution and flat discs.

MuJoCo maps a 2D texture onto a mesh through per-vertex texture coordinates;
its primitive cylinders and spheres have no usable wrap-around mapping, so the
objects are drawn with meshes made here and collide through primitives.

A *lathe* turns a profile ``[(r_0, z_0), ..., (r_{m-1}, z_{m-1})]`` (m, in the
object frame, z up) about the z axis in ``n`` segments. Vertex ``(i, j)`` sits at
``(r_j cos a_i, r_j sin a_i, z_j)``; its texture
coordinate is ``u = i / n`` (angle; ``a_i = angle0 + 2 pi i / n``) and ``v = s_j / s_total`` (arc length along
the profile, 0 at the first profile point, top of the image), so a texture of
aspect ``2 pi r : s_total`` wraps without distortion. The seam column ``i = n``
repeats ``i = 0`` with ``u = 1``.
"""

from __future__ import annotations

from dataclasses import dataclass

import numpy as np


@dataclass(frozen=True)
class MeshData:
    """Flat arrays in the layout MjSpec wants: xyz per vertex, uv per vertex, 3 indices per face."""

    vertices: np.ndarray  # (V, 3) float, m
    texcoords: np.ndarray  # (V, 2) float in [0, 1]
    faces: np.ndarray  # (F, 3) int, counter-clockwise seen from outside
    normals: np.ndarray  # (V, 3) unit vectors


def lathe(profile: np.ndarray | list[tuple[float, float]], n: int = 48, angle0: float = 0.0) -> MeshData:
    """Surface of revolution of ``profile`` (see the module docstring).

    The profile runs so that the outside of the surface is on the left of the
    direction of travel in the (r, z) half plane, r to the right and z up (a
    cup's outer wall runs from the rim down, a pawn from its top pole outwards
    and down). Normals are the profile's 2D normals ``(-dz, dr)`` turned about
    z. Faces of zero area (at a pole, ``r = 0``) are dropped.
    """
    prof = np.asarray(profile, dtype=float)
    if prof.ndim != 2 or prof.shape[1] != 2 or len(prof) < 2:
        raise ValueError("profile must be a list of at least two (r, z) points")
    seg = np.linalg.norm(np.diff(prof, axis=0), axis=1)
    s = np.concatenate([[0.0], np.cumsum(seg)])
    v = s / s[-1]
    # 2D normal of the profile at each point: tangent (dr, dz) turned by -90 deg
    tangent = np.gradient(prof, s, axis=0)
    n2 = np.stack([-tangent[:, 1], tangent[:, 0]], axis=1)
    n2 /= np.maximum(np.linalg.norm(n2, axis=1, keepdims=True), 1e-12)
    angles = angle0 + 2.0 * np.pi * np.arange(n + 1) / n
    ca, sa = np.cos(angles)[:, None], np.sin(angles)[:, None]
    r, z = prof[:, 0][None, :], prof[:, 1][None, :]
    verts = np.stack([r * ca, r * sa, np.broadcast_to(z, (n + 1, len(prof)))], axis=-1).reshape(-1, 3)
    normals = np.stack(
        [n2[:, 0][None, :] * ca, n2[:, 0][None, :] * sa, np.broadcast_to(n2[:, 1][None, :], (n + 1, len(prof)))],
        axis=-1,
    ).reshape(-1, 3)
    u = np.broadcast_to((np.arange(n + 1) / n)[:, None], (n + 1, len(prof)))
    tex = np.stack([u, np.broadcast_to(v[None, :], (n + 1, len(prof)))], axis=-1).reshape(-1, 2)
    m = len(prof)
    faces = []
    for i in range(n):
        for j in range(m - 1):
            a, b = i * m + j, (i + 1) * m + j  # this and the next column, profile point j
            if prof[j + 1, 0] > 0.0:
                faces.append((a, a + 1, b + 1))
            if prof[j, 0] > 0.0:
                faces.append((a, b + 1, b))
    return MeshData(verts, tex, np.asarray(faces, dtype=int), normals)


def disc(radius: float, z: float, n: int = 48, up: bool = True) -> MeshData:
    """Flat disc of ``radius`` (m) at height ``z``, planar texture coordinates.

    ``u = 0.5 + x / (2 r)``, ``v = 0.5 - y / (2 r)``: the image lies on the disc
    as seen from above with its top towards +y. ``up`` sets the side that faces
    outwards (+z when True).
    """
    angles = 2.0 * np.pi * np.arange(n) / n
    ring = np.stack([radius * np.cos(angles), radius * np.sin(angles), np.full(n, z)], axis=1)
    verts = np.vstack([[0.0, 0.0, z], ring])
    tex = np.stack([0.5 + verts[:, 0] / (2 * radius), 0.5 - verts[:, 1] / (2 * radius)], axis=1)
    faces = np.array([(0, 1 + i, 1 + (i + 1) % n) for i in range(n)], dtype=int)
    if not up:
        faces = faces[:, ::-1]
    normals = np.tile([0.0, 0.0, 1.0 if up else -1.0], (n + 1, 1))
    return MeshData(verts, tex, faces, normals)


def merge(*parts: MeshData) -> MeshData:
    """One mesh made of several (texture coordinates kept)."""
    verts, tex, faces, normals = [], [], [], []
    offset = 0
    for p in parts:
        verts.append(p.vertices)
        tex.append(p.texcoords)
        normals.append(p.normals)
        faces.append(p.faces + offset)
        offset += len(p.vertices)
    return MeshData(np.vstack(verts), np.vstack(tex), np.vstack(faces), np.vstack(normals))


def remap_v(mesh: MeshData, v0: float, v1: float) -> MeshData:
    """The same mesh with texture ``v`` squeezed into ``[v0, v1]`` (to share one image)."""
    tex = mesh.texcoords.copy()
    tex[:, 1] = v0 + (v1 - v0) * tex[:, 1]
    return MeshData(mesh.vertices, tex, mesh.faces, mesh.normals)
