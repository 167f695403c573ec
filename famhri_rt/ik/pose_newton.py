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
``Jlog3``). Each Gauss-Newton step ``dq = -(J^T J)^-1 J^T r`` (normal
equations formed with the weights, solved by Cholesky: ``J^T J`` is positive
definite, at least ``w_s I``) is scaled to
at most ``max_step`` rad per joint, then halved until ``m`` decreases
(Armijo). It stops when the step is below ``step_tol`` rad or the decrease it
predicts, ``-2 g^T dq`` with ``g = J^T r``, is below ``noise`` times ``m``
(the floating-point resolution of ``m``: no step can be measured any more);
the last steps are then a few 1e-9 rad.

The answer is *certain* only when the solve converged, every iterate stayed
at least ``band`` rad inside every bound (the path stayed clear of the
bounds, so the box never acted, and the solution is an interior stationary
point of the unconstrained cost; a path that comes near a bound is left to
IPOPT, whose barrier path may then end elsewhere) and the residuals are below
``accept`` times the IK's tolerances (m, rad). Anything else is "not
certain", never a verdict: callers fall back to the exact IPOPT solve. Never raises.
"""

from __future__ import annotations

from dataclasses import dataclass

import numpy as np
import pinocchio as pin
from scipy.linalg.lapack import dposv

from famhri_rt.kinematics.ik import IKSettings
from famhri_rt.kinematics.panda import LWA, TCP_FRAME, load_panda_model


@dataclass(frozen=True)
class NewtonSettings:
    """Iteration limits of the Gauss-Newton solve (steps rad, ``accept`` a fraction of the IK's tolerances).

    ``max_step``: short steps keep the path close to a continuous descent from the seed. Over the
    1564 poses of the appendix plans on 20 seeds, 0.5 rad let 20 paths come near a bound (each then
    costs an IPOPT solve), 0.2 rad 4, 0.15 rad 2, for 7.5, 8.7 and 9.5 iterations on average.
    """

    max_iter: int = 60
    max_step: float = 0.15
    step_tol: float = 1e-8
    noise: float = 1e-14
    max_halvings: int = 30
    accept: float = 0.1
    band: float = 0.01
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
        self.q_lo = self.settings.limits.q_min + self.settings.margin
        self.q_hi = self.settings.limits.q_max - self.settings.margin
        st = self.settings
        self._w6 = np.array([[st.w_position]] * 3 + [[st.w_rotation]] * 3)
        self._ws_eye = st.w_posture * np.eye(self.model.nq)
        self._T = np.eye(6)
        self._lo_band = self.q_lo + self.newton.band
        self._hi_band = self.q_hi - self.newton.band

    def _evaluate(self, q: np.ndarray, p_t: np.ndarray, R_t: np.ndarray,
                  q_s: np.ndarray) -> tuple[float, np.ndarray, np.ndarray, np.ndarray]:
        """At ``q``: ``m``, the normal equations' ``J^T J`` (7x7) and ``g = J^T r``, and ``e = (p - p*, phi)`` (m, rad).

        One Pinocchio pass (``computeFrameJacobian`` places the joints too), so a trial point of the
        line search that is accepted needs no second pass for the next step.
        """
        J = pin.computeFrameJacobian(self.model, self.data, q, self.frame, LWA)
        M = pin.updateFramePlacement(self.model, self.data, self.frame)
        R = M.rotation
        E = R_t.T @ R
        e = np.empty(6)
        e[:3] = M.translation - p_t
        e[3:] = pin.log3(E)
        T = self._T  # blockdiag(I, Jlog(E) R^T): the TCP twist to d(p, phi)/dt
        T[3:, 3:] = pin.Jlog3(E) @ R.T
        A = T @ J
        AW = A * self._w6
        d = q - q_s
        w_s = self.settings.w_posture
        m = float(e @ (self._w6[:, 0] * e)) + w_s * float(d @ d)
        return m, A.T @ AW + self._ws_eye, AW.T @ e + w_s * d, e

    def solve(self, p_target: np.ndarray, R_target: np.ndarray, seed: np.ndarray) -> NewtonResult:
        """Minimise ``m`` from ``q_s = clip(seed)`` (the posture target is the clipped seed, as for IPOPT)."""
        n = self.newton
        p_t = np.asarray(p_target, dtype=float)
        R_t = np.asarray(R_target, dtype=float)
        q_s = np.minimum(np.maximum(np.asarray(seed, dtype=float), self.q_lo), self.q_hi)
        q = q_s.copy()
        m, JtJ, g, e = self._evaluate(q, p_t, R_t, q_s)
        lo, hi = self._lo_band, self._hi_band
        for it in range(1, n.max_iter + 1):
            dq = dposv(JtJ, g)[1]  # the step is -dq
            big = float(np.abs(dq).max())
            slope = -float(g @ dq)  # half the directional derivative of m along the step, < 0
            if big < n.step_tol or -slope <= n.noise * m:
                return self._result(True, q, e, it, "converged")
            if big > n.max_step:
                dq *= n.max_step / big
                slope *= n.max_step / big
            step = 1.0
            for _ in range(n.max_halvings):
                q_new = q - step * dq
                if not ((q_new > lo).all() and (q_new < hi).all()):
                    return self._result(False, q, e, it, "an iterate would come near a bound")
                trial = self._evaluate(q_new, p_t, R_t, q_s)
                if trial[0] <= m + 2e-4 * step * slope:
                    break
                step *= 0.5
            else:
                return self._result(False, q, e, it, "line search stalled")
            q = q_new
            m, JtJ, g, e = trial
        return self._result(False, q, e, n.max_iter, "iteration limit")

    def _result(self, converged: bool, q: np.ndarray, e: np.ndarray, iterations: int, reason: str) -> NewtonResult:
        s, a = self.settings, self.newton.accept
        e_p, e_r = float(np.sqrt(e[:3] @ e[:3])), float(np.sqrt(e[3:] @ e[3:]))
        inside = bool((q > self.q_lo + self.newton.interior).all() and (q < self.q_hi - self.newton.interior).all())
        ok = converged and inside and e_p <= a * s.tol_position and e_r <= a * s.tol_rotation
        if converged and not inside:
            reason = "converged onto a bound"
        elif converged and not ok:
            reason = "converged to a pose outside the tolerances"
        return NewtonResult(ok, q, e_p, e_r, iterations, reason)
