"""The damper rows of the closest witnesses as one casadi function, read and written in place.

:meth:`~famhri_rt.collision.distances.DistanceField.damper_rows` turns the
``m`` closest witnesses into the rows ``J_n = n^T (J_a(p_a) - J_b(p_b))`` of
the QP. Per used row ``r < k`` (``k`` the number of witnesses taken) with
witness points ``p_a`` (robot) and ``p_b`` (other body), signed distance
``d`` (m), and the numbers ``j_a``, ``j_b`` of joints that move each body
(``j_b = 0`` for a static obstacle), the function computes

    n = (p_a - p_b) / (sign(d) |p_a - p_b|)             (unit normal, sign(0) = +1)
    J_n[c] = (n . v_c + (p_a x n) . w_c) ([c < j_a] - [c < j_b])

from the world-convention joint Jacobian ``[v_c; w_c]`` (Pinocchio's
``data.J``, read in place), as the numpy path does (see its docstring for why
one cross product per row suffices). Unused rows are zero. The witness arrays
(:class:`~famhri_rt.collision.witnesses.WitnessArrays`' first ``m`` rows)
are read in place; ``j_a``, ``j_b`` are gathered by the caller. The outputs are
the :class:`~famhri_rt.ik.dampers.DamperRows` arrays themselves (the QP's
kernel reads them in place in turn) and a flag: 0 when a used row has touching
witness points (``|p_a - p_b| < 1e-9`` m, where the normal comes from the
bodies' centres) or a non-finite entry, for which the caller takes the numpy path.
"""

from __future__ import annotations

import casadi as ca
import numpy as np

from famhri_rt.ik.compiled import bind, compiled
from famhri_rt.ik.dampers import DamperRows

_N = 7


def build_row_function(m: int) -> ca.Function:
    """The casadi function of :mod:`row_kernel` for ``m`` rows."""
    Jw_in = ca.SX.sym("J_w", 6 * _N)
    pa_in, pb_in = ca.SX.sym("p_robot", 3 * m), ca.SX.sym("p_other", 3 * m)
    d_in, ja_in, jb_in = ca.SX.sym("distance", m), ca.SX.sym("j_robot", m), ca.SX.sym("j_other", m)
    k_in = ca.SX.sym("count")
    Jw = ca.reshape(Jw_in, 6, _N)
    rates, dists, ok = [], [], 1
    for r in range(m):
        used = r < k_in
        pa, pb, d = pa_in[3 * r:3 * r + 3], pb_in[3 * r:3 * r + 3], d_in[r]
        v = pa - pb
        s = ca.sqrt(ca.sumsqr(v))
        n = v / ca.if_else(d < 0, -s, s)
        X = ca.vertcat(n, ca.cross(pa, n))
        mask = [ca.if_else(c < ja_in[r], 1.0, 0.0) - ca.if_else(c < jb_in[r], 1.0, 0.0) for c in range(_N)]
        row = ca.vertcat(*[ca.dot(X, Jw[:, c]) * mask[c] for c in range(_N)])
        finite = ca.fabs(ca.sum1(row) + d) < np.inf
        ok = ca.logic_and(ok, ca.logic_or(ca.logic_not(used), ca.logic_and(s >= 1e-9, finite)))
        rates.append(ca.if_else(used, row, ca.SX.zeros(_N)))
        dists.append(ca.if_else(used, d, np.inf))
    return ca.Function("damper_rows", [Jw_in, pa_in, pb_in, d_in, ja_in, jb_in, k_in],
                       [ca.vertcat(*rates), ca.vertcat(*dists), ok],
                       ["J_w", "p_robot", "p_other", "distance", "j_robot", "j_other", "count"],
                       ["rate", "distance_out", "ok"])


class RowKernel:
    """The bound function for one :class:`DamperRows` ``out`` (capacity ``m``) and one ``data.J``.

    :meth:`bind` (re)binds the witness arrays, which a growing
    :class:`~famhri_rt.collision.witnesses.WitnessArrays` replaces; :meth:`__call__` evaluates
    for ``count`` rows and returns the flag.
    """

    def __init__(self, J_w: np.ndarray, out: DamperRows) -> None:
        m = out.capacity
        self.m, self.out = m, out
        self.fn = compiled(build_row_function(m))
        self.j_robot, self.j_other = np.zeros(m), np.zeros(m)
        self._count, self._ok = np.zeros(1), np.zeros(1)
        self._keep = [J_w.ravel(order="F"), self.j_robot, self.j_other, self._count, out.rate.reshape(-1),
                      out.distance, self._ok]
        if not np.shares_memory(self._keep[0], J_w) or not np.shares_memory(self._keep[4], out.rate):
            raise ValueError("the row kernel needs arrays it can read and write in place")
        # the witness inputs (1-3) are bound later (:meth:`bind`)
        self._buf, self._eval = bind(self.fn, {0: self._keep[0], 4: self.j_robot, 5: self.j_other, 6: self._count},
                                     [self._keep[4], out.distance, self._ok])
        self.bound_to: np.ndarray | None = None
        self._witness_views: list[np.ndarray] = []

    def bind(self, p_robot: np.ndarray, p_other: np.ndarray, distance: np.ndarray) -> None:
        """Read the first ``m`` rows of these witness arrays (each at least ``m`` rows, C-contiguous)."""
        m = self.m
        views = [p_robot[:m].reshape(-1), p_other[:m].reshape(-1), distance[:m]]
        if any(not np.shares_memory(v, a) for v, a in zip(views, (p_robot, p_other, distance))):
            raise ValueError("witness arrays must be C-contiguous")
        for i, v in enumerate(views, start=1):
            self._buf.set_arg(i, memoryview(v))
        self._witness_views, self.bound_to = views, p_robot

    def __call__(self, count: int) -> bool:
        """Rows ``[0, count)`` into ``out`` (the rest zero); False when the numpy path must redo them."""
        self._count[0] = count
        self._eval()
        return bool(self._ok[0])
