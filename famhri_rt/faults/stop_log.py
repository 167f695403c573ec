"""A robot interface that passes everything through and logs what the arm was told and touched.

:class:`StopLog` wraps the simulated arm (innermost, under any sensor fault)
so that it sees the true physics. At every :meth:`StopLog.step` (one control
period ``dt``, the executor's tick ``k`` = the number of steps before it) it
keeps the joint command in force, ``q_c`` (rad) and ``dq_c`` (rad/s), and,
once :attr:`watch_from` is reached, every contact pair whose summed force is
at least ``min_force`` (N).

:func:`stop_kinematics` turns the commands of a tick range into the largest
commanded speed, acceleration and jerk per joint by finite differences at
``dt``: ``ddq_k = (dq_k - dq_{k-1}) / dt``, ``dddq_k = (ddq_k - ddq_{k-1}) / dt``
(rad/s, rad/s^2, rad/s^3). ``on_step(k)`` runs before tick ``k``'s physics
step (scheduled fault actions). Nothing here raises.
"""

from __future__ import annotations

from collections.abc import Callable
from dataclasses import dataclass, field
from typing import Any

import numpy as np

from famhri_rt.robot import BrakesPassThrough, GripperCommand, JointCommand, RobotBackend, RobotState


@dataclass(frozen=True)
class ContactSeen:
    """A contact pair at tick ``tick``: the two things (names sorted) and the summed force (N)."""

    tick: int
    a: str
    b: str
    force: float


@dataclass
class StopLog(BrakesPassThrough):
    """Pass-through backend that records commands every tick and contacts from ``watch_from`` on."""

    inner: RobotBackend
    world: Any
    min_force: float = 1.0
    watch_from: int | None = None
    q: list[np.ndarray] = field(default_factory=list)
    dq: list[np.ndarray] = field(default_factory=list)
    contacts: list[ContactSeen] = field(default_factory=list)
    on_step: Callable[[int], None] | None = None
    _cmd: JointCommand | None = None

    @property
    def dt(self) -> float:
        """The inner backend's period (s)."""
        return self.inner.dt

    @property
    def ticks(self) -> int:
        """Steps taken so far (= the executor's tick counter)."""
        return len(self.q)

    def read_state(self) -> RobotState:
        """Pass through."""
        return self.inner.read_state()

    def write_command(self, cmd: JointCommand) -> None:
        """Remember the command, pass it through."""
        self._cmd = cmd
        self.inner.write_command(cmd)

    def command_gripper(self, cmd: GripperCommand) -> None:
        """Pass through."""
        self.inner.command_gripper(cmd)

    def step(self) -> None:
        """Run what is due at this tick, log the command in force, step, and (when watching) log the contacts."""
        k = len(self.q)
        if self.on_step is not None:
            self.on_step(k)
        if self._cmd is None:
            s = self.inner.read_state()
            self.q.append(s.q.copy())
            self.dq.append(np.zeros(7))
        else:
            self.q.append(np.array(self._cmd.q, dtype=float))
            self.dq.append(np.array(self._cmd.dq, dtype=float))
        self.inner.step()
        if self.watch_from is not None and k >= self.watch_from:
            self._log_contacts(k)

    def _log_contacts(self, k: int) -> None:
        from famhri_rt.sim.contacts import contact_pairs

        for p in contact_pairs(self.world, self.min_force):
            self.contacts.append(ContactSeen(k, p.a, p.b, p.force))


@dataclass(frozen=True)
class StopKinematics:
    """Largest commanded |dq|, |ddq|, |dddq| per joint over a tick range, and their ratios to the limits."""

    dq: np.ndarray
    ddq: np.ndarray
    dddq: np.ndarray
    ratio: dict[str, float]


def stop_kinematics(log: Any, start: int, end: int, limits: Any) -> StopKinematics:
    """Commanded speed, acceleration, jerk maxima over ticks ``start..end`` (inclusive), against ``limits``.

    ``log``: anything with the per-tick commanded ``dq`` and the period ``dt``: a :class:`StopLog`, or on
    the Franka the executor's :class:`~.command_log.CommandLog`.

    Two ticks before ``start`` seed the differences, so the step from the last
    command of the run into the brake counts as part of the stop.
    """
    lo, hi = max(0, start - 2), min(len(log.dq), end + 1)
    if hi - lo < 3:
        z = np.zeros(7)
        return StopKinematics(z, z, z, {"dq": 0.0, "ddq": 0.0, "dddq": 0.0})
    dq = np.asarray(log.dq[lo:hi])
    dt = log.dt
    ddq = np.diff(dq, axis=0) / dt
    dddq = np.diff(ddq, axis=0) / dt
    finite = np.all(np.isfinite(dq), axis=1)
    dq, ddq, dddq = (np.nan_to_num(x, nan=0.0, posinf=0.0, neginf=0.0) for x in (dq, ddq, dddq))
    if not finite.all():  # a non-finite command is never written; keep the maxima finite
        dq = dq[finite]
    m_dq, m_ddq, m_dddq = (np.max(np.abs(x), axis=0) for x in (dq, ddq, dddq))
    ratio = {"dq": float(np.max(m_dq / limits.dq_max)), "ddq": float(np.max(m_ddq / limits.ddq_max)),
             "dddq": float(np.max(m_dddq / limits.dddq_max))}
    return StopKinematics(m_dq, m_ddq, m_dddq, ratio)


def record_stop_kinematics(rec: Any, kin: StopKinematics, limits: Any, stop_violations: list[Any]) -> None:
    """Write a stop's peak commanded speed, acceleration and jerk into the case record ``rec``, their ratios to
    ``limits``, every joint over its limit (1e-6 relative tolerance) and the executor's own stop violations."""
    rec.max_dq, rec.max_ddq, rec.max_dddq = ([round(float(v), 4) for v in x] for x in (kin.dq, kin.ddq, kin.dddq))
    rec.limit_ratio = {k: round(v, 4) for k, v in kin.ratio.items()}
    names = {"dq": ("velocity", kin.dq, limits.dq_max), "ddq": ("acceleration", kin.ddq, limits.ddq_max),
             "dddq": ("jerk", kin.dddq, limits.dddq_max)}
    for what, values, limit in names.values():
        for j in np.flatnonzero(values > limit * (1.0 + 1e-6)):
            rec.limit_violations.append(f"joint {j + 1} {what} {values[j]:.4g} > {limit[j]:.4g}")
    rec.limit_violations.extend(f"{v.code} at tick {v.tick}" for v in stop_violations)
