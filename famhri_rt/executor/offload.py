"""Where the executor's slow work runs: compiling a step and the pre-segment check.

Compiling a step into segments (:func:`~famhri_rt.skills.compile.compile_step`)
and the pre-segment check (IK of the goal, the swept-mesh sweep;
:class:`~.segment_check.SegmentChecker`) take milliseconds to tens of
milliseconds, many control periods. Inline (no offload) they run between two
ticks, as in simulated time, where nothing waits. A daemon's loop at 1 kHz on
the wall clock must not stop for them: with an :class:`Offload` the executor
submits the job and keeps ticking, holding the arm still, until the answer
arrives (:meth:`famhri_rt.executor.executor.Executor._off`).

:class:`PipeOffload` sends jobs over a :mod:`multiprocessing` connection to a
process running :func:`serve_jobs`. Jobs are numbered; an answer to a job
the loop no longer waits for (its run was stopped meanwhile) is dropped. A job
that raises sends its exception back, and the executor raises it where the
inline call would have.
"""

from __future__ import annotations

import pickle
from multiprocessing.connection import Connection
from typing import Any, Protocol

#: The jobs a worker serves.
JOBS = ("compile", "check")


class Offload(Protocol):
    """Runs executor jobs elsewhere; both calls return at once."""

    def submit(self, job: str, args: tuple[Any, ...]) -> int:
        """Start ``job`` with ``args``; returns its ticket."""
        ...

    def poll(self, ticket: int) -> tuple[bool, Any]:
        """``(True, result or exception)`` once job ``ticket`` is answered, else ``(False, None)``."""
        ...


class PipeOffload:
    """An :class:`Offload` over one end of a pipe whose other end runs :func:`serve_jobs`."""

    def __init__(self, conn: Connection) -> None:
        self.conn = conn
        self._next = 0
        self._answers: dict[int, Any] = {}

    def submit(self, job: str, args: tuple[Any, ...]) -> int:
        """Send ``(ticket, job, args)``; older unanswered tickets are forgotten."""
        if job not in JOBS:
            raise ValueError(f"unknown job {job!r}; jobs are {', '.join(JOBS)}")
        self._next += 1
        self._answers.clear()
        self.conn.send((self._next, job, args))
        return self._next

    def poll(self, ticket: int) -> tuple[bool, Any]:
        """Read what has arrived (never blocks); answers to other tickets are dropped."""
        while self.conn.poll():
            t, value = self.conn.recv()
            if t == self._next:
                self._answers[t] = value
        if ticket in self._answers:
            return True, self._answers.pop(ticket)
        return False, None


def run_job(job: str, args: tuple[Any, ...], checker: Any) -> Any:
    """Run one job in this process (``checker``: a :class:`~.segment_check.SegmentChecker`)."""
    from famhri_rt.skills.compile import compile_step

    if job == "compile":
        return compile_step(*args)
    if job == "check":
        return checker.check(*args)
    raise ValueError(f"unknown job {job!r}")


def serve_jobs(conn: Connection, arm: str = "panda") -> None:
    """Answer jobs from ``conn`` until it closes: ``(ticket, job, args)`` in, ``(ticket, result)`` out, where a
    job that raised answers its exception (or a ``RuntimeError`` naming it when it cannot be pickled)."""
    from famhri_rt.collision.swept import SweptChecker
    from famhri_rt.ik.pose_ik import FastPoseIK
    from famhri_rt.kinematics.ik import IKSettings
    from famhri_rt.kinematics.panda import PandaKinematics
    from famhri_rt.safety.limits import arm_model

    from .segment_check import SegmentChecker

    checker = SegmentChecker(FastPoseIK(IKSettings(limits=arm_model(arm).joints)), SweptChecker(PandaKinematics()))
    while True:
        try:
            ticket, job, args = conn.recv()
        except (EOFError, OSError):
            return
        try:
            value: Any = run_job(job, args, checker)
        except Exception as exc:  # the executor raises it where the inline call would have
            value = exc
        try:
            conn.send((ticket, value))
        except (pickle.PicklingError, TypeError, AttributeError):
            conn.send((ticket, RuntimeError(f"{job} failed: {value!r}")))
        except (BrokenPipeError, OSError):
            return
