"""What a real-time process asks of the kernel: its scheduling class, its CPU, its memory, its parent's death.

- :func:`scheduling`: ``SCHED_FIFO`` at :data:`FIFO_PRIORITY`, else nice :data:`NICE`, and optionally one CPU;
  every refusal is recorded in the returned dict, never raised;
- :func:`lock_memory`: ``mlockall(MCL_CURRENT)``, the pages mapped now (not ``MCL_FUTURE``: it faults each
  later heap extension in at once, mid-tick);
- :func:`die_with_parent`: ``PR_SET_PDEATHSIG`` = ``SIGKILL``, so a killed daemon leaves no loop behind.
"""

from __future__ import annotations

import ctypes
import os
import signal
from typing import Any

#: Priority asked for under SCHED_FIFO.
FIFO_PRIORITY = 20
#: Nice value asked for when SCHED_FIFO is refused.
NICE = -10
#: ``mlockall`` flag: the pages mapped now.
MCL_CURRENT = 1


def scheduling(pin_cpu: int | None) -> dict[str, Any]:
    """Ask for real-time scheduling (``SCHED_FIFO``, else a lower nice value) and optionally pin to a CPU;
    returns what was granted (every refusal is recorded, never raised)."""
    got: dict[str, Any] = {"policy": "SCHED_OTHER", "nice": os.nice(0), "cpu": None}
    try:
        os.sched_setscheduler(0, os.SCHED_FIFO, os.sched_param(FIFO_PRIORITY))
        got["policy"] = f"SCHED_FIFO/{FIFO_PRIORITY}"
    except (PermissionError, OSError, AttributeError) as exc:
        got["fifo_refused"] = str(exc)
        try:
            got["nice"] = os.nice(NICE - os.nice(0))
        except (PermissionError, OSError) as exc2:
            got["nice_refused"] = str(exc2)
    if pin_cpu is not None:
        try:
            os.sched_setaffinity(0, {pin_cpu})
            got["cpu"] = pin_cpu
        except (OSError, AttributeError) as exc:
            got["pin_refused"] = str(exc)
    return got


def lock_memory() -> str:
    """Lock the pages the process has now in RAM (``mlockall(MCL_CURRENT)``), as real-time loops do. Not
    ``MCL_FUTURE``: it faults every later heap extension in at once, mid-tick (a 14.5 ms tick measured).
    Returns ``"ok"`` or why not."""
    try:
        libc = ctypes.CDLL("libc.so.6", use_errno=True)
        if libc.mlockall(MCL_CURRENT) == 0:
            return "ok"
        return os.strerror(ctypes.get_errno())
    except OSError as exc:
        return str(exc)


def die_with_parent() -> None:
    """Ask the kernel to kill this process when its parent dies (``PR_SET_PDEATHSIG``; nothing where refused)."""
    try:
        libc = ctypes.CDLL("libc.so.6", use_errno=True)
        libc.prctl(1, signal.SIGKILL)  # PR_SET_PDEATHSIG
    except OSError:
        pass
