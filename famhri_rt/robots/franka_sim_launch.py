"""Run franka-sim's server with a lost-command counter and a clean SIGTERM.

Run as a script by franka-sim's venv python (it imports only the standard
library and ``franka_sim``)::

    python franka_sim_launch.py --status STATUS.json [--rt-priority P] [--nice N] -- [run_server flags]

``--rt-priority P`` puts the whole server under ``SCHED_FIFO`` P before its
threads start (``--nice N`` where that is refused). A real FR3's control box is
a real-time machine of its own; on a shared host the test robot runs at
FIFO 40 (:data:`~famhri_rt.robots.franka_sim_process.SERVER_RT_PRIORITY`,
below libfranka's 99 on the loop's own CPU), so the job and gripper processes
that share its CPU cannot delay its cycle.

franka-sim keeps no running total of lost commands. What it reports is
``control_command_success_rate`` (the share of the last 100 cycles answered in
time, in every RobotState), a warning when 20 cycles in a row are lost, and
the ``communication_constraints_violation`` abort. Its own per-cycle judgement
is :meth:`franka_sim.comm_constraints.CommConstraintTracker.tick`, whose
outcome says whether the cycle that just closed was counted (a motion is
running and answered) and lost. This launcher wraps that method and sums the
outcomes over the process's life; a thread writes them to ``STATUS.json``
every :data:`STATUS_PERIOD_S` (atomically) and once more at exit::

    {"pid", "written_at" (Unix s), "counted_cycles", "lost_cycles",
     "max_consecutive_lost", "violations", "motions"}

SIGTERM is turned into the KeyboardInterrupt franka-sim's ``run_server``
already handles, so it closes its sockets and stops its threads. The
``robot_descriptions`` package (franka-sim's downloader) is made unimportable:
with ``$FR3_MJCF`` set it is never needed, and nothing may download.
"""

from __future__ import annotations

import argparse
import json
import os
import signal
import sys
import threading
import time
from pathlib import Path

#: How often the status file is rewritten (s).
STATUS_PERIOD_S = 0.2


class LostCommandCounter:
    """Totals of franka-sim's per-cycle outcomes (cycles; written by its publish thread)."""

    def __init__(self) -> None:
        self.counted_cycles = 0
        self.lost_cycles = 0
        self.max_consecutive_lost = 0
        self.violations = 0
        self.motions = 0

    def snapshot(self) -> dict[str, float | int]:
        """The totals, stamped with this process's pid and the time (Unix s)."""
        return {"pid": os.getpid(), "written_at": time.time(), "counted_cycles": self.counted_cycles,
                "lost_cycles": self.lost_cycles, "max_consecutive_lost": self.max_consecutive_lost,
                "violations": self.violations, "motions": self.motions}


def install_counter(counter: LostCommandCounter) -> None:
    """Wrap the tracker class's ``tick`` and ``start_motion`` (every connection's tracker)."""
    from franka_sim.comm_constraints import CommConstraintTracker  # noqa: PLC0415

    tick, start_motion = CommConstraintTracker.tick, CommConstraintTracker.start_motion

    def counted_tick(self, published_id):  # type: ignore[no-untyped-def]
        outcome = tick(self, published_id)
        if outcome.active:
            counter.counted_cycles += 1
            if outcome.lost:
                counter.lost_cycles += 1
                counter.max_consecutive_lost = max(counter.max_consecutive_lost, outcome.consecutive_lost)
        if outcome.violation_triggered:
            counter.violations += 1
        return outcome

    def counted_start(self, motion_id=0):  # type: ignore[no-untyped-def]
        counter.motions += 1
        return start_motion(self, motion_id)

    CommConstraintTracker.tick = counted_tick  # type: ignore[method-assign]
    CommConstraintTracker.start_motion = counted_start  # type: ignore[method-assign]


def write_status(path: Path, counter: LostCommandCounter) -> None:
    """Replace ``path`` with the counter's snapshot (write, then rename)."""
    tmp = path.with_name(path.name + ".tmp")
    tmp.write_text(json.dumps(counter.snapshot()))
    os.replace(tmp, path)


def _status_loop(path: Path, counter: LostCommandCounter) -> None:
    while True:
        try:
            write_status(path, counter)
        except OSError:
            pass
        time.sleep(STATUS_PERIOD_S)


def _schedule(rt_priority: int, nice: int) -> None:
    """The server's scheduling, set before any of its threads exists so that every thread inherits it."""
    if rt_priority:
        try:
            os.sched_setscheduler(0, os.SCHED_FIFO, os.sched_param(rt_priority))
            return
        except (OSError, AttributeError) as exc:
            print(f"note: no SCHED_FIFO {rt_priority} ({exc}); niceness {nice} instead", file=sys.stderr)
    if nice:
        try:
            os.setpriority(os.PRIO_PROCESS, 0, nice)
        except OSError as exc:
            print(f"note: cannot set niceness {nice} ({exc}); running at the default", file=sys.stderr)


def _sigterm(_signum: int, _frame: object) -> None:
    raise KeyboardInterrupt


def main(argv: list[str] | None = None) -> int:
    """Parse ``--status FILE -- FLAGS``, install the counter, run franka-sim's server."""
    parser = argparse.ArgumentParser(description=__doc__.splitlines()[0])
    parser.add_argument("--status", type=Path, required=True)
    parser.add_argument("--rt-priority", type=int, default=0,
                        help="SCHED_FIFO priority for the whole server (0: ordinary scheduling)")
    parser.add_argument("--nice", type=int, default=0, help="niceness where the real-time class is refused")
    parser.add_argument("server_args", nargs=argparse.REMAINDER)
    args = parser.parse_args(argv)
    _schedule(args.rt_priority, args.nice)
    server_args = [a for a in args.server_args if a != "--"]
    if "--gripper-physics" in server_args:
        print("error: --gripper-physics downloads a hand model; not allowed here", file=sys.stderr)
        return 2
    if not os.environ.get("FR3_MJCF"):
        print("error: $FR3_MJCF is not set; franka-sim would download its model", file=sys.stderr)
        return 2
    sys.modules["robot_descriptions"] = None  # type: ignore[assignment]  # import fails: no download
    counter = LostCommandCounter()
    install_counter(counter)
    threading.Thread(target=_status_loop, args=(args.status, counter), daemon=True, name="status").start()
    signal.signal(signal.SIGTERM, _sigterm)
    from franka_sim import run_server  # noqa: PLC0415

    sys.argv = ["franka-sim", *server_args]
    try:
        run_server.main()
    except KeyboardInterrupt:
        pass
    except SystemExit as exc:
        return int(exc.code or 0) if not isinstance(exc.code, str) else 1
    finally:
        try:
            write_status(args.status, counter)
        except OSError:
            pass
    return 0


if __name__ == "__main__":
    sys.exit(main())
