"""The diff-IK's per-tick arithmetic as one casadi SX function, evaluated in place.

:class:`~famhri_rt.ik.diff_ik.DiffIK` spends most of a tick on about forty
small numpy and LAPACK calls (a microsecond each from Python) for what is a
few thousand floating-point operations. :class:`StepKernel` states that
arithmetic once as a casadi ``SX`` expression graph and evaluates it with
casadi's virtual machine through a ``FunctionBuffer``: the inputs and outputs
are the numpy arrays themselves (``memoryview``), bound once, so a tick costs
one call (about half a microsecond) plus the graph's instructions, with no
Python object created. casadi is a dependency already; no compiler is needed.

Inputs (every one a 1-D float64 array read in place):

- ``J_w`` (42): Pinocchio's ``data.J`` (column-major), the world-convention
  joint Jacobian ``[v_i; w_i]``; the TCP Jacobian (``LOCAL_WORLD_ALIGNED``) is
  ``J = [v_i + w_i x p; w_i]`` with ``p`` the TCP position;
- ``p`` (3), ``R`` (9, column-major): the TCP pose, ``data.oMf[tcp]``'s views;
- ``s`` (47): ``q, dq_prev, q_nom, n_prev`` (7 each, rad, rad/s), then the
  reference ``p_ref`` (3, m), ``R_ref`` (9, row-major), ``v_ref`` (3, m/s),
  ``w_ref`` (3, rad/s), and the number ``k`` of damper rows, written by the
  caller each tick;
- ``rate`` (``m x 7``, row-major) and ``distance`` (``m``): the arrays of a
  :class:`~famhri_rt.ik.dampers.DamperRows`, rows ``J_n`` (closest first) and
  their distances ``d`` (m), of which the first ``k`` are used.

The graph computes, as the module doc of :mod:`~famhri_rt.ik.diff_ik` states:

- ``e = [p_ref - p; log(R_ref R^T)]`` with the rotation log written as
  ``theta / sin(theta) * vee(R_e - R_e^T) / 2``, ``theta = atan2(sin, cos)``
  (exact away from ``theta = pi``; ``cos(theta) > -0.9`` is required);
- the null-space direction from ``A x = e_7``, ``A = [J; n_prev^T]``, by a QR
  factorisation ``A = Q R``: ``x = R^{-1} Q^T e_7``, ``n = x / |x|``,
  ``m = |det A| |x| = prod |R_ii| |x|`` (required: ``|x| < 10``);
- ``lambda^2``, the stacked rows ``[sqrt(W) J, sqrt(W) v_des; sqrt(w_p) n^T,
  sqrt(w_p) sat(k_p n^T (q_nom - q))]`` and their Gram matrix, hence ``H``
  (upper triangle in OSQP's CSC order) and ``g``;
- the joint velocity box of :class:`~famhri_rt.ik.bounds.JointVelocityBounds`
  (velocity, acceleration, the position rule with its margin, and ``f_v``
  times the arm's envelope where it has one), required non-empty: an empty
  one is the numpy path's relaxed case;
- the damper rows of the constraint matrix ``A`` (its CSC values: per column
  the identity entry, then ``-J_n`` of the ``m`` rows, the slack's column
  ``-1``) and their bounds ``b(d) = xi (d - d_s) / (d_i - d_s)``; rows ``>= k``
  are zero with an infinite bound (required: every used row has ``d < d_i``
  and finite entries, else the numpy path filters them);
- ``dq* = H^{-1} (-g)`` by a Cholesky factorisation (a non-positive pivot
  gives NaN, which fails every test), and whether ``dq*`` satisfies the box
  and every damper row (``-J_n dq* <= b(d)``).

When ``dq*`` leaves the box, a primal-dual active set on the box alone
(:func:`~famhri_rt.ik.active_set.box_active_set`, ``BOX_ITERATIONS`` unrolled steps, each a masked
Cholesky solve of the free block) gives ``dq_box`` and whether its KKT
conditions hold: primal feasibility, and multipliers of the right sign
(``(H dq + g)_i >= 0`` at a lower bound, ``<= 0`` at an upper one). If they
hold and ``dq_box`` also satisfies every damper row with ``s = 0``, then
``(dq_box, 0)`` is the full QP's unique solution: it minimises a relaxation
(the box QP, plus ``rho s^2`` minimised at ``s = 0``) and is feasible for the
full problem. Then OSQP is not called either; otherwise it is, as before.

Outputs: ``[dq*, dq_box]`` (14), ``H``'s 28 values, ``g`` (7), the box (7 + 7), ``A``'s
values and the damper bounds straight into the arrays OSQP reads, ``n`` (7),
and ``info = [ok, interior, m, |e_p|, |e_r|, box]``. ``ok`` is 1 only when every requirement above holds and
every figure is finite (``|x| < inf``); otherwise the caller runs the numpy
path, so the kernel changes no result, only its cost (the tests compare the
two on random states).
"""

from __future__ import annotations

import casadi as ca
import numpy as np

from famhri_rt.ik.bounds import JointVelocityBounds
from famhri_rt.ik.compiled import bind
from famhri_rt.ik.active_set import box_active_set, cholesky_solve
from famhri_rt.ik.config import DiffIKConfig

_N = 7
#: layout of the state input ``s``
S_Q, S_DQ, S_QNOM, S_NPREV, S_P, S_R, S_V, S_W, S_COUNT, S_SIZE = 0, 7, 14, 21, 28, 31, 40, 43, 46, 47
_INF = 1e30  # OSQP's infinity, as diff_ik writes it
BOX_ITERATIONS = 3  # active-set iterations unrolled in the graph: the box alone


def _finite(x: ca.SX) -> ca.SX:
    """1 when ``x`` is finite (a NaN fails every comparison), else 0."""
    return ca.fabs(x) < np.inf


def _vmin(a: ca.SX, b: ca.SX) -> ca.SX:
    return ca.if_else(a < b, a, b)


def _vmax(a: ca.SX, b: ca.SX) -> ca.SX:
    return ca.if_else(a > b, a, b)


def _upper_solve(R: ca.SX, b: ca.SX) -> ca.SX:
    """``R^{-1} b`` for an upper triangular ``R`` by back substitution."""
    n = R.shape[0]
    x = [ca.SX(0.0)] * n
    for i in reversed(range(n)):
        x[i] = (b[i] - sum((R[i, k] * x[k] for k in range(i + 1, n)), ca.SX(0.0))) / R[i, i]
    return ca.vertcat(*x)


def _log3(Re: ca.SX) -> tuple[ca.SX, ca.SX]:
    """``log(R_e)`` (3,) and ``cos(theta)``; exact for ``theta < pi`` away from ``pi`` (module doc)."""
    s = 0.5 * ca.vertcat(Re[2, 1] - Re[1, 2], Re[0, 2] - Re[2, 0], Re[1, 0] - Re[0, 1])  # sin(theta) k
    c = 0.5 * (Re[0, 0] + Re[1, 1] + Re[2, 2] - 1.0)
    sn = ca.sqrt(ca.sumsqr(s))
    theta = ca.atan2(sn, c)
    return theta / ca.fmax(sn, 1e-300) * s, c  # s = 0 gives 0 either way


def build_step_function(cfg: DiffIKConfig, bounds: JointVelocityBounds, nx: int, m: int,
                        h_rows: np.ndarray, h_cols: np.ndarray) -> ca.Function:
    """The casadi function of one tick (module doc) for this configuration and QP layout."""
    Jw_in, p_in, R_in = ca.SX.sym("J_w", 6 * _N), ca.SX.sym("p", 3), ca.SX.sym("R", 9)
    s_in = ca.SX.sym("s", S_SIZE)
    rate_in, dist_in = ca.SX.sym("rate", m * _N), ca.SX.sym("distance", m)
    Jw = ca.reshape(Jw_in, 6, _N)  # column-major, as Pinocchio stores it
    p, R = p_in, ca.reshape(R_in, 3, 3)
    q, dq_prev = s_in[S_Q:S_Q + _N], s_in[S_DQ:S_DQ + _N]
    q_nom, n_prev = s_in[S_QNOM:S_QNOM + _N], s_in[S_NPREV:S_NPREV + _N]
    p_ref, R_ref = s_in[S_P:S_P + 3], ca.reshape(s_in[S_R:S_R + 9], 3, 3).T  # row-major
    v_ref, w_ref = s_in[S_V:S_V + 3], s_in[S_W:S_W + 3]
    # TCP Jacobian (LOCAL_WORLD_ALIGNED) from the world one: v_i + w_i x p
    Jv, Jr = Jw[:3, :], Jw[3:, :]
    J = ca.vertcat(ca.horzcat(*[Jv[:, i] + ca.cross(Jr[:, i], p) for i in range(_N)]), Jr)
    e_p = p_ref - p
    e_r, cos_theta = _log3(ca.mtimes(R_ref, R.T))
    e, twist = ca.vertcat(e_p, e_r), ca.vertcat(v_ref, w_ref)
    sqrt_w = np.sqrt([cfg.w_linear] * 3 + [cfg.w_angular] * 3)
    gains = np.array([cfg.k_position] * 3 + [cfg.k_rotation] * 3)
    va6 = sqrt_w * (gains * e + twist)
    # null space: A x = e_7 with A = [J; n_prev^T], by A = Q R
    A = ca.vertcat(J, n_prev.T)
    Q, Rq = ca.qr(A)
    x_ns = _upper_solve(Rq, Q[_N - 1, :].T)
    nx_ns = ca.norm_2(x_ns)
    det_abs = 1.0
    for i in range(_N):
        det_abs = det_abs * ca.fabs(Rq[i, i])
    n = x_ns / nx_ns
    man = det_abs * nx_ns
    extra = cfg.damping_max * _vmax(1.0 - man / cfg.manipulability_threshold, 0.0)
    lam2 = cfg.damping * cfg.damping + extra * extra
    sqrt_wp = float(np.sqrt(cfg.posture_weight))
    pull = cfg.k_posture * ca.dot(n, q_nom - q)
    va7 = sqrt_wp * _vmin(_vmax(pull, -cfg.posture_speed_max), cfg.posture_speed_max)
    Jaug = ca.vertcat(J * ca.repmat(ca.DM(sqrt_w), 1, _N), sqrt_wp * n.T)
    vaug = ca.vertcat(va6, va7)
    H = ca.mtimes(Jaug.T, Jaug) + lam2 * ca.SX.eye(_N)
    minus_g = ca.mtimes(Jaug.T, vaug)
    # the joint velocity box of JointVelocityBounds (bounds.py), every rule but its relaxed case: velocity,
    # acceleration, position with the margin, and f_v times the arm's envelope where it has one
    v, step, k_lim = bounds.v[0], bounds.step[0], bounds.k
    a2, q_hi, q_lo = bounds.a2[0], bounds.q_b[0], -bounds.q_b[1]
    env, lim, f_v = bounds.envelope, bounds.limits, bounds.f_v
    far, up, lo = 1, [], []
    for i in range(_N):
        g_up, g_lo = q_hi[i] - q[i], q[i] - q_lo[i]
        u = _vmin(_vmin(dq_prev[i] + step[i], v[i]), _vmin(k_lim * g_up, ca.sqrt(a2[i] * _vmax(g_up, 0.0))))
        lw = _vmax(_vmax(dq_prev[i] - step[i], -v[i]), -_vmin(k_lim * g_lo, ca.sqrt(a2[i] * _vmax(g_lo, 0.0))))
        if env is not None:
            ramp_up = ca.sqrt(_vmax(2.0 * env.decel[i] * (lim.q_max[i] - q[i]), 0.0))
            ramp_lo = ca.sqrt(_vmax(2.0 * env.decel[i] * (q[i] - lim.q_min[i]), 0.0))
            u = _vmin(u, f_v * _vmin(lim.dq_max[i], _vmax(0.0, ramp_up - env.offset[i])))
            lw = _vmax(lw, f_v * _vmax(-lim.dq_max[i], _vmin(0.0, env.offset[i] - ramp_lo)))
        far = ca.logic_and(far, lw <= u)  # an empty interval is the numpy path's (relaxed) case
        up.append(u)
        lo.append(lw)
    upper, lower = ca.vertcat(*up), ca.vertcat(*lo)
    x = cholesky_solve(H, minus_g)
    x_box, box_ok, _, _ = box_active_set(H, -minus_g, x, lower, upper, BOX_ITERATIONS)
    inside = 1
    for i in range(_N):
        inside = ca.logic_and(inside, ca.logic_and(lower[i] <= x[i], x[i] <= upper[i]))
    # damper rows: A's entries -J_n (0 for unused rows), bounds b(d) (inf for unused rows)
    d_c = cfg.dampers
    rho = d_c.xi / (d_c.d_influence - d_c.d_safe)
    count, rows_ok = s_in[S_COUNT], 1
    neg_rows, bounds_out = [], []
    for r in range(m):
        used = r < count
        rate_r, d_r = rate_in[r * _N:(r + 1) * _N], dist_in[r]
        rows_ok = ca.logic_and(rows_ok, ca.logic_or(ca.logic_not(used),
                                                    ca.logic_and(d_r < d_c.d_influence, _finite(ca.sum1(rate_r)))))
        neg_rows.append(ca.if_else(used, -rate_r, ca.SX.zeros(_N)))
        b_r = ca.if_else(used, rho * (d_r - d_c.d_safe), _INF)
        bounds_out.append(b_r)
        inside = ca.logic_and(inside, ca.dot(x, neg_rows[-1]) <= b_r)
        box_ok = ca.logic_and(box_ok, ca.dot(x_box, neg_rows[-1]) <= b_r)
    cols = [ca.vertcat(1.0, *[neg_rows[r][c] for r in range(m)]) for c in range(_N)]
    cols += [ca.vertcat(1.0, *([-1.0] * m))] * (nx - _N)  # the slack's column
    ep, er = ca.norm_2(e_p), ca.norm_2(e_r)
    total = ep + er + man + ca.sum1(minus_g) + ca.sum1(dq_prev) + ca.sum1(q) + ca.sum1(q_nom)
    ok = ca.logic_and(ca.logic_and(ca.logic_and(far, nx_ns < 10.0), rows_ok),
                      ca.logic_and(cos_theta > -0.9, _finite(total)))
    Px = ca.vertcat(*[H[int(r), int(c)] for r, c in zip(h_rows, h_cols)])
    info = ca.vertcat(ok, inside, man, ep, er, box_ok)
    return ca.Function("diffik_step", [Jw_in, p_in, R_in, s_in, rate_in, dist_in],
                       [ca.vertcat(x, x_box), Px, -minus_g, lower, upper, ca.vertcat(*cols), ca.vertcat(*bounds_out),
                        n, info],
                       ["J_w", "p", "R", "s", "rate", "distance"],
                       ["x", "Px", "g", "lower", "upper", "A_x", "u_rows", "n", "info"])


def _flat(a: np.ndarray) -> np.ndarray:
    """A 1-D view of ``a`` in memory order (column-major for Fortran arrays); raises if it would copy."""
    order = "F" if a.flags.f_contiguous and not a.flags.c_contiguous else "C"
    flat = a.ravel(order=order)
    if not np.shares_memory(flat, a):
        raise ValueError("the kernel needs arrays it can read in place")
    return flat


class StepKernel:
    """The bound function: ``state`` (46,) is written by the caller, then :meth:`__call__`.

    ``J_w, p, R`` and the rows' ``rate, distance`` are read in place; ``Px, g, lower, upper,
    A_x, u_rows`` written in place (the QP's own arrays). :attr:`x`, :attr:`n` and :attr:`info`
    are the kernel's own output arrays, overwritten by each call.
    """

    def __init__(self, fn: ca.Function, J_w: np.ndarray, p: np.ndarray, R: np.ndarray, rate: np.ndarray,
                 distance: np.ndarray, Px: np.ndarray, g: np.ndarray, lower: np.ndarray, upper: np.ndarray,
                 A_x: np.ndarray, u_rows: np.ndarray) -> None:
        self.fn = fn
        self.state = np.zeros(S_SIZE)
        self.xs, self.n, self.info = np.zeros(2 * _N), np.zeros(_N), np.zeros(6)
        self.x, self.x_box = self.xs[:_N], self.xs[_N:]
        # keep every bound array alive: the buffer holds raw pointers into them
        self._args = [_flat(J_w), _flat(p), _flat(R), self.state, _flat(rate), _flat(distance)]
        self._res = [self.xs, _flat(Px), _flat(g), _flat(lower), _flat(upper), _flat(A_x), _flat(u_rows), self.n,
                     self.info]
        for arr, size in zip(self._args + self._res, [fn.nnz_in(i) for i in range(fn.n_in())]
                             + [fn.nnz_out(i) for i in range(fn.n_out())]):
            if arr.dtype != np.float64 or arr.size != size:
                raise ValueError(f"kernel array of {arr.size} float64 expected {size}")
        self._buf, self._eval = bind(fn, self._args, self._res)

    def __call__(self) -> None:
        """Evaluate once: reads the inputs, writes the outputs."""
        self._eval()
