"""What the campaign keeps of one case: plain, JSON-ready data (s, rad/s, rad/s^2, rad/s^3, N).

- the injection: tick, what was done (``injection``), or why it could not be
  made (``injection_error``);
- the fault raised (``codes``: the run's faults, the first one stopped it) and
  its tick; ``latency_ticks`` from the injection to it;
- the stop: ``stop_s`` from the fault to the commanded rest, the brake bound it
  is held to, the largest commanded joint speed, acceleration and jerk during
  it (per joint) and their largest ratio to the Panda's limits, the limits
  broken (``limit_violations``), the contact pairs during it and those of them
  that were not planned;
- the final state: completed or stopped, steps done, effects held, the
  measured largest joint speed at the end, the gripper width;
- whether the run's log is complete (every tick recorded, a stop that ended
  at rest);
- the verdict against the expectation table (:mod:`.judge`): ``as_expected``
  and ``why`` not;
- ``robot``: ``sim`` (the MuJoCo Panda) or ``franka:HOST`` (an FR3 through
  libfranka, :mod:`.run_case_franka`), and for the Franka ``franka``: what the
  robot gives, with no ground truth to judge effects by: ``reflexes`` (FLT526
  in the run's faults and the stop's), ``stop_ticks`` and ``stop_robot_s`` (the
  stop in control ticks and in the robot's clock, the sum of ``readOnce``'s
  ``Duration``), ``missed_states`` (states the loop never read),
  ``success_rate_min``, ``sim_lost_commands`` (franka-sim's own count for the
  case), ``part`` and ``gripper_object_width`` (the plan part run, and the width
  franka-sim was started with).
"""

from __future__ import annotations

from dataclasses import asdict, dataclass, field, fields
from typing import Any


@dataclass
class CaseRecord:
    """One case's outcome (see the module docstring)."""

    case_id: str
    fault: str
    moment: str
    plan: str
    seed: int
    variant: int = 0
    injected_tick: int | None = None
    injection: dict[str, Any] = field(default_factory=dict)
    injection_error: str | None = None
    codes: list[str] = field(default_factory=list)
    fault_tick: int | None = None
    fault_detail: str = ""
    latency_ticks: int | None = None
    completed: bool = False
    steps_done: int = 0
    effects_held: bool = False
    failed_effects: list[str] = field(default_factory=list)
    retargeted: int = 0
    stop_s: float | None = None
    brake_bound_s: float = 0.0
    max_dq: list[float] = field(default_factory=list)
    max_ddq: list[float] = field(default_factory=list)
    max_dddq: list[float] = field(default_factory=list)
    limit_ratio: dict[str, float] = field(default_factory=dict)
    limit_violations: list[str] = field(default_factory=list)
    stop_contacts: list[list[Any]] = field(default_factory=list)
    unplanned_contacts: list[list[Any]] = field(default_factory=list)
    final: dict[str, Any] = field(default_factory=dict)
    log_complete: bool = False
    duration_s: float = 0.0
    wall_s: float = 0.0
    error: str | None = None
    robot: str = "sim"
    franka: dict[str, Any] = field(default_factory=dict)
    as_expected: bool = False
    why: list[str] = field(default_factory=list)

    @property
    def stopped(self) -> bool:
        """True when a fault ended the run."""
        return bool(self.codes) and not self.completed

    def to_dict(self) -> dict[str, Any]:
        """The record as a JSON-ready dict."""
        return asdict(self)

    @classmethod
    def from_dict(cls, d: dict[str, Any]) -> CaseRecord:
        """Back from :meth:`to_dict` (unknown keys ignored)."""
        names = {f.name for f in fields(cls)}
        return cls(**{k: v for k, v in d.items() if k in names})
