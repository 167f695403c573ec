"""Exact solutions of the diff-IK QP by a guessed active set, as casadi SX graphs, with their KKT test.

The per-tick QP (:mod:`~famhri_rt.ik.diff_ik`) in ``x = dq`` (7, rad/s) and the
damper slack ``s`` (m/s) is

    min 1/2 x^T H x + g^T x + 1/2 rho s^2
    s.t. l <= x <= u,   s >= 0,   a_r^T x - s <= b_r  (r = 1..m)

(``a_r = -J_n`` of damper row ``r``, ``b_r = b(d_r)``). It is strictly convex,
so any point that satisfies its KKT conditions is its unique solution. The
graphs below unroll a few steps of an active-set method (no branches: each
choice is a 0/1 mask) and then *test* the KKT conditions of the result; the
caller accepts the point only when the test passes and calls OSQP otherwise,
so a wrong guess costs time, never a wrong command.

- :func:`box_active_set`: the box alone (a primal-dual active set, Hintermüller
  et al.): fix at a bound every variable beyond it or held there by a
  multiplier of the right sign (``grad_i = (H x + g)_i >= 0`` at a lower bound,
  ``<= 0`` at an upper one), solve the free block
  ``H_FF x_F = -(g_F + H_FA x_A)``, repeat.
- :func:`damper_active_set`: the box's active set and the rows ``E`` (first
  those the box solution violates), the rows held as equalities
  ``a_r^T x - s = b_r`` with ``s > 0``: with ``K = diag(H_FF, rho)``, ``z =
  (x_F, s)`` and ``c_r = (a_r,F, -1)``, ``z = -K^{-1} (q + C^T mu)`` and
  ``(C K^{-1} C^T) mu = -(d + C K^{-1} q)`` (``q``, ``d`` carry the fixed
  variables); rows with ``mu_r < 0`` leave ``E``, violated rows enter, bounds
  are released or taken as in the box method (with ``grad = H x + g + A^T mu``), repeat.
  KKT test: box feasible (exactly), every row within ``1e-9`` m/s, ``s >= 0``,
  ``mu >= 0``, the box multipliers' signs with ``grad = H x + g + A^T mu``.

Masked systems: a fixed variable's row and column are those of the identity,
an inactive row's those of the identity in ``C K^{-1} C^T``, so every solve is
one dense Cholesky factorisation of a fixed size (a non-positive pivot gives
NaN, which fails every test).
"""

from __future__ import annotations

import casadi as ca

ROW_TOLERANCE = 1e-9  # m/s: rows held as equalities are met to rounding, not exactly


def cholesky(H: ca.SX) -> list[list[ca.SX]]:
    """The lower factor ``L`` (as rows) of a symmetric positive definite ``H = L L^T`` (NaN otherwise)."""
    n = H.shape[0]
    L = [[ca.SX(0.0)] * n for _ in range(n)]
    for j in range(n):
        d = H[j, j] - sum((L[j][k] * L[j][k] for k in range(j)), ca.SX(0.0))
        L[j][j] = ca.sqrt(d)  # NaN for a non-positive pivot
        for i in range(j + 1, n):
            L[i][j] = (H[i, j] - sum((L[i][k] * L[j][k] for k in range(j)), ca.SX(0.0))) / L[j][j]
    return L


def chol_solve(L: list[list[ca.SX]], b: ca.SX) -> ca.SX:
    """``(L L^T)^{-1} b`` by the two triangular solves."""
    n = len(L)
    y = [ca.SX(0.0)] * n
    for i in range(n):
        y[i] = (b[i] - sum((L[i][k] * y[k] for k in range(i)), ca.SX(0.0))) / L[i][i]
    x = [ca.SX(0.0)] * n
    for i in reversed(range(n)):
        x[i] = (y[i] - sum((L[k][i] * x[k] for k in range(i + 1, n)), ca.SX(0.0))) / L[i][i]
    return ca.vertcat(*x)


def cholesky_solve(H: ca.SX, b: ca.SX) -> ca.SX:
    """``H^{-1} b`` for a symmetric positive definite ``H``."""
    return chol_solve(cholesky(H), b)


def _masked(H: ca.SX, fixed: list[ca.SX]) -> ca.SX:
    """``H`` with the rows and columns of the fixed variables replaced by the identity's."""
    n = H.shape[0]
    Hm = ca.SX(n, n)
    for i in range(n):
        for j in range(n):
            Hm[i, j] = ca.if_else(fixed[i], 1.0 if i == j else 0.0, ca.if_else(fixed[j], 0.0, H[i, j]))
    return Hm


def box_active_set(H: ca.SX, g: ca.SX, x0: ca.SX, lower: ca.SX, upper: ca.SX,
                   iterations: int) -> tuple[ca.SX, ca.SX, list[ca.SX], list[ca.SX]]:
    """``(x, ok, at_lower, at_upper)``: the box QP's active-set point from the unconstrained ``x0``
    after ``iterations`` steps, whether its KKT conditions hold, and its active set (module doc)."""
    n = H.shape[0]
    x, at_lo, at_hi = x0, [ca.SX(0)] * n, [ca.SX(0)] * n
    for _ in range(iterations):
        grad = ca.mtimes(H, x) + g
        for i in range(n):
            keep_lo = ca.logic_and(at_lo[i], grad[i] >= 0)
            keep_hi = ca.logic_and(at_hi[i], grad[i] <= 0)
            new_lo = ca.logic_or(keep_lo, ca.logic_and(ca.logic_not(at_lo[i]), x[i] < lower[i]))
            new_hi = ca.logic_or(keep_hi, ca.logic_and(ca.logic_not(at_hi[i]), x[i] > upper[i]))
            at_lo[i], at_hi[i] = new_lo, ca.logic_and(new_hi, ca.logic_not(new_lo))
        fixed = [ca.logic_or(at_lo[i], at_hi[i]) for i in range(n)]
        xa = [ca.if_else(at_lo[i], lower[i], ca.if_else(at_hi[i], upper[i], 0.0)) for i in range(n)]
        rhs = []
        for i in range(n):
            coupling = sum((ca.if_else(fixed[j], H[i, j] * xa[j], 0.0) for j in range(n)), ca.SX(0.0))
            rhs.append(ca.if_else(fixed[i], xa[i], -(g[i] + coupling)))
        x = cholesky_solve(_masked(H, fixed), ca.vertcat(*rhs))
    grad = ca.mtimes(H, x) + g
    ok = 1
    for i in range(n):
        free = ca.logic_not(ca.logic_or(at_lo[i], at_hi[i]))
        ok = ca.logic_and(ok, ca.logic_and(lower[i] <= x[i], x[i] <= upper[i]))
        ok = ca.logic_and(ok, ca.logic_or(free, ca.if_else(at_lo[i], grad[i] >= 0, grad[i] <= 0)))
    return x, ok, at_lo, at_hi


def damper_active_set(H: ca.SX, g: ca.SX, rho: float | ca.SX, lower: ca.SX, upper: ca.SX, at_lo: list[ca.SX],
                      at_hi: list[ca.SX], rows: list[ca.SX], bounds: list[ca.SX], x_box: ca.SX,
                      iterations: int) -> tuple[ca.SX, ca.SX, ca.SX]:
    """``(x, s, ok)``: the QP's active-set point with equality damper rows (module doc), started from
    the box's active set and the rows ``x_box`` violates, and whether its KKT conditions hold.
    ``rows[r]`` is ``a_r`` (7), ``bounds[r]`` is ``b_r`` (``a_r = 0``, ``b_r`` huge for an unused row).

    Each iteration solves with the current box set and rows, then updates both: a bound is
    released when its multiplier (from ``grad = H x + g + A^T mu``) has the wrong sign and taken
    when ``x`` is beyond it; a row leaves with ``mu_r < 0`` and enters when violated."""
    n, m = H.shape[0], len(rows)
    at_lo, at_hi = list(at_lo), list(at_hi)
    active = [ca.dot(rows[r], x_box) > bounds[r] for r in range(m)]  # violated by the box solution
    x, s, mu = x_box, ca.SX(0.0), [ca.SX(0.0)] * m
    used_lo, used_hi = at_lo, at_hi
    for _ in range(iterations):
        fixed = [ca.logic_or(at_lo[i], at_hi[i]) for i in range(n)]
        xa = [ca.if_else(at_lo[i], lower[i], ca.if_else(at_hi[i], upper[i], 0.0)) for i in range(n)]
        K = ca.SX(n + 1, n + 1)
        K[:n, :n] = _masked(H, fixed)
        K[n, n] = rho
        L = cholesky(K)
        q = ca.vertcat(*[ca.if_else(fixed[i], 0.0, g[i] + sum((ca.if_else(fixed[j], H[i, j] * xa[j], 0.0)
                                                                for j in range(n)), ca.SX(0.0)))
                         for i in range(n)], 0.0)
        C = [ca.vertcat(*[ca.if_else(fixed[i], 0.0, rows[r][i]) for i in range(n)], -1.0) for r in range(m)]
        d = [bounds[r] - sum((ca.if_else(fixed[i], rows[r][i] * xa[i], 0.0) for i in range(n)), ca.SX(0.0))
             for r in range(m)]
        Kq = chol_solve(L, q)
        KC = [chol_solve(L, C[r]) for r in range(m)]
        Sm = ca.SX(m, m)
        for r in range(m):
            for t in range(m):
                Sm[r, t] = ca.if_else(ca.logic_and(active[r], active[t]), ca.dot(C[r], KC[t]), 1.0 if r == t else 0.0)
        rhs = ca.vertcat(*[ca.if_else(active[r], -(d[r] + ca.dot(C[r], Kq)), 0.0) for r in range(m)])
        mu_v = cholesky_solve(Sm, rhs)
        mu = [mu_v[r] for r in range(m)]
        z = -(Kq + sum((mu[r] * KC[r] for r in range(m)), ca.SX.zeros(n + 1)))
        x = ca.vertcat(*[ca.if_else(fixed[i], xa[i], z[i]) for i in range(n)])
        s = z[n]
        used_lo, used_hi = at_lo, at_hi
        grad = ca.mtimes(H, x) + g + sum((mu[r] * rows[r] for r in range(m)), ca.SX.zeros(n))
        new_lo, new_hi = [], []
        for i in range(n):
            lo_i = ca.logic_or(ca.logic_and(at_lo[i], grad[i] >= 0), ca.logic_and(ca.logic_not(at_lo[i]), x[i] < lower[i]))
            hi_i = ca.logic_or(ca.logic_and(at_hi[i], grad[i] <= 0), ca.logic_and(ca.logic_not(at_hi[i]), x[i] > upper[i]))
            new_lo.append(lo_i)
            new_hi.append(ca.logic_and(hi_i, ca.logic_not(lo_i)))
        at_lo, at_hi = new_lo, new_hi
        active = [ca.logic_or(ca.logic_and(active[r], mu[r] >= 0),
                              ca.logic_and(ca.logic_not(active[r]), ca.dot(rows[r], x) - s > bounds[r]))
                  for r in range(m)]
    grad = ca.mtimes(H, x) + g + sum((mu[r] * rows[r] for r in range(m)), ca.SX.zeros(n))
    ok = s >= 0
    for r in range(m):
        ok = ca.logic_and(ok, ca.logic_and(mu[r] >= 0, ca.dot(rows[r], x) - s <= bounds[r] + ROW_TOLERANCE))
    for i in range(n):
        fixed_i = ca.logic_or(used_lo[i], used_hi[i])
        ok = ca.logic_and(ok, ca.logic_and(lower[i] <= x[i], x[i] <= upper[i]))
        ok = ca.logic_and(ok, ca.logic_or(ca.logic_not(fixed_i), ca.if_else(used_lo[i], grad[i] >= 0, grad[i] <= 0)))
    return x, s, ok
