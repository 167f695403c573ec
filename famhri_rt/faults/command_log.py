"""The command stream of a run on a real robot, logged from the executor's own hooks (no physics to wrap).

On the MuJoCo path the :class:`~.stop_log.StopLog` sits under the executor and sees every command; on the
Franka the backend is libfranka's, so :class:`CommandLog` logs the executor's commanded state instead:

- ``tick(k)`` (an ``Executor.on_tick`` hook): after control tick ``k``, the command written then,
  ``q_c`` (rad) and ``dq_c`` (rad/s); a tick whose command was withheld (a failed QP, a non-finite
  command: the executor never writes those) repeats the command in force, as the robot holds it;
- ``brake_tick(k)`` (an ``Executor.on_brake_tick`` hook): tick ``k`` of the safe stop, its brake command.

So ``q[k]``, ``dq[k]`` are the command in force at tick ``k`` for every tick of the run, safe stop
included, and :func:`~.stop_log.stop_kinematics` reads a :class:`CommandLog` as it reads a stop log. It
also carries what :class:`~.context.FaultContext` and :class:`~.trigger.MomentTrigger` use of a log
(``watch_from``, ``ticks``, ``on_step``); there are no contacts to watch. Never raises.
"""

from __future__ import annotations

from collections.abc import Callable
from dataclasses import dataclass, field
from typing import Any

import numpy as np


@dataclass
class CommandLog:
    """Per tick: the command in force (see the module docstring); ``executor`` is the one whose hooks call it."""

    executor: Any
    dt: float = 0.001
    watch_from: int | None = None
    q: list[np.ndarray] = field(default_factory=list)
    dq: list[np.ndarray] = field(default_factory=list)
    contacts: list[Any] = field(default_factory=list)
    on_step: Callable[[int], None] | None = None

    @property
    def ticks(self) -> int:
        """Ticks logged so far (= the executor's tick counter when every hook ran)."""
        return len(self.q)

    def tick(self, k: int) -> None:
        """After control tick ``k``: the command written then, or the one still in force."""
        ex = self.executor
        out = getattr(ex, "last", None)
        written = out is not None and out.fault is None
        if written:
            c = ex.commanded
            self.q.append(np.array(c.q, dtype=float))
            self.dq.append(np.array(c.dq, dtype=float))
        elif self.q:
            self.q.append(self.q[-1].copy())
            self.dq.append(self.dq[-1].copy())
        else:
            st = ex.robot.read_state()
            q = st.q_commanded if st.q_commanded is not None else st.q
            self.q.append(np.array(q, dtype=float))
            self.dq.append(np.zeros(len(q)))

    def brake_tick(self, k: int) -> None:
        """Tick ``k`` of the safe stop: its brake command (or, after a reflex, the measured state)."""
        c = self.executor.commanded
        self.q.append(np.array(c.q, dtype=float))
        self.dq.append(np.array(c.dq, dtype=float))
