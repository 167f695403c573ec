"""Plane geometry in image pixels: distances from points to boxes and polygons.

Everything here works on 2D image coordinates ``(u, v)`` in pixels (px), u to
the right, v down, as the detections and the projected gaze points use them.

The distance from a point ``p`` to a region ``R`` (a mask polygon or a box) is

    d(p, R) = 0                          if p lies inside R (or on its boundary)
    d(p, R) = min_{q on boundary(R)} ||p - q||   otherwise,

so it measures how far the point is *outside* the region: this is the
"distance from the mask boundary" of conflict rule C1, with the inside counted
as 0 (a gaze point on the object is as close as it can be).
"""

from __future__ import annotations

import numpy as np

__all__ = [
    "box_centre",
    "point_box_distance",
    "point_polygon_distance",
    "point_in_polygon",
    "pairwise_distances",
]


def box_centre(box: np.ndarray) -> np.ndarray:
    """Centre ``((x0 + x1) / 2, (y0 + y1) / 2)`` of a box ``[x0, y0, x1, y1]`` (px).

    The paper takes this midpoint as the object position p_g_i.
    """
    b = np.asarray(box, dtype=float)
    return np.array([(b[0] + b[2]) / 2.0, (b[1] + b[3]) / 2.0])


def point_box_distance(points: np.ndarray, box: np.ndarray) -> np.ndarray:
    """Distance (px) from each point to an axis-aligned box ``[x0, y0, x1, y1]``; 0 inside.

    For ``points`` of shape (N, 2) returns shape (N,); a single point (2,) gives a
    0-d array. Per axis the gap is ``max(x0 - x, 0, x - x1)``; the distance is
    the Euclidean norm of the two gaps.
    """
    p = np.asarray(points, dtype=float)
    x0, y0, x1, y1 = (float(c) for c in np.asarray(box, dtype=float))
    gx = np.maximum(np.maximum(x0 - p[..., 0], 0.0), p[..., 0] - x1)
    gy = np.maximum(np.maximum(y0 - p[..., 1], 0.0), p[..., 1] - y1)
    return np.hypot(gx, gy)


def point_in_polygon(points: np.ndarray, polygon: np.ndarray) -> np.ndarray:
    """Even-odd (crossing number) test: True where a point lies inside ``polygon``.

    ``polygon`` is (K, 2), K >= 3, vertices in order (either orientation, closed
    implicitly). Points exactly on an edge may fall on either side; callers that
    need "on the boundary counts as inside" combine this with the edge distance
    (see :func:`point_polygon_distance`).
    """
    p = np.atleast_2d(np.asarray(points, dtype=float))
    poly = np.asarray(polygon, dtype=float)
    a = poly
    b = np.roll(poly, -1, axis=0)
    px = p[:, 0:1]
    py = p[:, 1:2]
    ay, by = a[None, :, 1], b[None, :, 1]
    ax, bx = a[None, :, 0], b[None, :, 0]
    straddles = (ay > py) != (by > py)
    dy = np.where(by - ay == 0.0, 1.0, by - ay)
    x_cross = ax + (py - ay) * (bx - ax) / dy
    crossings = np.sum(straddles & (px < x_cross), axis=1)
    return crossings % 2 == 1


def _point_segments_distance(points: np.ndarray, a: np.ndarray, b: np.ndarray) -> np.ndarray:
    """Distance from each of N points to the nearest of K segments ``a_k b_k`` (px), shape (N,)."""
    ab = b - a  # (K, 2)
    ab2 = np.einsum("ij,ij->i", ab, ab)
    ab2 = np.where(ab2 == 0.0, 1.0, ab2)
    ap = points[:, None, :] - a[None, :, :]  # (N, K, 2)
    t = np.clip(np.einsum("nkj,kj->nk", ap, ab) / ab2[None, :], 0.0, 1.0)
    closest = a[None, :, :] + t[..., None] * ab[None, :, :]
    d = np.linalg.norm(points[:, None, :] - closest, axis=2)
    return d.min(axis=1)


def point_polygon_distance(points: np.ndarray, polygon: np.ndarray) -> np.ndarray:
    """Distance (px) from each point to a polygon region; 0 inside or on the boundary.

    ``d = 0`` if the point is inside (even-odd rule), else the distance to the
    nearest edge. ``points`` (N, 2) gives (N,); a single point (2,) gives a 0-d
    array. ``polygon`` needs at least 3 vertices.
    """
    p_in = np.asarray(points, dtype=float)
    single = p_in.ndim == 1
    p = np.atleast_2d(p_in)
    poly = np.asarray(polygon, dtype=float)
    if poly.ndim != 2 or poly.shape[0] < 3 or poly.shape[1] != 2:
        raise ValueError("a polygon needs at least 3 vertices (K, 2)")
    edge = _point_segments_distance(p, poly, np.roll(poly, -1, axis=0))
    inside = point_in_polygon(p, poly)
    d = np.where(inside, 0.0, edge)
    return d[0] if single else d


def pairwise_distances(points: np.ndarray) -> np.ndarray:
    """Euclidean distance matrix ``D[i, j] = ||p_i - p_j||`` (px) of (N, 2) points, shape (N, N)."""
    p = np.asarray(points, dtype=float)
    diff = p[:, None, :] - p[None, :, :]
    return np.sqrt(np.einsum("ijk,ijk->ij", diff, diff))
