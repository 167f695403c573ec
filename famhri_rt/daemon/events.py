"""The daemon's event stream: publishers in any thread, subscribers on the server's event loop.

Each event is ``{"type": KIND, "t": wall-clock s, "seq": n, "data": payload}``.
A subscriber is an :class:`asyncio.Queue` of at most :data:`QUEUE_LEN` events
on the server's loop; :meth:`EventBus.publish` hands events over with
``call_soon_threadsafe`` and drops the oldest event of a subscriber that does
not keep up (a slow client never holds up the daemon).
"""

from __future__ import annotations

import asyncio
import itertools
import threading
import time
from typing import Any

#: Events a subscriber may fall behind by before the oldest are dropped.
QUEUE_LEN = 1000


class EventBus:
    """Fan-out of events to the subscribed queues."""

    def __init__(self) -> None:
        self._subs: list[tuple[asyncio.AbstractEventLoop, asyncio.Queue[dict[str, Any]]]] = []
        self._lock = threading.Lock()
        self._seq = itertools.count(1)

    def subscribe(self) -> asyncio.Queue[dict[str, Any]]:
        """A new queue on the running event loop."""
        q: asyncio.Queue[dict[str, Any]] = asyncio.Queue(QUEUE_LEN)
        with self._lock:
            self._subs.append((asyncio.get_running_loop(), q))
        return q

    def unsubscribe(self, q: asyncio.Queue[dict[str, Any]]) -> None:
        """Forget ``q``."""
        with self._lock:
            self._subs = [(lp, x) for lp, x in self._subs if x is not q]

    def publish(self, kind: str, payload: dict[str, Any]) -> None:
        """Send an event to every subscriber (from any thread)."""
        event = {"type": kind, "t": time.time(), "seq": next(self._seq), "data": payload}
        with self._lock:
            subs = list(self._subs)
        for loop, q in subs:
            try:
                loop.call_soon_threadsafe(_put, q, event)
            except RuntimeError:  # that loop is closed
                self.unsubscribe(q)


def _put(q: asyncio.Queue[dict[str, Any]], event: dict[str, Any]) -> None:
    if q.full():
        q.get_nowait()
    q.put_nowait(event)
