"""The external stop: a latch another thread sets and the loop polls once per tick.

``Executor.request_stop(reason)`` is the one stop path for anything outside
the loop (a daemon's e-stop, a cancel, a shutdown). The caller's thread only
stores the reason and the tick it arrived at, under a lock; the loop's thread
reads the latch after every tick and, when it is set, raises FLT521 and runs
the same jerk-limited safe stop as every other fault. A request that arrives
during tick ``k`` is therefore seen at the end of tick ``k`` or ``k + 1``
(within 2 ticks). While the safe stop of another fault runs, a request is
accepted but changes nothing (the arm is already stopping). Requests while
no run is executing are refused (nothing to stop), so a stale cancel can
never stop the next run.
"""

from __future__ import annotations

import threading


class StopRequest:
    """Thread-safe latch: :meth:`request` from any thread, :meth:`pending` from the loop."""

    def __init__(self) -> None:
        self._lock = threading.Lock()
        self._armed = False
        self._stopping = False
        self._reason: str | None = None
        self._tick = -1

    def arm(self) -> None:
        """A run begins: requests are accepted from now on (any old request is dropped)."""
        with self._lock:
            self._armed, self._stopping, self._reason, self._tick = True, False, None, -1

    def stopping(self) -> None:
        """The safe stop has begun: later requests are accepted and change nothing."""
        with self._lock:
            self._stopping = True

    def disarm(self) -> None:
        """The run is over: later requests are refused."""
        with self._lock:
            self._armed = self._stopping = False

    def request(self, reason: str, tick: int) -> bool:
        """Latch ``reason`` (first request wins) at loop tick ``tick``; False when no run is executing."""
        with self._lock:
            if not self._armed:
                return False
            if self._reason is None and not self._stopping:
                self._reason, self._tick = str(reason) or "stop requested", int(tick)
            return True

    def pending(self) -> tuple[str, int] | None:
        """``(reason, tick requested)`` once a request is latched, else ``None`` (cheap: no lock when unset)."""
        if self._reason is None:
            return None
        with self._lock:
            return (self._reason, self._tick) if self._reason is not None else None
