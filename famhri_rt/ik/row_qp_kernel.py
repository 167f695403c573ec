"""The QP with binding damper rows, solved exactly by an active set, on the step kernel's outputs.

When neither the unconstrained minimiser nor the box's active-set point of
:mod:`~famhri_rt.ik.step_kernel` solves the tick's QP, a damper row binds
(on ``bench_tick``'s plans that is every remaining OSQP tick, about 2%). This
function runs :func:`~famhri_rt.ik.active_set.damper_active_set` (rows held
as equalities with the shared slack ``s > 0``, ``ROW_ITERATIONS`` unrolled
steps from an empty box set and the rows the box point violates, then the
KKT test; starting from the box's own active set fails on most of these ticks,
whose binding rows release the bounds) on what the step kernel has just
written: ``H``'s upper triangle (OSQP's ``P`` values), ``g``, the box,
``A``'s values (``-J_n`` per row) and the rows' bounds, the box point, and the
slack weight ``rho`` (an input, so one compiled library serves every
configuration of a QP layout). Outputs ``x`` (7) and ``[ok, s]``. A separate
function from the step kernel because it is ten times longer: it runs only on
the ticks that need it, where it replaces an OSQP solve (20 iterations, 27 us
median, 83 us p90 on those ticks) by one evaluation, and OSQP stays the
fallback when the KKT test fails.
"""

from __future__ import annotations

import casadi as ca
import numpy as np

from famhri_rt.ik.active_set import damper_active_set
from famhri_rt.ik.compiled import bind, compiled

_N = 7
ROW_ITERATIONS = 3


def build_row_qp_function(nx: int, m: int, h_rows: np.ndarray, h_cols: np.ndarray) -> ca.Function:
    """The function for a QP layout: ``nx`` variables (7 and the slack), ``m`` damper rows, and the
    positions ``(h_rows[k], h_cols[k])`` of ``P``'s 28 values in ``H``."""
    Px_in, g_in, lo_in, hi_in = ca.SX.sym("Px", len(h_rows)), ca.SX.sym("g", _N), ca.SX.sym("lower", _N), \
        ca.SX.sym("upper", _N)
    Ax_in, b_in = ca.SX.sym("A_x", nx * (1 + m)), ca.SX.sym("u_rows", m)
    xb_in, rho_in = ca.SX.sym("x_box", _N), ca.SX.sym("rho")
    H = ca.SX(_N, _N)
    for k, (r, c) in enumerate(zip(h_rows, h_cols)):
        H[int(r), int(c)] = Px_in[k]
        H[int(c), int(r)] = Px_in[k]
    rows = [ca.vertcat(*[Ax_in[c * (1 + m) + 1 + r] for c in range(_N)]) for r in range(m)]
    at_lo = at_hi = [ca.SX(0)] * _N  # an empty box set: binding rows usually release the box's bounds
    x, s, ok = damper_active_set(H, g_in, rho_in, lo_in, hi_in, at_lo, at_hi, rows, [b_in[r] for r in range(m)],
                                 xb_in, ROW_ITERATIONS)
    return ca.Function("diffik_rows_qp", [Px_in, g_in, lo_in, hi_in, Ax_in, b_in, xb_in, rho_in],
                       [x, ca.vertcat(ok, s)],
                       ["Px", "g", "lower", "upper", "A_x", "u_rows", "x_box", "rho"], ["x", "info"])


class RowQPKernel:
    """The bound function: reads the step kernel's and the QP's arrays in place, writes :attr:`x`, :attr:`info`."""

    def __init__(self, nx: int, m: int, h_rows: np.ndarray, h_cols: np.ndarray, inputs: list[np.ndarray],
                 rho: float) -> None:
        self.fn = compiled(build_row_qp_function(nx, m, h_rows, h_cols))
        self.rho = np.array([float(rho)])
        self.x, self.info = np.zeros(_N), np.zeros(2)
        self._keep = [*inputs, self.rho, self.x, self.info]
        for i, arr in enumerate([*inputs, self.rho]):
            if arr.ndim != 1 or arr.size != self.fn.nnz_in(i) or arr.dtype != np.float64:
                raise ValueError(f"row QP input {i}: {arr.size} float64 expected {self.fn.nnz_in(i)}")
        self._buf, self._eval = bind(self.fn, [*inputs, self.rho], [self.x, self.info])

    def __call__(self) -> tuple[bool, float]:
        """Evaluate: ``(ok, s)``; when ``ok``, :attr:`x` is the QP's solution and ``s`` its slack (m/s)."""
        self._eval()
        ok, s = self.info.tolist()
        return ok == 1.0, s
