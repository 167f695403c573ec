"""Exact distances between segments and from points to segments (the prefilter's lower bounds).

A capsule is the set of points within ``r`` of a segment, so the distance of
two capsules is ``|S_1 S_2| - r_1 - r_2`` with ``|S_1 S_2|`` the distance of
their axis segments (negative when they overlap), and the distance of a
capsule to a ball of radius ``R`` centred at ``c`` is at least
``|c S| - r - R``. Both feed the prefilter of
:mod:`famhri_rt.collision.distances`, which asks FCL only for the pairs whose
bound is below the influence distance.

Point-segment: for ``S(s) = a + s d``, ``s in [0, 1]``, and ``w = c - a`` the
foot parameter is ``s = clamp(w.d / |d|^2)`` and the distance ``|w - s d|``;
computed in numpy for all points against all segments at once.

Segment-segment (Ericson, *Real-Time Collision Detection*, 5.1.9): for
``S_1(s) = p_1 + s d_1`` and ``S_2(t) = p_2 + t d_2`` with ``r = p_1 - p_2``,
``a = d_1.d_1``, ``e = d_2.d_2``, ``b = d_1.d_2``, ``c = d_1.r``,
``f = d_2.r``, the closest points of the two lines are at
``s = (b f - c e) / (a e - b^2)``; clamped to ``[0, 1]`` (``s = 0`` for
parallel segments, ``a e - b^2 = 0``), then ``t = (b s + f) / e``; if ``t``
leaves ``[0, 1]`` it is clamped and ``s`` recomputed as the parameter of the
point of ``S_1`` closest to that end, ``s = clamp((b t - c) / a)``. The
clamped pair minimises the convex ``|S_1(s) - S_2(t)|^2`` on the unit square.
This one runs on Python floats, one pair at a time: the prefilter needs it for
the two or three self pairs that pass the bounding-sphere test, where a
vectorised numpy version (some 25 array operations) costs several times more.
"""

from __future__ import annotations

import math

import numpy as np


def point_segment_distance_sq(c: np.ndarray, a: np.ndarray, d: np.ndarray, inv_len2: np.ndarray) -> np.ndarray:
    """Squared distances ``(n_c, n_s)`` (m^2) of points ``c`` (n_c, 3) to the segments
    ``a + s d`` (``a``, ``d``: (n_s, 3); ``inv_len2 = 1 / |d|^2``: (n_s,))."""
    w = c[:, None, :] - a[None]
    s = np.einsum("okj,kj->ok", w, d)
    s *= inv_len2
    np.maximum(s, 0.0, out=s)
    np.minimum(s, 1.0, out=s)
    w -= s[..., None] * d
    return np.einsum("okj,okj->ok", w, w)


def segment_distance(p1: list[float], q1: list[float], p2: list[float], q2: list[float]) -> float:
    """Distance (m) between the segments ``[p1, q1]`` and ``[p2, q2]`` (3-sequences of floats)."""
    d1x, d1y, d1z = q1[0] - p1[0], q1[1] - p1[1], q1[2] - p1[2]
    d2x, d2y, d2z = q2[0] - p2[0], q2[1] - p2[1], q2[2] - p2[2]
    rx, ry, rz = p1[0] - p2[0], p1[1] - p2[1], p1[2] - p2[2]
    a = d1x * d1x + d1y * d1y + d1z * d1z
    e = d2x * d2x + d2y * d2y + d2z * d2z
    b = d1x * d2x + d1y * d2y + d1z * d2z
    c = d1x * rx + d1y * ry + d1z * rz
    f = d2x * rx + d2y * ry + d2z * rz
    if a <= 1e-18 and e <= 1e-18:  # two points
        s = t = 0.0
    elif a <= 1e-18:  # the first segment is a point
        s, t = 0.0, min(max(f / e, 0.0), 1.0)
    elif e <= 1e-18:  # the second segment is a point
        s, t = min(max(-c / a, 0.0), 1.0), 0.0
    else:
        den = a * e - b * b
        s = min(max((b * f - c * e) / den, 0.0), 1.0) if den > 1e-12 * a * e else 0.0
        t = (b * s + f) / e
        if t < 0.0:
            t, s = 0.0, min(max(-c / a, 0.0), 1.0)
        elif t > 1.0:
            t, s = 1.0, min(max((b - c) / a, 0.0), 1.0)
    x, y, z = rx + s * d1x - t * d2x, ry + s * d1y - t * d2y, rz + s * d1z - t * d2z
    return math.sqrt(x * x + y * y + z * z)
