"""Run a target on n generated inputs and count what happened.

Input ``i`` of target ``T`` under seed ``s`` comes from
``random.Random(f"{s}:{T}:{i}")``: the same seed gives the same inputs, and one
input can be regenerated alone. For every input the runner measures:

- the CPU time of the feed (ms; the process's, so that the other jobs of a
  shared machine do not count) and its wall time; CPU time over :data:`HANG_S`
  is a *hang*, and a guard timer (SIGALRM, main thread only) ends a feed after
  :data:`GUARD_S` of wall time, a hang too;
- memory: the growth of the process's peak resident set during the feed, on
  every input, and, on the inputs chosen for it, the peak traced by
  :mod:`tracemalloc` above what was allocated before (MB; numpy arrays are
  traced) in a second, traced run (tracing slows a feed several times, so it
  never runs during the timed one); either over :data:`MEMORY_LIMIT_MB` is a
  *blow-up*;
- the verdict: answer, clear error (a documented exception with a message),
  or traceback (see :mod:`.target`).

An input that gives a traceback, a hang or a blow-up is written to
``out/<target>/<seed>-<i><suffix>`` with a ``.txt`` note saying what happened,
so it can be replayed (:func:`feed_one`).
"""

from __future__ import annotations

import random
import resource
import signal
import threading
import time
import traceback
import tracemalloc
from collections.abc import Callable
from dataclasses import asdict, dataclass, field
from pathlib import Path

from .target import Target
from .workspace import Workspace

#: An input that takes longer than this (s) is a hang.
HANG_S = 1.0
#: A feed still running after this (s) is stopped by the guard timer.
GUARD_S = 10.0
#: Traced memory above this (MB) during one input is a blow-up.
MEMORY_LIMIT_MB = 256.0


class _GuardTimeout(BaseException):
    """Raised inside a feed by the guard timer (not an ``Exception``: readers must not swallow it)."""


@dataclass
class Verdict:
    """What one input did: ``kind`` answer | error | traceback | hang | blowup, CPU and wall time (ms), peak (MB)."""

    kind: str
    ms: float
    peak_mb: float
    detail: str = ""
    wall_ms: float = 0.0


@dataclass
class Stats:
    """Counts for one target (the ``--json`` row plus detail)."""

    inputs: int = 0
    tracebacks: int = 0
    hangs: int = 0
    guard_stops: int = 0
    blowups: int = 0
    errors: int = 0
    answers: int = 0
    slowest_ms: float = 0.0
    slowest_wall_ms: float = 0.0
    slowest_input: int | None = None
    peak_mb: float = 0.0
    traced: int = 0
    wall_s: float = 0.0
    saved: list[str] = field(default_factory=list)
    first_failure: str | None = None

    def row(self) -> dict[str, object]:
        """The JSON form: the four fields of the issue, then the detail."""
        d = asdict(self)
        d["slowest_ms"] = round(self.slowest_ms, 3)
        d["slowest_wall_ms"] = round(self.slowest_wall_ms, 3)
        d["peak_mb"] = round(self.peak_mb, 3)
        d["wall_s"] = round(self.wall_s, 2)
        return {k: d[k] for k in ("inputs", "tracebacks", "slowest_ms", "peak_mb", "hangs", "guard_stops", "blowups", "errors",
                                  "answers", "slowest_input", "slowest_wall_ms", "traced", "wall_s", "saved", "first_failure")}


def input_of(target: Target, seed: int, index: int) -> bytes:
    """Input ``index`` of ``target`` under ``seed`` (deterministic)."""
    return target.generate(random.Random(f"{seed}:{target.name}:{index}"))


def _on_alarm(signum: int, frame: object) -> None:
    raise _GuardTimeout()


def _rss_mb() -> float:
    """Peak resident set of this process so far (MB; Linux reports KiB)."""
    return resource.getrusage(resource.RUSAGE_SELF).ru_maxrss / 1024.0


def _run(target: Target, data: bytes, ws: Workspace, guard: bool) -> tuple[str, str]:
    """One feed: (kind, detail), judged as :mod:`.target` says."""
    try:
        if guard:
            signal.setitimer(signal.ITIMER_REAL, GUARD_S)
        try:
            return target.feed(data, ws), ""
        finally:
            if guard:
                signal.setitimer(signal.ITIMER_REAL, 0.0)
    except _GuardTimeout:
        return "hang", f"stopped after {GUARD_S:g} s of wall time"
    except KeyboardInterrupt:
        raise
    except BaseException as exc:  # noqa: BLE001 - judging every exception is the point
        if isinstance(exc, target.errors) and str(exc).strip():
            return "error", f"{type(exc).__name__}: {exc}"
        return "traceback", traceback.format_exc()


def feed_one(target: Target, data: bytes, ws: Workspace, *, trace_memory: bool = True) -> Verdict:
    """Feed ``data`` to ``target``, timed; with ``trace_memory`` once more under :mod:`tracemalloc`; judge it."""
    guard = threading.current_thread() is threading.main_thread()
    previous = signal.signal(signal.SIGALRM, _on_alarm) if guard else None
    try:
        rss0 = _rss_mb()
        c0, t0 = time.process_time(), time.perf_counter()
        kind, detail = _run(target, data, ws, guard)
        ms, wall_ms = (time.process_time() - c0) * 1e3, (time.perf_counter() - t0) * 1e3
        peak = _rss_mb() - rss0
        if trace_memory and kind != "hang":
            started = not tracemalloc.is_tracing()
            if started:
                tracemalloc.start()
            tracemalloc.reset_peak()
            base = tracemalloc.get_traced_memory()[0]
            _run(target, data, ws, guard)
            peak = max(peak, (tracemalloc.get_traced_memory()[1] - base) / 2**20)
            if started:
                tracemalloc.stop()
    finally:
        if guard:
            signal.signal(signal.SIGALRM, previous)
    if kind in ("answer", "error") and ms > HANG_S * 1e3:
        kind, detail = "hang", f"took {ms:.0f} ms of CPU time ({wall_ms:.0f} ms wall)"
    elif kind in ("answer", "error") and peak > MEMORY_LIMIT_MB:
        kind, detail = "blowup", f"peak {peak:.0f} MB"
    return Verdict(kind, ms, max(0.0, peak), detail, wall_ms)


def _save(out: Path, target: Target, seed: int, index: int, data: bytes, verdict: Verdict) -> str:
    folder = out / target.name
    folder.mkdir(parents=True, exist_ok=True)
    path = folder / f"{seed}-{index}{target.suffix}"
    path.write_bytes(data)
    note = (f"target {target.name}, seed {seed}, input {index}: {verdict.kind} ({verdict.ms:.1f} ms CPU, "
            f"{verdict.peak_mb:.1f} MB)\nreplay: python benchmarks/fuzz.py --target {target.name} --replay {path}\n\n"
            f"{verdict.detail}\n")
    path.with_name(path.name + ".txt").write_text(note, encoding="utf-8")
    return str(path)


def run_target(target: Target, n: int, *, seed: int = 0, out: Path | None = None, memory_every: int = 10,
               progress: Callable[[int], None] | None = None, max_s: float | None = None) -> Stats:
    """Feed ``n`` generated inputs to ``target``; failing inputs saved under ``out`` when given.

    Every ``memory_every``-th input (0: none) is also run under :mod:`tracemalloc`. With
    ``max_s`` the run stops after that many seconds of wall time (``inputs`` says how far it got).
    """
    if target.setup is not None:
        target.setup()
    stats = Stats()
    ws = Workspace()
    t_start = time.perf_counter()
    try:
        for i in range(n):
            if max_s is not None and time.perf_counter() - t_start > max_s:
                break
            data = input_of(target, seed, i)
            traced = memory_every > 0 and i % memory_every == 0
            v = feed_one(target, data, ws, trace_memory=traced)
            stats.inputs += 1
            stats.traced += traced
            if v.ms > stats.slowest_ms:
                stats.slowest_ms, stats.slowest_input = v.ms, i
            stats.slowest_wall_ms = max(stats.slowest_wall_ms, v.wall_ms)
            stats.peak_mb = max(stats.peak_mb, v.peak_mb)
            if v.kind == "answer":
                stats.answers += 1
            elif v.kind == "error":
                stats.errors += 1
            else:
                stats.tracebacks += v.kind == "traceback"
                stats.hangs += v.kind == "hang"
                stats.guard_stops += v.detail.startswith("stopped after")
                stats.blowups += v.kind == "blowup"
                if stats.first_failure is None:
                    stats.first_failure = f"input {i}: {v.kind}: {v.detail.strip().splitlines()[-1] if v.detail.strip() else ''}"
                if out is not None:
                    stats.saved.append(_save(out, target, seed, i, data, v))
            if progress is not None:
                progress(1)
    finally:
        ws.close()
    stats.wall_s = time.perf_counter() - t_start
    return stats
