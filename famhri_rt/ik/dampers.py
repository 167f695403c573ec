"""Velocity dampers: collision avoidance as linear rows on the joint velocity.

For a pair at distance ``d`` (m) with unit normal ``n`` pointing from the other
body to the robot's witness point ``p_a``, the distance changes at

    d' = n^T (J_a - J_b) dq = J_n dq

with ``J_a`` the 3x7 Jacobian of ``p_a`` (and ``J_b`` that of the other witness
point for a link-link pair, zero for a static obstacle). Below the influence
distance ``d_i`` the damper (Faverjon and Tournassoud) keeps

    -J_n dq <= xi (d - d_s) / (d_i - d_s)

so the approach speed (m/s) falls linearly to 0 at the safety distance ``d_s``
and becomes a push-away for ``d < d_s``. ``xi`` (m/s) is the approach speed
allowed at ``d_i``.

Rows reach the QP either as :class:`CollisionRow` objects (one pair each, with
its point Jacobians) or, on the per-tick path, as :class:`DamperRows`: the rows
``J_n`` and distances already computed in preallocated arrays, closest first.
"""

from __future__ import annotations

from dataclasses import dataclass

import numpy as np

from famhri_rt.ik.errors import DiffIKConfigError


@dataclass(frozen=True)
class DamperParams:
    """Influence distance ``d_i`` (m), safety distance ``d_s`` (m), gain ``xi`` (m/s)."""

    d_influence: float = 0.10
    d_safe: float = 0.02
    xi: float = 0.5

    def __post_init__(self) -> None:
        if not (0.0 <= self.d_safe < self.d_influence and self.xi > 0.0):
            raise DiffIKConfigError(f"need 0 <= d_safe < d_influence and xi > 0, got {self}")


@dataclass(frozen=True)
class CollisionRow:
    """One pair's witness data: distance (m), normal (3,), point Jacobians (3x7)."""

    distance: float
    normal: np.ndarray
    jacobian_a: np.ndarray
    jacobian_b: np.ndarray | None = None

    def distance_rate_row(self) -> np.ndarray:
        """``J_n = n^T (J_a - J_b)`` (7,): ``d' = J_n dq``."""
        J = self.jacobian_a if self.jacobian_b is None else self.jacobian_a - self.jacobian_b
        return self.normal @ J


@dataclass
class DamperRows:
    """Rows ``[0, count)``: ``rate[k] = J_n`` (7,) and ``distance[k]`` (m), closest first."""

    rate: np.ndarray
    distance: np.ndarray
    count: int = 0

    @classmethod
    def empty(cls, capacity: int, n: int = 7) -> DamperRows:
        """Room for ``capacity`` rows of ``n`` joints."""
        return cls(np.zeros((max(capacity, 1), n)), np.full(max(capacity, 1), np.inf))

    @property
    def capacity(self) -> int:
        """How many rows fit."""
        return len(self.distance)

    def to_rows(self) -> list[CollisionRow]:
        """The same rows as :class:`CollisionRow` (``J_n`` as a 1x7 Jacobian with normal ``[1]``)."""
        return [CollisionRow(float(self.distance[k]), np.ones(1), self.rate[k][None, :].copy())
                for k in range(self.count)]


def damper_bound(distance: float, params: DamperParams) -> float:
    """Right-hand side ``xi (d - d_s) / (d_i - d_s)`` (m/s) of one damper row."""
    return params.xi * (distance - params.d_safe) / (params.d_influence - params.d_safe)


def active_rows(rows: list[CollisionRow], params: DamperParams, max_rows: int) -> list[CollisionRow]:
    """The rows below the influence distance, closest first, at most ``max_rows``."""
    near = [r for r in rows if r.distance < params.d_influence and np.all(np.isfinite(r.normal))]
    near.sort(key=lambda r: r.distance)
    return near[:max_rows]
