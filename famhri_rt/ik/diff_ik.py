"""Differential IK as one persistent, warm-started OSQP problem per tick.

Variables ``x = [dq (7, rad/s); s (m/s)]``; the slack ``s >= 0`` is shared by
the collision rows and exists only when ``max_collision_rows > 0``. The cost
(handed to OSQP as ``1/2 x^T P x + g^T x`` with ``P = 2 H``, or equivalently
``P = H`` after halving the whole cost, which is what is sent) is

    ||J dq - v_des||^2_W + lambda^2 ||dq||^2 + w_p (n^T dq - sat(k_p n^T (q_nom - q)))^2 + rho s^2

- ``v_des = [v_ref + K_p (p_ref - p);  w_ref + K_r log(R_ref R^T)]``: the
  reference twist as feed-forward plus the pose error (m, rad) as feedback;
- ``lambda^2 = lambda_0^2 + lambda_max^2 (1 - m / m_0)^2`` when the
  manipulability ``m = sqrt(det(J J^T))`` is below ``m_0``: damped least
  squares that stays well-conditioned through singularities;
- ``n`` spans the null space of the 6x7 ``J``: its entries are the signed
  6x6 minors ``n_i = (-1)^i det(J without column i)`` (the generalised cross
  product, ``J n = 0``), and by Cauchy-Binet ``|n|^2 = det(J J^T)``, so the
  same seven determinants give the manipulability. The posture pull toward
  ``q_nom`` acts only along ``n`` and never fights the tracking, at a speed
  saturated at ``posture_speed_max`` (``sat``): a far ``q_nom`` is approached
  at a bounded self-motion speed, since fast self-motion (joints 1 and 3
  swinging against each other at 1-2 rad/s) costs centimetres of tracking on
  the real dynamics even though it leaves the kinematic TCP still; it also fixes
  the self-motion that would otherwise be decided by solver noise (seen as
  acceleration spikes of opposite joints 1 and 3 at rest). Near a singularity
  ``n`` shrinks with the manipulability and the damping takes over.

Constraints: the box of :class:`JointVelocityBounds` (position limits with a
margin, velocity limits, acceleration limits relative to the last command) and
up to ``max_collision_rows`` velocity dampers ``-J_n dq - s <= b(d)``.

The sparsity pattern is fixed at construction (dense upper 7x7 Hessian block,
the slack's diagonal, identity box rows, dense damper rows); each tick only
updates values and OSQP warm-starts from the previous solution. Unused damper
rows have zero coefficients and an infinite bound; ``A`` is re-sent only when
damper rows change. A failed solve returns a status with ``ok = False`` (and
the previous command as ``dq``), never raises.

Interior fast path: the QP is strictly convex (``H`` is positive definite
for ``lambda > 0`` or a posture row, and the slack's weight ``rho > 0``), so
when the unconstrained minimiser ``dq* = -H^{-1} g`` (one Cholesky solve,
LAPACK ``dposv``) already satisfies every constraint (``l <= dq* <= u`` and
each damper row with ``s = 0``), it is the QP's unique solution: the KKT
conditions hold with all multipliers 0 (the slack at its bound ``s = 0`` has a
zero gradient ``rho s``). Then OSQP is not called; the solution is the exact
optimum OSQP approximates to its tolerances. Any active bound, a damper row
that binds, or a failed factorisation falls back to OSQP, warm-started as
before. Measured in ``bench_tick``: most ticks of the example plans take
this path (the bounds and dampers bind near limits and obstacles only).

Per tick the values go straight into the arrays OSQP reads: the upper triangle
of ``H`` is gathered (``np.take``) into ``P``'s values, ``g``, ``l``, ``u`` are
written in place, and the damper rows into ``A``'s values, whose CSC layout is
one identity entry then the ``max_collision_rows`` damper entries per column
(so ``A_x`` viewed as ``(n_x, 1 + m)`` has the rows' transposes in
``[:, 1:]``). OSQP runs without its Ruiz scaling (``scaling=0``): the scaling
is recomputed at every matrix update and cost more than the solve itself,
while this problem is already well scaled (unit-order ``H``, box rows with
unit coefficients); the tolerances are unchanged.
"""

from __future__ import annotations

import math
from dataclasses import dataclass

import numpy as np
import osqp
import pinocchio as pin
from scipy import sparse
from scipy.linalg.lapack import dgesv, dposv

from famhri_rt.ik.bounds import JointVelocityBounds
from famhri_rt.ik.compiled import compiled
from famhri_rt.ik.config import DiffIKConfig
from famhri_rt.ik.dampers import CollisionRow, DamperRows, active_rows, damper_bound
from famhri_rt.ik.qp_status import DiffIKStatus, status_from_osqp
from famhri_rt.ik.row_qp_kernel import RowQPKernel
from famhri_rt.ik.step_kernel import S_COUNT, StepKernel, build_step_function
from famhri_rt.kinematics.panda import PandaKinematics
from famhri_rt.motion.state import CartesianState

_INF = 1e30
_N = 7
_STATUS = {int(v): status_from_osqp(int(v)) for v in (osqp.SolverStatus.OSQP_SOLVED, osqp.SolverStatus.OSQP_SOLVED_INACCURATE)}
#: OSQP settings of the per-tick QP (see the module doc for ``scaling``).
OSQP_SETTINGS = {"verbose": False, "warm_starting": True, "polishing": False, "eps_abs": 1e-6, "eps_rel": 1e-6,
                 "max_iter": 4000, "check_termination": 5, "scaling": 0}


@dataclass(slots=True)
class DiffIKResult:
    """``dq`` (rad/s; the last command when not ``ok``), status and diagnostics (m, rad)."""

    dq: np.ndarray
    status: DiffIKStatus
    position_error: float
    rotation_error: float
    slack: float
    relaxed_bounds: bool
    active_collision_rows: int

    @property
    def ok(self) -> bool:
        """True when the command may be sent."""
        return self.status in (DiffIKStatus.SOLVED, DiffIKStatus.SOLVED_INACCURATE)


def man_check(m: float) -> float:
    """0 for a finite manipulability, the value itself (nan/inf) otherwise."""
    return 0.0 if math.isfinite(m) else m


class DiffIK:
    """The per-tick QP; build once, call :meth:`step` every period."""

    def __init__(self, kinematics: PandaKinematics, config: DiffIKConfig | None = None,
                 use_kernel: bool = True) -> None:
        self.kin, self.cfg = kinematics, config or DiffIKConfig()
        c = self.cfg
        m = c.max_collision_rows
        self._nx = _N + (1 if m > 0 else 0)
        self._nc = self._nx + m
        p_pat = np.zeros((self._nx, self._nx))
        p_pat[:_N, :_N] = np.triu(np.ones((_N, _N)))
        a_pat = np.zeros((self._nc, self._nx))
        a_pat[:self._nx, :self._nx] = np.eye(self._nx)
        a_pat[self._nx:, :] = 1.0
        self._Pd = np.zeros((self._nx, self._nx))
        self._A_dense = np.zeros((self._nc, self._nx))
        self._A_dense[:self._nx, :self._nx] = np.eye(self._nx)
        self._l = np.full(self._nc, -_INF)
        self._u = np.full(self._nc, _INF)
        if m > 0:
            p_pat[_N, _N] = 1.0
            self._Pd[_N, _N] = c.slack_weight
            self._A_dense[self._nx:, _N] = -1.0
            self._l[_N] = 0.0
        self._P, self._A = sparse.csc_matrix(p_pat), sparse.csc_matrix(a_pat)
        self._p_idx, self._a_idx = self._pattern(self._P), self._pattern(self._A)
        # Px = H[upper triangle in CSC order] (+ the slack weight rho, the last column).
        self._h_idx = (self._p_idx[0][: 28], self._p_idx[1][: 28])
        self._h_flat = self._h_idx[0] * (_N + 1) + self._h_idx[1]  # into the 8x8 Gram matrix below
        self._Px = self._Pd[self._p_idx].copy()
        self._Px28 = self._Px[:28]
        # A's values: per column the identity entry, then the m damper rows (checked against the pattern)
        self._Ax = self._A_dense[self._a_idx].copy()
        rows_expected = np.concatenate([np.r_[c, np.arange(self._nx, self._nc)] for c in range(self._nx)])
        if not np.array_equal(self._A.indices, rows_expected):
            raise AssertionError("unexpected CSC layout of the constraint matrix")
        self._Ax_cols = self._Ax.reshape(self._nx, 1 + m)
        self._n_rows = 0
        self._qv = np.zeros(self._nx)
        self._w = np.array([c.w_linear] * 3 + [c.w_angular] * 3)
        self._bounds = JointVelocityBounds(c)
        self._minor_cols = np.array([[j for j in range(_N) if j != i] for i in range(_N)])
        self._alt = np.array([(-1.0) ** i for i in range(_N)])
        self.manipulability = float("nan")
        self._A7 = np.zeros((_N, _N), order="F")
        self._e7 = np.zeros(_N)
        self._e7[-1] = 1.0
        # [Jaug | vaug]: rows sqrt(W) J (6) and sqrt(w_p) n^T (1), last column the matching targets
        self._Jv = np.zeros((_N, _N + 1))
        self._Jaug, self._vaug = self._Jv[:, :_N], self._Jv[:, _N]
        self._sqrt_wp = math.sqrt(c.posture_weight)
        self._n_prev = np.zeros(_N)
        self._sqrt_w = np.sqrt(self._w)[:, None]
        self._G = np.zeros((_N + 1, _N + 1))  # [Jaug | vaug]^T [Jaug | vaug] = [[H - lambda^2 I, -g]; [., .]]
        self._H_diag = self._G.reshape(-1)[: _N * (_N + 2): _N + 2]
        self._minus_g = self._G[:_N, _N]
        self._H7 = self._G[:_N, :_N]  # H once lambda^2 is on the diagonal (the Gram block of the rows)
        self.interior = False  # whether the last step's solution came from the interior fast path
        self.active_set = False  # whether it came from the kernel's box active set (no OSQP either)
        self._e_p = np.zeros(3)
        self._R_err = np.zeros((3, 3))
        self._dq_nom = np.zeros(_N)
        self._qv7, self._l7, self._u7 = self._qv[:_N], self._l[:_N], self._u[:_N]
        tcp = kinematics.data.oMf[kinematics.tcp_id]
        self._tcp_p, self._tcp_R = tcp.translation, tcp.rotation  # live views: they follow every update
        self._Ja6, self._va6 = self._Jaug[:6], self._vaug[:6]
        self._sqrt_w6 = self._sqrt_w[:, 0].tolist()
        self._gains6 = [c.k_position] * 3 + [c.k_rotation] * 3
        self._rho = c.dampers.xi / (c.dampers.d_influence - c.dampers.d_safe)
        self._solver: osqp.OSQP | None = None
        self._ext = None
        self._sol = self._info = None  # the compiled solver's persistent solution and info objects
        self._a_dirty = True
        self._had_rows = False
        self.kernel: StepKernel | None = None
        #: the damper rows the kernel reads in place (pass this object to :meth:`step` to avoid a copy)
        self.rows = DamperRows.empty(max(m, 1), _N)
        if use_kernel and m > 0:
            fn = compiled(build_step_function(c, self._bounds, self._nx, m, *self._h_idx))
            self.kernel = StepKernel(fn, kinematics.data.J, self._tcp_p, self._tcp_R, self.rows.rate,
                                     self.rows.distance, self._Px28, self._qv7, self._l7, self._u7, self._Ax,
                                     self._u[self._nx:])
            self._ks = self.kernel.state
            self.row_qp = RowQPKernel(self._nx, m, *self._h_idx,
                                      [self._Px28, self._qv7, self._l7, self._u7, self._Ax, self._u[self._nx:],
                                       self.kernel.x_box], c.slack_weight)
            self._k_in = self._ks[:S_COUNT]  # q, dq_prev, q_nom, n_prev, p_ref, R_ref, v_ref, w_ref in this order

    @staticmethod
    def _pattern(M: sparse.csc_matrix) -> tuple[np.ndarray, np.ndarray]:
        cols = np.repeat(np.arange(M.shape[1]), np.diff(M.indptr))
        return M.indices.copy(), cols

    def _null_space(self, J: np.ndarray) -> tuple[np.ndarray, float, float]:
        """Unit null-space direction ``n``, manipulability ``m`` and ``lambda^2``.

        Fast path: with ``A = [J; n_prev^T]`` (the last tick's direction),
        ``A x = e_7`` gives ``J x = 0`` and ``x = adj(A) e_7 / det(A)``, the
        signed minors over ``det(A)``; so ``n = x / |x|`` and
        ``m = |det(A)| |x|``, from one LAPACK ``dgesv`` (LU and solve; numpy's
        ``linalg`` wrappers cost several times more for a 7x7). When ``n_prev``
        is nearly orthogonal to the null space (``|x| > 10``, a start or a
        singular ``J``) the seven minors are computed directly.
        """
        c = self.cfg
        A = self._A7
        A[:6] = J
        A[6] = self._n_prev
        lu, _, x, info = dgesv(A, self._e7)
        nx = math.sqrt(x.dot(x)) if info == 0 else math.inf
        if math.isfinite(nx) and nx < 10.0:
            # |det(A)| is the product of |U_ii| (the row swaps only flip its sign)
            n, man = x / nx, abs(math.prod(lu.diagonal().tolist())) * nx
        else:
            minors = np.linalg.det(J.T[self._minor_cols]) * self._alt
            man = math.sqrt(float(minors @ minors))
            n = minors / man if man > 1e-12 else np.zeros(_N)
        if man > 1e-12:
            self._n_prev = n
        extra = c.damping_max * max(0.0, 1.0 - man / c.manipulability_threshold)
        return n, man, c.damping * c.damping + extra * extra

    def _collision_rows(self, collisions: list[CollisionRow] | DamperRows | None) -> int:
        """Write the damper rows into ``A``'s values and ``u``; returns how many are active.

        Rows below the influence distance with finite coefficients, closest
        first, at most ``max_collision_rows``; the unused rows are zero with an
        infinite bound. ``A`` is marked for re-sending whenever rows are or were present.
        """
        c, u, nx = self.cfg, self._u, self._nx
        if isinstance(collisions, DamperRows):
            k = min(collisions.count, c.max_collision_rows)
            if k == 0 and self._n_rows == 0:
                return 0
            rate, dist = collisions.rate[:k], collisions.distance[:k]
            # all finite (a NaN or inf propagates through the sums) and below d_i
            d_list = dist.tolist()
            if k and not (math.isfinite(sum(d_list) + sum(rate.ravel().tolist()))
                          and max(d_list) < c.dampers.d_influence):
                ok = (dist < c.dampers.d_influence) & np.isfinite(rate).all(axis=1)
                rate, dist = rate[ok], dist[ok]
                k = len(dist)
            np.negative(rate.T, out=self._Ax_cols[:_N, 1:1 + k])
            bound = np.subtract(dist, c.dampers.d_safe, out=u[nx:nx + k])
            bound *= self._rho
        else:
            if not collisions and self._n_rows == 0:
                return 0
            rows = active_rows(collisions or [], c.dampers, c.max_collision_rows)
            k = len(rows)
            for i, row in enumerate(rows):
                self._Ax_cols[:_N, 1 + i] = -row.distance_rate_row()
                u[nx + i] = damper_bound(row.distance, c.dampers)
        if k < self._n_rows:
            self._Ax_cols[:_N, 1 + k:1 + self._n_rows] = 0.0
            u[nx + k:nx + self._n_rows] = _INF
        self._n_rows = k
        self._a_dirty = True
        return k

    def step(self, q: np.ndarray, dq_prev: np.ndarray, ref: CartesianState, q_nom: np.ndarray,
             collisions: list[CollisionRow] | DamperRows | None = None) -> DiffIKResult:
        """Joint velocity (rad/s) for the next period at measured/commanded ``q`` (rad).

        ``ref`` is the reference at the *current* time: its twist is the
        feed-forward over the coming period.

        With the kernel (:mod:`~famhri_rt.ik.step_kernel`) the arithmetic of
        the tick runs as one casadi evaluation; whenever the kernel's
        requirements do not hold (near a position bound, at a start or a
        singularity, a rotation error near pi, a non-finite figure) the numpy
        path below computes the tick, as it would without the kernel.
        """
        kern = self.kernel
        if kern is None or not (collisions is None or isinstance(collisions, DamperRows)):
            return self._step_numpy(q, dq_prev, ref, q_nom, collisions)
        rows, m = self.rows, self.cfg.max_collision_rows
        n_rows = 0 if collisions is None else min(collisions.count, m)
        if n_rows and collisions is not rows:
            rows.rate[:n_rows], rows.distance[:n_rows] = collisions.rate[:n_rows], collisions.distance[:n_rows]
        self._ks[S_COUNT] = n_rows
        self.kin.update(q)  # the kernel reads data.J and the TCP pose in place
        np.concatenate((q, dq_prev, q_nom, self._n_prev, ref.p, ref.R.reshape(9), ref.v, ref.w), out=self._k_in)
        self.active_set = False
        kern()  # also writes every damper row of A's values and u
        ok, inside, man, ep, er, box = kern.info.tolist()
        if not ok:
            self._n_rows = m  # the numpy path rewrites (or zeroes) every row the kernel wrote
            return self._step_numpy(q, dq_prev, ref, q_nom, collisions)
        if n_rows or self._n_rows:
            self._a_dirty = True
        self._n_rows = n_rows
        self.manipulability = man
        if man > 1e-12:
            self._n_prev = kern.n.copy()
        if inside:
            self.interior = True
            return DiffIKResult(kern.x.copy(), DiffIKStatus.SOLVED, ep, er, 0.0, False, n_rows)
        self.interior = False
        if box:  # the box QP's KKT point, which satisfies every damper row with s = 0 (step_kernel)
            self.active_set = True
            return DiffIKResult(kern.x_box.copy(), DiffIKStatus.SOLVED, ep, er, 0.0, False, n_rows)
        if n_rows:  # binding damper rows: their active set, on the kernel's outputs (row_qp_kernel)
            qp_ok, slack = self.row_qp()
            if qp_ok:
                self.active_set = True
                return DiffIKResult(self.row_qp.x.copy(), DiffIKStatus.SOLVED, ep, er, slack, False, n_rows)
        return self._osqp_result(dq_prev, ep, er, False, n_rows)  # P's values and q written by the kernel

    def _step_numpy(self, q: np.ndarray, dq_prev: np.ndarray, ref: CartesianState, q_nom: np.ndarray,
                    collisions: list[CollisionRow] | DamperRows | None = None) -> DiffIKResult:
        """:meth:`step` in numpy and LAPACK calls."""
        c = self.cfg
        J = self.kin.tcp_jacobian(q)
        e_p = np.subtract(ref.p, self._tcp_p, out=self._e_p)
        e_r = pin.log3(np.dot(ref.R, self._tcp_R.T, out=self._R_err))
        e, twist = e_p.tolist() + e_r.tolist(), ref.v.tolist() + ref.w.tolist()
        # sqrt(W) v_des with v_des = [v_ref; w_ref] + K [e_p; e_r], six floats (module doc)
        self._va6[:] = [sw * (k * ei + ti) for sw, k, ei, ti in zip(self._sqrt_w6, self._gains6, e, twist)]
        n, self.manipulability, lam2 = self._null_space(J)
        # H = J^T W J + w_p n n^T + lambda^2 I and g = -(J^T W v_des + w_p k_p (n^T (q_nom - q)) n),
        # both from one product of the stacked [Jaug | vaug] = [sqrt(W) J, sqrt(W) v_des; sqrt(w_p) n^T, sqrt(w_p) k_p n^T (q_nom - q)].
        Ja, va, G = self._Jaug, self._vaug, self._G
        np.multiply(J, self._sqrt_w, out=self._Ja6)
        np.multiply(n, self._sqrt_wp, out=Ja[6])
        np.subtract(q_nom, q, out=self._dq_nom)
        pull = c.k_posture * n.dot(self._dq_nom)  # self-motion speed (rad/s) toward q_nom, capped
        va[6] = self._sqrt_wp * min(max(pull, -c.posture_speed_max), c.posture_speed_max)
        np.dot(self._Jv.T, self._Jv, out=G)
        self._H_diag += lam2
        relaxed = self._bounds.into(q, dq_prev, self._l7, self._u7)
        n_rows = self._collision_rows(collisions) if c.max_collision_rows > 0 else 0
        ep, er = math.hypot(*e[:3]), math.hypot(*e[3:])
        self.interior = False
        if not math.isfinite(ep + er + man_check(self.manipulability) + sum(self._minus_g.tolist())):
            return DiffIKResult(dq_prev.copy(), DiffIKStatus.FAILED, ep, er, math.nan, relaxed, n_rows)
        x = self._interior(n_rows)
        if x is not None:
            self.interior = True
            return DiffIKResult(x, DiffIKStatus.SOLVED, ep, er, 0.0, relaxed, n_rows)
        G.take(self._h_flat, out=self._Px28)
        np.negative(self._minus_g, out=self._qv7)
        return self._osqp_result(dq_prev, ep, er, relaxed, n_rows)

    def _osqp_result(self, dq_prev: np.ndarray, ep: float, er: float, relaxed: bool, n_rows: int) -> DiffIKResult:
        """OSQP on the values already written (``P``'s, ``q``, ``l``, ``u``, ``A``'s) and the result."""
        try:
            x, status_val = self._solve(self._Px)
        except (ValueError, RuntimeError, TypeError, osqp.OSQPException):
            return DiffIKResult(dq_prev.copy(), DiffIKStatus.FAILED, ep, er, math.nan, relaxed, n_rows)
        status = _STATUS.get(status_val) or status_from_osqp(status_val)
        if x is None or not math.isfinite(sum(x.tolist())):
            status = DiffIKStatus.FAILED if status == DiffIKStatus.SOLVED else status
        if status in (DiffIKStatus.INFEASIBLE, DiffIKStatus.FAILED):
            return DiffIKResult(dq_prev.copy(), status, ep, er, math.nan, relaxed, n_rows)
        slack = float(x[_N]) if self._nx > _N else 0.0
        return DiffIKResult(x[:_N], status, ep, er, slack, relaxed, n_rows)  # x is the solver's fresh copy

    def _interior(self, n_rows: int) -> np.ndarray | None:
        """The unconstrained minimiser ``dq* = H^{-1} (-g)`` when it satisfies every constraint (then it is
        the QP's solution, module doc), else ``None``; a NaN fails every comparison."""
        _, x, info = dposv(self._H7, self._minus_g)
        if info != 0:
            return None
        xs = x.tolist()
        if not all(lo <= v <= hi for v, lo, hi in zip(xs, self._l7.tolist(), self._u7.tolist())):
            return None
        if n_rows:  # -J_n dq <= b(d) for the active rows (A's values hold -J_n^T)
            nx = self._nx
            if not (x.dot(self._Ax_cols[:_N, 1:1 + n_rows]) <= self._u[nx:nx + n_rows]).all():
                return None
        return x

    def _solve(self, Px: np.ndarray) -> tuple[np.ndarray, int]:
        """Set up on the first call, then update values and solve warm-started.

        After setup the compiled solver object of ``osqp`` (the ``_solver``
        attribute of :class:`osqp.OSQP`) is called directly when present: the
        Python wrapper's ``update``/``solve`` keep a derivative cache and build
        a namespace of every info field, which costs more than the solve of a
        problem this small. The public API is the fallback.
        """
        Ax = self._Ax if self._a_dirty else None
        if self._solver is None:
            self._P.data[:] = Px
            self._A.data[:] = self._Ax
            self._solver = osqp.OSQP()
            self._solver.setup(self._P, self._qv, self._A, self._l, self._u, **OSQP_SETTINGS)
            self._ext = getattr(self._solver, "_solver", None)
            if self._ext is not None:
                self._sol, self._info = self._ext.solution, self._ext.info
            self._a_dirty = False
            res = self._solver.solve(raise_error=False)
            return res.x, int(res.info.status_val)
        self._a_dirty = False
        if self._ext is not None:
            # q, l, u and P_x, P_i, A_x, A_i (positional: cheaper to parse); a non-zero code means OSQP
            # rejected the data and kept the old problem, whose solution must not be sent
            if self._ext.update_data_vec(self._qv, self._l, self._u) or self._ext.update_data_mat(Px, None, Ax, None):
                raise ValueError("OSQP rejected the updated problem data")
            self._ext.solve()
            return self._sol.x, int(self._info.status_val)  # x: a fresh array each call
        kw = {"Ax": Ax} if Ax is not None else {}
        self._solver.update(q=self._qv, l=self._l, u=self._u, Px=Px, **kw)
        res = self._solver.solve(raise_error=False)
        return res.x, int(res.info.status_val)
