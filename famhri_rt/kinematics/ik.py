"""Plan-time inverse kinematics with casadi + IPOPT.

For a target pose ``(p*, R*)`` of the TCP and a seed ``q_s`` it solves

    min_q  w_p ||p(q) - p*||^2 + w_r (3 - tr(R*^T R(q))) + w_s ||q - q_s||^2
    s.t.   q_min + margin <= q <= q_max - margin

where ``3 - tr(R*^T R) = 2 (1 - cos(theta))`` grows with the orientation error
angle ``theta``. The pose terms are weighted far above the posture regulariser,
so the solution is the reachable pose closest to the seed's posture. The
problem is built once (symbolic FK of :mod:`casadi_fk`); each call only sets
the parameters. A solve succeeds when IPOPT converges *and* the residuals are
below the tolerances (position m, orientation rad); otherwise the next seed
(if given) is tried. Never raises for an unreachable target: it reports it.
"""

from __future__ import annotations

import time
from dataclasses import dataclass

import casadi as ca
import numpy as np

from famhri_rt.kinematics.casadi_fk import chain_constants, fk_expression
from famhri_rt.kinematics.panda import TCP_FRAME, load_panda_model
from famhri_rt.kinematics.so3 import log3
from famhri_rt.safety.limits import PANDA, JointLimits


@dataclass(frozen=True)
class IKSettings:
    """Weights, joint-limit margin (rad), acceptance tolerances (m, rad) and the arm's joint ranges
    (``limits.q_min``, ``limits.q_max``: the Panda's by default, the FR3's with ``--arm fr3``)."""

    limits: JointLimits = PANDA
    margin: float = 0.05
    w_position: float = 1e4
    w_rotation: float = 1e3
    w_posture: float = 1e-3
    tol_position: float = 1e-4
    tol_rotation: float = 1e-3
    max_iter: int = 200


@dataclass(frozen=True)
class IKResult:
    """Outcome of :meth:`PandaIK.solve`: joint solution (rad) and its residuals."""

    success: bool
    q: np.ndarray
    position_error: float
    rotation_error: float
    solve_time_s: float
    status: str


class PandaIK:
    """A reusable IPOPT problem for TCP pose IK of the Panda."""

    def __init__(self, settings: IKSettings | None = None, frame: str = TCP_FRAME) -> None:
        self.settings = s = settings or IKSettings()
        model = load_panda_model()
        consts = chain_constants(model, frame)
        n = len(consts.joint_placements)
        q = ca.SX.sym("q", n)
        par = ca.SX.sym("par", 3 + 9 + n)
        p_t, R_t, q_s = par[:3], ca.reshape(par[3:12], 3, 3), par[12:]
        T = fk_expression(q, consts)
        p, R = T[:3, 3], T[:3, :3]
        err_p = p - p_t
        cost = s.w_position * ca.dot(err_p, err_p)
        cost += s.w_rotation * (3.0 - ca.trace(ca.mtimes(R_t.T, R)))
        cost += s.w_posture * ca.dot(q - q_s, q - q_s)
        opts = {"ipopt.print_level": 0, "print_time": False, "ipopt.sb": "yes",
                "ipopt.max_iter": s.max_iter, "ipopt.tol": 1e-12, "ipopt.acceptable_tol": 1e-10}
        self._solver = ca.nlpsol("panda_ik", "ipopt", {"x": q, "p": par, "f": cost}, opts)
        self._fk = ca.Function("fk", [q], [p, R])
        self.q_lo = s.limits.q_min + s.margin
        self.q_hi = s.limits.q_max - s.margin

    def fk(self, q: np.ndarray) -> tuple[np.ndarray, np.ndarray]:
        """TCP position (m) and rotation matrix from the casadi model."""
        p, R = self._fk(q)
        return np.asarray(p).ravel(), np.asarray(R)

    def solve(self, p_target: np.ndarray, R_target: np.ndarray, seeds: list[np.ndarray]) -> IKResult:
        """Solve from each seed in turn until one meets the tolerances.

        The posture regulariser pulls toward the seed being tried. Returns the
        best attempt (smallest position error) when none succeeds.
        """
        t0 = time.perf_counter()
        best: IKResult | None = None
        for seed in seeds:
            x0 = np.clip(np.asarray(seed, dtype=float), self.q_lo, self.q_hi)
            par = np.concatenate([p_target, np.asarray(R_target).reshape(-1, order="F"), x0])
            sol = self._solver(x0=x0, p=par, lbx=self.q_lo, ubx=self.q_hi)
            status = str(self._solver.stats()["return_status"])
            q = np.asarray(sol["x"]).ravel()
            p, R = self.fk(q)
            e_p = float(np.linalg.norm(p - p_target))
            e_r = float(np.linalg.norm(log3(R_target.T @ R)))
            ok = (self._solver.stats()["success"] and e_p <= self.settings.tol_position
                  and e_r <= self.settings.tol_rotation)
            res = IKResult(bool(ok), q, e_p, e_r, time.perf_counter() - t0, status)
            if ok:
                return res
            if best is None or e_p < best.position_error:
                best = res
        assert best is not None, "solve() needs at least one seed"
        return IKResult(False, best.q, best.position_error, best.rotation_error, time.perf_counter() - t0, best.status)
