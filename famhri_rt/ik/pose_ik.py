"""Plan-time pose IK that answers like :class:`~famhri_rt.kinematics.ik.PandaIK`, fast.

``FastPoseIK.solve(p*, R*, seeds)`` has ``PandaIK.solve``'s contract: the
seeds are tried in turn, the first one whose solve meets the tolerances
(position m, orientation rad) is returned, else the attempt with the smallest
position error, with ``success = False``. Per seed it first runs the
Gauss-Newton solve of :mod:`famhri_rt.ik.pose_newton` on the same cost, the
same box and the same posture seed; only a *certain* answer (converged to an
interior stationary point, residuals ten times inside the tolerances) is
taken. Any other outcome runs the exact IPOPT solve for that seed, so a
failure is only ever reported by IPOPT, as before.

Measured on the 1564 poses of the appendix plans over 20 seeds: Newton is
certain on all but 2 (paths that come near a bound), its answer is within
3e-7 rad of IPOPT's except on 3 poses where IPOPT's iterates wander to another
minimum (or fail) although a solution lies near the seed, and it costs about
10 Pinocchio passes (0.3-0.5 ms on a quiet machine) against 20-40 ms.

Caching: both solves are deterministic functions of ``(p*, R*, seed)``, so
each per-seed answer is kept (least recently used first out, ``cache_size``
entries, keyed by the exact bytes of the three arrays) and a repeated pose, as
in a planning agent's regenerated plan or a second analysis of the same plan,
is answered from memory with the very same result. ``clear_cache()`` forgets.

``stats`` counts the answers by path (``newton``, ``ipopt``, ``cached``) since construction.
Used by the verifier's kinematic pass, and a drop-in for the executor's
pre-segment IK (``SegmentChecker(FastPoseIK(), ...)``). Never raises for an
unreachable target.
"""

from __future__ import annotations

import time
from collections import Counter, OrderedDict

import numpy as np

from famhri_rt.kinematics.ik import IKResult, IKSettings, PandaIK

from .pose_newton import NewtonSettings, PoseNewton

#: ``IKResult.status`` of an answer from the Newton solve.
NEWTON_STATUS = "Newton_Certain"


class FastPoseIK:
    """Newton first, IPOPT where Newton is not certain; the API of :class:`PandaIK`."""

    def __init__(self, settings: IKSettings | None = None, newton: NewtonSettings | None = None,
                 exact: PandaIK | None = None, cache_size: int = 1024) -> None:
        self.settings = settings or (exact.settings if exact is not None else IKSettings())
        self.exact = exact or PandaIK(self.settings)
        self.newton = PoseNewton(self.settings, newton)
        self.q_lo, self.q_hi = self.exact.q_lo, self.exact.q_hi
        self.stats: Counter[str] = Counter()
        self.cache_size = cache_size
        self._cache: OrderedDict[bytes, IKResult] = OrderedDict()

    def fk(self, q: np.ndarray) -> tuple[np.ndarray, np.ndarray]:
        """TCP position (m) and rotation matrix (the exact solver's casadi model)."""
        return self.exact.fk(q)

    def clear_cache(self) -> None:
        """Forget every remembered answer."""
        self._cache.clear()

    def solve(self, p_target: np.ndarray, R_target: np.ndarray, seeds: list[np.ndarray]) -> IKResult:
        """Solve from each seed in turn until one meets the tolerances (see the module docstring)."""
        t0 = time.perf_counter()
        best: IKResult | None = None
        for seed in seeds:
            r = self._solve_one(np.asarray(p_target, dtype=float), np.asarray(R_target, dtype=float),
                                np.asarray(seed, dtype=float))
            if r.success:
                return IKResult(True, r.q.copy(), r.position_error, r.rotation_error, time.perf_counter() - t0, r.status)
            if best is None or r.position_error < best.position_error:
                best = r
        assert best is not None, "solve() needs at least one seed"
        return IKResult(False, best.q.copy(), best.position_error, best.rotation_error, time.perf_counter() - t0,
                        best.status)

    def _solve_one(self, p: np.ndarray, R: np.ndarray, seed: np.ndarray) -> IKResult:
        """One seed: the remembered answer, else Newton when certain, else IPOPT."""
        key = b"".join(np.ascontiguousarray(a).tobytes() for a in (p, R, seed))
        hit = self._cache.get(key)
        if hit is not None:
            self._cache.move_to_end(key)
            self.stats["cached"] += 1
            return hit
        g = self.newton.solve(p, R, seed)
        if g.certain:
            self.stats["newton"] += 1
            r = IKResult(True, g.q, g.position_error, g.rotation_error, 0.0, NEWTON_STATUS)
        else:
            self.stats["ipopt"] += 1
            r = self.exact.solve(p, R, [seed])
        if self.cache_size > 0:
            self._cache[key] = r
            if len(self._cache) > self.cache_size:
                self._cache.popitem(last=False)
        return r
