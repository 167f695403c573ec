"""Why the daemon's control loop runs in its own process: wake-up lateness of a 1 kHz loop, four ways.

``python benchmarks/bench_loop_isolation.py [--seconds 5] [--json]``

The loop is the daemon's pacing (:class:`famhri_rt.daemon.loop_process.LoopClock`)
around a small numpy tick (about 20 us). It runs, for ``--seconds`` each:

1. ``thread``: in a thread of this process, nothing else running;
2. ``thread+busy``: the same beside one busy pure-Python thread (the
   interpreter lock is shared: the loop waits for the busy thread's switch
   interval);
3. ``process+busy``: in a spawned child process, the busy thread in this one;
4. ``process+busy+fifo``: the same with ``SCHED_FIFO`` and the loop pinned to
   the last CPU (the daemon's setting; falls back where refused, and says so).

Printed per case: lateness p50, p99, max (us), ticks more than 1 ms late,
and p99 as a ratio to case 1. The load average is printed with the figures.
"""

from __future__ import annotations

import argparse
import json
import multiprocessing as mp
import os
import sys
import threading
import time
from typing import Any

import numpy as np


def pace(seconds: float, fifo: bool = False, pin: int | None = None) -> dict[str, Any]:
    """Run the paced loop for ``seconds``; returns its lateness figures (us) and the scheduling granted."""
    from famhri_rt.daemon.loop_process import LoopClock, scheduling

    granted = scheduling(pin) if fifo else {"policy": "SCHED_OTHER"}
    clock = LoopClock(0.001)
    x = np.zeros(64)
    late = []
    end = time.perf_counter() + seconds
    while time.perf_counter() < end:
        x += np.sin(x) * 1e-3  # a small tick of work
        late.append(clock.wait())
    lu = np.asarray(late) * 1e6
    return {"ticks": int(lu.size), "p50_us": float(np.percentile(lu, 50)), "p99_us": float(np.percentile(lu, 99)),
            "max_us": float(lu.max()), "over_1ms": int(np.count_nonzero(lu > 1000.0)), "scheduling": granted}


def _child(seconds: float, fifo: bool, pin: int | None, out: Any) -> None:
    out.send(pace(seconds, fifo, pin))


def _busy(stop: threading.Event) -> None:
    n = 0
    while not stop.is_set():
        for i in range(1000):
            n += i * i


def _in_thread(seconds: float, busy: bool) -> dict[str, Any]:
    stop, result = threading.Event(), {}
    worker = threading.Thread(target=_busy, args=(stop,)) if busy else None
    if worker:
        worker.start()
    t = threading.Thread(target=lambda: result.update(pace(seconds)))
    t.start()
    t.join()
    stop.set()
    if worker:
        worker.join()
    return result


def _in_process(seconds: float, fifo: bool) -> dict[str, Any]:
    ctx = mp.get_context("spawn")
    parent, child = ctx.Pipe()
    cpus = sorted(os.sched_getaffinity(0))
    pin = cpus[-1] if fifo and len(cpus) > 1 else None
    p = ctx.Process(target=_child, args=(seconds, fifo, pin, child))
    stop = threading.Event()
    worker = threading.Thread(target=_busy, args=(stop,))
    p.start()
    worker.start()
    result = parent.recv()
    stop.set()
    worker.join()
    p.join()
    return result


def main(argv: list[str] | None = None) -> int:
    ap = argparse.ArgumentParser(description=__doc__.split("\n\n")[0])
    ap.add_argument("--seconds", type=float, default=5.0, help="seconds per case (default 5)")
    ap.add_argument("--json", action="store_true", help="print one JSON object")
    args = ap.parse_args(argv)
    load0 = os.getloadavg()
    cases = {"thread": _in_thread(args.seconds, False), "thread+busy": _in_thread(args.seconds, True),
             "process+busy": _in_process(args.seconds, False), "process+busy+fifo": _in_process(args.seconds, True)}
    ref = max(cases["thread"]["p99_us"], 1.0)
    for c in cases.values():
        c["p99_ratio"] = c["p99_us"] / ref
    out = {"cases": cases, "load_avg": [round(v, 2) for v in load0], "seconds": args.seconds}
    if args.json:
        print(json.dumps(out))
        return 0
    print(f"1 kHz loop wake-up lateness, {args.seconds:.0f} s per case, load average {load0[0]:.2f} at the start")
    print(f"{'case':<20}{'p50 us':>9}{'p99 us':>10}{'max us':>10}{'>1 ms':>7}{'p99 / thread':>14}  scheduling")
    for name, c in cases.items():
        print(f"{name:<20}{c['p50_us']:9.1f}{c['p99_us']:10.1f}{c['max_us']:10.1f}{c['over_1ms']:7d}"
              f"{c['p99_ratio']:14.1f}  {c['scheduling'].get('policy')}")
    return 0


if __name__ == "__main__":
    sys.exit(main())
