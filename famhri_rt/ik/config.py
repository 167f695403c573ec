"""Parameters of the diff-IK QP (gains 1/s, weights dimensionless, margins rad)."""

from __future__ import annotations

from dataclasses import dataclass, field

from famhri_rt.ik.dampers import DamperParams
from famhri_rt.ik.errors import DiffIKConfigError
from famhri_rt.safety.limits import PANDA, JointLimits, VelocityEnvelope


@dataclass(frozen=True)
class DiffIKConfig:
    """Everything the QP of :mod:`famhri_rt.ik.diff_ik` needs besides the state.

    - ``k_position``, ``k_rotation`` (1/s): pose-error feedback gains;
    - ``w_linear``, ``w_angular``: task weights ``W`` of the twist rows;
    - ``damping`` (``lambda_0``) and ``damping_max``, ``manipulability_threshold``:
      ``lambda^2 = lambda_0^2 + lambda_max^2 (1 - m / m_0)^2`` when the
      manipulability ``m < m_0`` (Nakamura's singularity-robust damping);
    - ``posture_weight``, ``k_posture`` (1/s), ``posture_speed_max`` (rad/s): pull toward ``q_nom``
      along the (unit) null-space direction, its speed capped;
    - ``q_margin`` (rad), ``k_limit`` (1/s): joint-position bounds as velocity bounds;
    - ``velocity_factor``, ``acceleration_factor``: fractions of the Panda table;
    - ``max_collision_rows``, ``slack_weight``: damper rows and their shared slack;
    - ``limits``: the arm's joint table; ``envelope``: its position-dependent speed bound (the FR3's), or None.
    """

    dt: float = 0.001
    k_position: float = 30.0
    k_rotation: float = 30.0
    w_linear: float = 1.0
    w_angular: float = 0.5
    damping: float = 1e-3
    damping_max: float = 0.05
    manipulability_threshold: float = 0.01
    posture_weight: float = 0.1
    k_posture: float = 1.0
    posture_speed_max: float = 0.3
    q_margin: float = 0.05
    k_limit: float = 20.0
    velocity_factor: float = 0.9
    acceleration_factor: float = 0.8
    max_collision_rows: int = 12
    slack_weight: float = 1e4
    dampers: DamperParams = field(default_factory=DamperParams)
    limits: JointLimits = PANDA
    envelope: VelocityEnvelope | None = None

    def __post_init__(self) -> None:
        positive = ("dt", "k_position", "k_rotation", "w_linear", "w_angular", "k_limit", "slack_weight",
                    "manipulability_threshold")
        for name in positive:
            if not getattr(self, name) > 0.0:
                raise DiffIKConfigError(f"{name} must be > 0, got {getattr(self, name)}")
        for name in ("velocity_factor", "acceleration_factor"):
            if not 0.0 < getattr(self, name) <= 1.0:
                raise DiffIKConfigError(f"{name} must be in (0, 1], got {getattr(self, name)}")
        if (self.max_collision_rows < 0 or self.q_margin < 0.0 or self.damping < 0.0 or self.posture_weight < 0.0
                or self.posture_speed_max < 0.0):
            raise DiffIKConfigError("max_collision_rows, q_margin, damping, posture_weight and posture_speed_max must be >= 0")
