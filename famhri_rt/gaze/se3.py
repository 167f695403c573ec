"""Rigid transforms on SE(3), vectorised over leading axes with numpy.

Conventions
-----------
A pose ``T_a_b`` is a 4x4 homogeneous matrix that maps points from frame ``b`` to
frame ``a``: ``p_a = T_a_b @ p_b``; composition is ``T_a_c = T_a_b @ T_b_c``.
Every function accepts stacks: ``(..., 4, 4)`` poses, ``(..., 3)`` vectors.
Translations are in metres, angles in radians.

Tangent vectors are twists ``xi = (upsilon, omega)`` (translation part first, as in
Sophus): ``exp(xi) = [[exp_SO3(omega), V(omega) upsilon], [0, 1]]`` with

    V(w) = I + (1 - cos t)/t^2 [w]x + (t - sin t)/t^3 [w]x^2,   t = |w|,

so ``log`` returns ``omega = log_SO3(R)`` and ``upsilon = V(omega)^-1 t``. This is
the interpolation the official Aria tools use for head poses:
``T(alpha) = T0 @ exp(alpha * log(T0^-1 @ T1))``.
"""

from __future__ import annotations

import numpy as np
from numpy.typing import NDArray

FloatArray = NDArray[np.float64]

_SMALL = 1e-8  # below this |v| of a quaternion, so3_log uses its first-order limit
_TAYLOR = 1e-3  # below this angle (rad) the coefficients of exp/V use their Taylor series


def skew(w: FloatArray) -> FloatArray:
    """``[w]x``, the (..., 3, 3) cross-product matrix of (..., 3) vectors."""
    w = np.asarray(w, dtype=float)
    z = np.zeros(w.shape[:-1])
    x, y, c = w[..., 0], w[..., 1], w[..., 2]
    return np.stack([np.stack([z, -c, y], -1), np.stack([c, z, -x], -1), np.stack([-y, x, z], -1)], -2)


def quat_to_rot(q_xyzw: FloatArray) -> FloatArray:
    """Rotation matrices (..., 3, 3) from quaternions (..., 4) ordered x, y, z, w (normalised here)."""
    q = np.asarray(q_xyzw, dtype=float)
    q = q / np.linalg.norm(q, axis=-1, keepdims=True)
    x, y, z, w = q[..., 0], q[..., 1], q[..., 2], q[..., 3]
    return np.stack(
        [
            np.stack([1 - 2 * (y * y + z * z), 2 * (x * y - z * w), 2 * (x * z + y * w)], -1),
            np.stack([2 * (x * y + z * w), 1 - 2 * (x * x + z * z), 2 * (y * z - x * w)], -1),
            np.stack([2 * (x * z - y * w), 2 * (y * z + x * w), 1 - 2 * (x * x + y * y)], -1),
        ],
        -2,
    )


def rot_to_quat(R: FloatArray) -> FloatArray:
    """Unit quaternions (..., 4) ordered x, y, z, w with w >= 0 (Shepperd's method, stable near pi)."""
    R = np.asarray(R, dtype=float)
    m = R.reshape(-1, 3, 3)
    tr = np.trace(m, axis1=1, axis2=2)
    diag = np.stack([m[:, 0, 0], m[:, 1, 1], m[:, 2, 2]], -1)
    q = np.empty((m.shape[0], 4))
    pick = np.argmax(np.concatenate([tr[:, None], diag], -1), -1)  # 0: trace largest, 1..3: a diagonal entry
    for k in range(4):
        s = pick == k
        if not np.any(s):
            continue
        a = m[s]
        if k == 0:
            r = np.sqrt(1.0 + tr[s]) * 2.0
            q[s] = np.stack([(a[:, 2, 1] - a[:, 1, 2]) / r, (a[:, 0, 2] - a[:, 2, 0]) / r,
                             (a[:, 1, 0] - a[:, 0, 1]) / r, 0.25 * r], -1)
        else:
            i = k - 1
            j, l = (i + 1) % 3, (i + 2) % 3
            r = np.sqrt(1.0 + a[:, i, i] - a[:, j, j] - a[:, l, l]) * 2.0
            v = np.empty((a.shape[0], 4))
            v[:, i] = 0.25 * r
            v[:, j] = (a[:, j, i] + a[:, i, j]) / r
            v[:, l] = (a[:, l, i] + a[:, i, l]) / r
            v[:, 3] = (a[:, l, j] - a[:, j, l]) / r
            q[s] = v
    q *= np.where(q[:, 3:4] < 0, -1.0, 1.0)
    q /= np.linalg.norm(q, axis=-1, keepdims=True)
    return q.reshape(R.shape[:-2] + (4,))


def make_pose(R: FloatArray, t: FloatArray) -> FloatArray:
    """Homogeneous (..., 4, 4) poses from rotations (..., 3, 3) and translations (..., 3)."""
    R = np.asarray(R, dtype=float)
    t = np.asarray(t, dtype=float)
    shape = np.broadcast_shapes(R.shape[:-2], t.shape[:-1])
    T = np.zeros(shape + (4, 4))
    T[..., :3, :3] = R
    T[..., :3, 3] = t
    T[..., 3, 3] = 1.0
    return T


def inverse(T: FloatArray) -> FloatArray:
    """``T^-1`` for rigid (..., 4, 4) poses: ``[[R^T, -R^T t], [0, 1]]``."""
    T = np.asarray(T, dtype=float)
    Rt = np.swapaxes(T[..., :3, :3], -1, -2)
    return make_pose(Rt, -np.einsum("...ij,...j->...i", Rt, T[..., :3, 3]))


def transform_points(T: FloatArray, p: FloatArray) -> FloatArray:
    """``T @ p`` for (..., 4, 4) poses and (..., 3) points (broadcast)."""
    T = np.asarray(T, dtype=float)
    return np.einsum("...ij,...j->...i", T[..., :3, :3], np.asarray(p, dtype=float)) + T[..., :3, 3]


def so3_exp(w: FloatArray) -> FloatArray:
    """Rodrigues: ``exp([w]x) = I + sin t/t [w]x + (1 - cos t)/t^2 [w]x^2``, ``t = |w|``."""
    w = np.asarray(w, dtype=float)
    t = np.linalg.norm(w, axis=-1)
    small = t < _TAYLOR
    ts = np.where(small, 1.0, t)
    a = np.where(small, 1.0 - t**2 / 6.0 + t**4 / 120.0, np.sin(ts) / ts)
    b = np.where(small, 0.5 - t**2 / 24.0 + t**4 / 720.0, (1.0 - np.cos(ts)) / ts**2)
    W = skew(w)
    return np.eye(3) + a[..., None, None] * W + b[..., None, None] * (W @ W)


def so3_log(R: FloatArray) -> FloatArray:
    """Rotation vectors (..., 3) with ``so3_exp(so3_log(R)) == R``; angle in [0, pi]."""
    q = rot_to_quat(R)
    v, w = q[..., :3], q[..., 3]
    n = np.linalg.norm(v, axis=-1)
    small = n < _SMALL
    # angle = 2 atan2(|v|, w); rotation vector = angle * v / |v|  (-> 2 v / w as |v| -> 0)
    k = np.where(small, 2.0 / np.where(small, w, 1.0), 2.0 * np.arctan2(n, w) / np.where(small, 1.0, n))
    return k[..., None] * v


def _v_coefficients(t: FloatArray) -> tuple[FloatArray, FloatArray]:
    """The scalars ``b, c`` of ``V = I + b [w]x + c [w]x^2`` for angle ``t``."""
    small = t < _TAYLOR
    ts = np.where(small, 1.0, t)
    b = np.where(small, 0.5 - t**2 / 24.0 + t**4 / 720.0, (1.0 - np.cos(ts)) / ts**2)
    c = np.where(small, 1.0 / 6.0 - t**2 / 120.0 + t**4 / 5040.0, (ts - np.sin(ts)) / ts**3)
    return b, c


def se3_exp(xi: FloatArray) -> FloatArray:
    """Poses (..., 4, 4) from twists (..., 6) = (upsilon, omega)."""
    xi = np.asarray(xi, dtype=float)
    u, w = xi[..., :3], xi[..., 3:]
    b, c = _v_coefficients(np.linalg.norm(w, axis=-1))
    W = skew(w)
    V = np.eye(3) + b[..., None, None] * W + c[..., None, None] * (W @ W)
    return make_pose(so3_exp(w), np.einsum("...ij,...j->...i", V, u))


def se3_log(T: FloatArray) -> FloatArray:
    """Twists (..., 6) = (upsilon, omega) with ``se3_exp(se3_log(T)) == T``.

    ``V^-1 = I - [w]x / 2 + (1/t^2) (1 - t sin t / (2 (1 - cos t))) [w]x^2``
    (coefficient 1/12 + t^2/720 + t^4/30240 near zero).
    """
    T = np.asarray(T, dtype=float)
    w = so3_log(T[..., :3, :3])
    t = np.linalg.norm(w, axis=-1)
    small = t < 10 * _TAYLOR
    ts = np.where(small, 1.0, t)
    d = np.where(small, 1.0 / 12.0 + t**2 / 720.0 + t**4 / 30240.0,
                 (1.0 - ts * np.sin(ts) / (2.0 * (1.0 - np.cos(ts)))) / ts**2)
    W = skew(w)
    Vinv = np.eye(3) - 0.5 * W + d[..., None, None] * (W @ W)
    return np.concatenate([np.einsum("...ij,...j->...i", Vinv, T[..., :3, 3]), w], -1)


def interpolate(T0: FloatArray, T1: FloatArray, alpha: FloatArray) -> FloatArray:
    """Geodesic interpolation ``T0 @ exp(alpha * log(T0^-1 @ T1))`` (alpha 0 gives T0, 1 gives T1)."""
    alpha = np.asarray(alpha, dtype=float)
    delta = se3_log(inverse(T0) @ np.asarray(T1, dtype=float))
    return np.asarray(T0, dtype=float) @ se3_exp(alpha[..., None] * delta)
