"""The capsule poses and their per-tick motion as one compiled casadi function, in place.

:class:`~famhri_rt.collision.posed.CapsulePoser` poses every capsule with one
matrix product ``P [G_0; G_1; ...]`` (its module doc): row ``r`` of capsule
``i`` (end points ``a``, ``b``, the midpoint, the three axes of its FCL frame)
is ``[p_r^T w_r] G_j``, ``G_j = [R_j^T; t_j^T]`` the placement of its joint
``j`` (``w_r = 1`` for a point, 0 for an axis), and the finger capsules' points
move by ``w/2 * sign * e_y`` with the opening ``w`` (m). The distance field
then needs each capsule's motion since the last tick,

    m_i = max(|a_i - a_i^-|, |b_i - b_i^-|)    (m; every point of the capsule moves at most m_i),

for its lower bounds. This function does both from Pinocchio's ``data.oMi``
(read in place: ``nj`` placements of 12 doubles, the column-major rotation
then the translation), the opening and the previous end points, writing the
poser's point buffer and the field's motion array in place: one call where
the numpy path takes a product and five element-wise calls. Only the non-zero
block ``P_i`` of each capsule enters the graph (the rows of the other joints
are structural zeros). Same arithmetic as the numpy path up to summation
order (the tests compare them).
"""

from __future__ import annotations

import casadi as ca
import numpy as np

from famhri_rt.ik.compiled import bind, compiled


def build_pose_function(P0: np.ndarray, joint: np.ndarray, sign: np.ndarray, ey: np.ndarray,
                        n_joints: int) -> ca.Function:
    """The function for the poser's rows ``P0`` (n, 6, 4) at zero opening, joints, finger signs and axes."""
    n = len(joint)
    G_in, w_in, prev_in = ca.SX.sym("oMi", 12 * n_joints), ca.SX.sym("width"), ca.SX.sym("prev_ends", 6 * n)
    points, motion = [], []
    for i in range(n):
        j = int(joint[i])
        R = ca.reshape(G_in[12 * j:12 * j + 9], 3, 3)  # column-major
        t = G_in[12 * j + 9:12 * j + 12]
        shift = 0.5 * w_in * float(sign[i]) * ey[i]
        rows = []
        for r in range(6):
            p = P0[i, r, :3] + (shift if r < 3 and sign[i] != 0 else 0.0)
            rows.append(ca.mtimes(R, p) + (t if P0[i, r, 3] else 0.0))
        points.extend(rows)
        da = rows[0] - prev_in[6 * i:6 * i + 3]
        db = rows[1] - prev_in[6 * i + 3:6 * i + 6]
        motion.append(ca.sqrt(ca.fmax(ca.sumsqr(da), ca.sumsqr(db))))
    return ca.Function("capsule_poses", [G_in, w_in, prev_in], [ca.vertcat(*points), ca.vertcat(*motion)],
                       ["oMi", "width", "prev_ends"], ["points", "motion"])


class PoseKernel:
    """The bound function: ``oMi`` memory and ``prev_ends`` read, ``points`` and ``motion`` written, in place."""

    def __init__(self, fn: ca.Function, oMi_flat: np.ndarray, prev_ends: np.ndarray, points: np.ndarray,
                 motion: np.ndarray) -> None:
        self.fn = compiled(fn)
        self.width = np.zeros(1)
        flats = [oMi_flat, self.width, prev_ends.reshape(-1), points.reshape(-1), motion]
        if not all(np.shares_memory(f, a) for f, a in zip(flats[2:4], (prev_ends, points))):
            raise ValueError("the pose kernel needs C-contiguous buffers")
        self._keep = flats
        self._buf, self._eval = bind(self.fn, flats[:3], flats[3:])

    def __call__(self, width: float) -> None:
        """Pose every capsule at opening ``width`` (m) and write the motions."""
        self.width[0] = width
        self._eval()
