"""Shared memory between the daemon and its control-loop process: tick ring, state snapshot, scene slot, stop latch.

Everything here is lock-free for the loop: the loop process is the only
writer of the ring and the snapshot, the daemon the only writer of the scene
slot and the stop latch, and each reader copies what it needs.

- :class:`TickRing`: one row of ``WIDTH`` doubles per control tick
  (:data:`COLUMNS`): the loop's tick number, simulated time (s), wake-up
  lateness and compute time (s), flags, the commanded ``q`` (rad) and ``dq``
  (rad/s), the measured TCP and the reference position (m). ``SLOTS`` rows
  (32.8 s at 1 kHz) are kept; the daemon drains it every few tens of ms.
- :class:`Snapshot`: the MuJoCo integration state (``mj_getState`` with
  ``mjSTATE_INTEGRATION``) behind a sequence lock (odd while being written),
  for the daemon's renders and ground-truth scenes from a copy of the world.
- :class:`SceneSlot`: the newest perceived scene, pickled, behind a sequence
  lock; the loop unpickles it only when its version changed.
- :class:`StopLatch`: a request counter, a reason code and the loop tick at
  which the request was received (:data:`REASONS`).
"""

from __future__ import annotations

import ctypes
import pickle
from multiprocessing.context import BaseContext
from typing import Any

import numpy as np

#: Columns of a tick row.
COLUMNS: tuple[str, ...] = ("tick", "t", "lateness", "compute", "flags", "run",
                            *(f"q{i}" for i in range(7)), *(f"dq{i}" for i in range(7)),
                            "tcp_x", "tcp_y", "tcp_z", "ref_x", "ref_y", "ref_z")
WIDTH = len(COLUMNS)
#: Rows kept in the ring.
SLOTS = 1 << 15
#: Flag bits of a tick row; the running segment's step index is stored from bit ``STEP_SHIFT`` up.
F_RUN, F_POUR, F_BRAKE, F_TRANSIT = 1, 2, 4, 8
STEP_SHIFT = 8
#: Reasons of a stop request, by code.
REASONS = {1: "e-stop", 2: "cancel", 3: "shutdown"}
#: Bytes of the scene slot.
SCENE_BYTES = 1 << 18


class TickRing:
    """Ring of tick rows; :meth:`write` in the loop, :meth:`read_since` in the daemon."""

    def __init__(self, ctx: BaseContext) -> None:
        self._buf = ctx.RawArray(ctypes.c_double, SLOTS * WIDTH)
        self._head = ctx.RawValue(ctypes.c_longlong, 0)

    def _rows(self) -> np.ndarray:
        return np.frombuffer(self._buf, dtype=np.float64).reshape(SLOTS, WIDTH)

    def attach(self) -> None:
        """Map the buffer once in this process (call before the first write or read)."""
        self.rows = self._rows()

    @property
    def head(self) -> int:
        """Rows written so far."""
        return int(self._head.value)

    def write(self, row: np.ndarray) -> None:
        """Append one row (``WIDTH`` values)."""
        h = self._head.value
        self.rows[h % SLOTS] = row
        self._head.value = h + 1

    def read_since(self, start: int) -> tuple[np.ndarray, int, int]:
        """``(rows, next start, rows lost)``: the rows written from ``start`` on (a copy); rows overwritten
        before they were read are skipped and counted."""
        head = self.head
        lost = max(0, head - start - SLOTS + 1024)  # keep clear of the rows being written
        start += lost
        if head <= start:
            return np.empty((0, WIDTH)), start, lost
        idx = np.arange(start, head) % SLOTS
        return self.rows[idx].copy(), head, lost


class Snapshot:
    """The simulation state behind a sequence lock; room for ``capacity`` values (a rebuilt scene may have
    another state size: :attr:`length` is the current one)."""

    def __init__(self, ctx: BaseContext, capacity: int) -> None:
        self.capacity = int(capacity)
        self._buf = ctx.RawArray(ctypes.c_double, self.capacity)
        self._len = ctx.RawValue(ctypes.c_longlong, 0)
        self._seq = ctx.RawValue(ctypes.c_longlong, 0)

    @property
    def length(self) -> int:
        """Values in the newest state."""
        return int(self._len.value)

    def attach(self) -> None:
        """Map the buffer once in this process."""
        self.values = np.frombuffer(self._buf, dtype=np.float64)

    def write(self, state: np.ndarray) -> None:
        """Publish ``state`` (the writer's only call); ``ValueError`` when it exceeds the capacity."""
        n = state.shape[0]
        if n > self.capacity:
            raise ValueError(f"a state of {n} values does not fit the snapshot's {self.capacity}")
        self._seq.value += 1
        self.values[:n] = state
        self._len.value = n
        self._seq.value += 1

    def read(self, out: np.ndarray) -> bool:
        """Copy the newest complete state into ``out`` (of :attr:`length` values); False when nothing was
        published yet or the state has another length (a scene rebuilt meanwhile)."""
        for _ in range(1000):
            s0 = self._seq.value
            if s0 % 2:
                continue
            if self._len.value != out.shape[0]:
                return False
            out[:] = self.values[: out.shape[0]]
            if self._seq.value == s0:
                return s0 > 0
        return False


class SceneSlot:
    """The newest scene, pickled, behind a sequence lock."""

    def __init__(self, ctx: BaseContext) -> None:
        self._buf = ctx.RawArray(ctypes.c_ubyte, SCENE_BYTES)
        self._len = ctx.RawValue(ctypes.c_longlong, 0)
        self._seq = ctx.RawValue(ctypes.c_longlong, 0)
        self._seen = -1
        self._value: Any = None

    def put(self, scene: Any) -> None:
        """Publish ``scene`` (the daemon's only call); ``ValueError`` when it does not fit."""
        data = pickle.dumps(scene, protocol=pickle.HIGHEST_PROTOCOL)
        if len(data) > SCENE_BYTES:
            raise ValueError(f"a scene of {len(data)} bytes does not fit the {SCENE_BYTES}-byte slot")
        self._seq.value += 1
        ctypes.memmove(self._buf, data, len(data))
        self._len.value = len(data)
        self._seq.value += 1

    @property
    def version(self) -> int:
        """How many scenes were published."""
        return int(self._seq.value) // 2

    def get(self) -> Any:
        """The newest scene (the same object until a newer one is published), or None before the first."""
        for _ in range(1000):
            s0 = self._seq.value
            if s0 == self._seen or s0 == 0:
                return self._value
            if s0 % 2:
                continue
            data = bytes(memoryview(self._buf)[: self._len.value])  # type: ignore[arg-type]
            if self._seq.value == s0:
                self._seen, self._value = s0, pickle.loads(data)
                return self._value
        return self._value


class StopLatch:
    """Stop requests from the daemon to the loop: counter, reason code, tick received."""

    def __init__(self, ctx: BaseContext) -> None:
        self._v = ctx.RawArray(ctypes.c_longlong, 3)

    def request(self, code: int, received_tick: int) -> int:
        """Post a request (``code`` in :data:`REASONS`) received at loop tick ``received_tick``; returns its number."""
        self._v[1], self._v[2] = int(code), int(received_tick)
        self._v[0] += 1
        return int(self._v[0])

    def read(self) -> tuple[int, int, int]:
        """``(number, code, received tick)`` of the newest request (number 0: none yet)."""
        n = self._v[0]
        return int(n), int(self._v[1]), int(self._v[2])
