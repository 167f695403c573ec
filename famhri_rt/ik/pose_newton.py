"""A Gauss-Newton solve of the plan-time pose IK, at the minimiser IPOPT finds.

For a target ``(p*, R*)`` of the TCP and a posture seed ``q_s`` (rad, clipped
into the box) :class:`~famhri_rt.kinematics.ik.PandaIK` minimises

    f(q) = w_p ||p(q) - p*||^2 + w_r (3 - tr(R*^T R(q))) + w_s ||q - q_s||^2

over the box ``q_lo <= q <= q_hi`` (the joint limits less the IK's margin).
This module minimises the least-squares form of the same cost,

    m(q) = ||r(q)||^2,   r = [sqrt(w_p) (p - p*);  sqrt(w_r) phi;  sqrt(w_s) (q - q_s)]

with ``phi = log(R*^T R)`` the orientation error (rad, TCP axes). Since
``3 - tr(R*^T R) = 2 (1 - cos|phi|) = |phi|^2 - |phi|^4 / 12 + ...``, the two
costs and their gradients differ by ``O(w_r |phi|^3)``: at a reachable pose,
where the minimiser's ``|phi|`` is about 1e-7 rad, by nothing a float can
hold, so both have the same minimisers there. Jacobian of ``r``:
``[sqrt(w_p) J_v;  sqrt(w_r) Jlog(R*^T R) R^T J_w;  sqrt(w_s) I]`` (``J_v``,
``J_w`` the ``LOCAL_WORLD_ALIGNED`` TCP Jacobian's rows, ``Jlog`` Pinocchio's
``Jlog3``). Each Gauss-Newton step ``dq = -(J^T J)^-1 J^T r`` is scaled to at
most ``max_step`` rad per joint and cut to a fraction ``tau`` of the way to
the nearest bound (as an interior-point method does), then halved until ``m``
decreases (Armijo). It stops when the step is below ``step_tol`` rad or the
decrease it predicts, ``-2 g^T dq`` with ``g = J^T r``, is below ``noise``
times ``m`` (the floating-point resolution of ``m``: no step can be measured
any more); the last steps are then a few 1e-9 rad.

The answer is *certain* only when the solve converged to a point at least
``interior`` rad inside every bound (no bound active: a stationary point of
the unconstrained cost, which IPOPT's interior iterates also reach) and the
residuals are below ``accept`` times the IK's tolerances (m, rad). Anything
else is "not certain", never a verdict: callers fall back to the exact IPOPT
solve. Never raises.
"""

from __future__ import annotations

from dataclasses import dataclass

import numpy as np
import pinocchio as pin

from famhri_rt.kinematics.ik import IKSettings
from famhri_rt.kinematics.panda import LWA, TCP_FRAME, load_panda_model
from famhri_rt.kinematics.so3 import log3


@dataclass(frozen=True)
class NewtonSettings:
    """Iteration limits of the Gauss-Newton solve (steps rad, ``accept`` a fraction of the IK's tolerances)."""

    max_iter: int = 60
    max_step: float = 0.5
    step_tol: float = 1e-8
    noise: float = 1e-14
    max_halvings: int = 30
    accept: float = 0.1
    tau: float = 0.99
    interior: float = 1e-6


@dataclass(frozen=True)
class NewtonResult:
    """Outcome of one solve: ``certain`` (see the module docstring), the joints (rad) and the residuals (m, rad)."""

    certain: bool
    q: np.ndarray
    position_error: float
    rotation_error: float
    iterations: int
    reason: str


class PoseNewton:
    """Gauss-Newton pose IK on a Pinocchio model of the Panda (one instance, reused; not thread-safe)."""

    def __init__(self, settings: IKSettings | None = None, newton: NewtonSettings | None = None,
                 frame: str = TCP_FRAME) -> None:
        self.settings = settings or IKSettings()
        self.newton = newton or NewtonSettings()
        self.model = load_panda_model()
        self.data = self.model.createData()
        self.frame = self.model.getFrameId(frame)
        self.q_lo = self.model.lowerPositionLimit + self.settings.margin
        self.q_hi = self.model.upperPositionLimit - self.settings.margin
        st = self.settings
        self._sp, self._sr, self._ss = np.sqrt(st.w_position), np.sqrt(st.w_rotation), np.sqrt(st.w_posture)
        self._ss_eye = self._ss * np.eye(self.model.nq)

    def _residual(self, q: np.ndarray, p_t: np.ndarray, R_t: np.ndarray, q_s: np.ndarray,
                  jacobian: bool) -> tuple[np.ndarray, np.ndarray | None, np.ndarray, np.ndarray]:
        """``r(q)`` (13), its Jacobian (13x7, or ``None``), and the TCP position (m) and rotation at ``q``."""
        s = self.settings
        if jacobian:
            J = pin.computeFrameJacobian(self.model, self.data, q, self.frame, LWA)
            pin.updateFramePlacement(self.model, self.data, self.frame)
        else:
            pin.forwardKinematics(self.model, self.data, q)
            pin.updateFramePlacement(self.model, self.data, self.frame)
        M = self.data.oMf[self.frame]
        p, R = M.translation.copy(), M.rotation.copy()
        E = R_t.T @ R
        phi = pin.log3(E)
        r = np.concatenate((self._sp * (p - p_t), self._sr * phi, self._ss * (q - q_s)))
        if not jacobian:
            return r, None, p, R
        Jr = np.empty((13, q.size))
        Jr[:3] = self._sp * J[:3]
        Jr[3:6] = self._sr * (pin.Jlog3(E) @ (R.T @ J[3:]))
        Jr[6:] = self._ss_eye
        return r, Jr, p, R

    def solve(self, p_target: np.ndarray, R_target: np.ndarray, seed: np.ndarray) -> NewtonResult:
        """Minimise ``m`` from ``q_s = clip(seed)`` (the posture target is the clipped seed, as for IPOPT)."""
        n = self.newton
        p_t = np.asarray(p_target, dtype=float)
        R_t = np.asarray(R_target, dtype=float)
        q_s = np.clip(np.asarray(seed, dtype=float), self.q_lo, self.q_hi)
        q = q_s.copy()
        for it in range(1, n.max_iter + 1):
            r, J, p, R = self._residual(q, p_t, R_t, q_s, True)
            assert J is not None
            m = float(r @ r)
            g = J.T @ r
            dq = -np.linalg.solve(J.T @ J, g)
            big = float(np.max(np.abs(dq)))
            slope = float(g @ dq)  # half the directional derivative of m along dq, < 0
            if big < n.step_tol or -slope <= n.noise * m:
                return self._result(True, q, p, R, p_t, R_t, it, "converged")
            if big > n.max_step:
                dq *= n.max_step / big
                slope *= n.max_step / big
            step = self._to_boundary(q, dq)
            for _ in range(n.max_halvings):
                q_new = q + step * dq
                r_new = self._residual(q_new, p_t, R_t, q_s, False)[0]
                if float(r_new @ r_new) <= m + 2e-4 * step * slope:
                    break
                step *= 0.5
            else:
                return self._result(False, q, p, R, p_t, R_t, it, "line search stalled")
            q = q_new
        r, _, p, R = self._residual(q, p_t, R_t, q_s, False)
        return self._result(False, q, p, R, p_t, R_t, n.max_iter, "iteration limit")

    def _to_boundary(self, q: np.ndarray, dq: np.ndarray) -> float:
        """Largest step length in ``(0, 1]`` that keeps ``q + t dq`` inside the box by a
        fraction ``tau`` of the distance to each bound (interior-point fraction to the boundary)."""
        tau = self.newton.tau
        t = 1.0
        up, down = dq > 0.0, dq < 0.0
        if np.any(up):
            t = min(t, float(np.min(tau * (self.q_hi[up] - q[up]) / dq[up])))
        if np.any(down):
            t = min(t, float(np.min(tau * (self.q_lo[down] - q[down]) / dq[down])))
        return t

    def _result(self, converged: bool, q: np.ndarray, p: np.ndarray, R: np.ndarray, p_t: np.ndarray,
                R_t: np.ndarray, iterations: int, reason: str) -> NewtonResult:
        s, a = self.settings, self.newton.accept
        e_p = float(np.linalg.norm(p - p_t))
        e_r = float(np.linalg.norm(log3(R_t.T @ R)))
        inside = bool(np.all(q > self.q_lo + self.newton.interior) and np.all(q < self.q_hi - self.newton.interior))
        ok = converged and inside and e_p <= a * s.tol_position and e_r <= a * s.tol_rotation
        if converged and not inside:
            reason = "converged onto a bound"
        elif converged and not ok:
            reason = "converged to a pose outside the tolerances"
        return NewtonResult(ok, q, e_p, e_r, iterations, reason)
