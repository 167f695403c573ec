"""The Franka Hand through ``pylibfranka.Gripper``, in a process of its own.

``Gripper.move`` and ``Gripper.grasp`` block for the whole finger motion (hundreds of ms), which the 1 kHz
loop cannot wait for, and pylibfranka holds the interpreter lock while it waits. So the gripper lives in a
``spawn``ed process (:func:`gripper_main`): commands go to it through a pipe, and its finger width (m, the
distance between the fingers) comes back through shared memory, written by a reader thread every
:data:`READ_PERIOD` s; the loop reads the newest width without waiting.

Mapping of the executor's :class:`~famhri_rt.robot.GripperCommand` ``(width, force)``:

- ``force > 0``: a grasp, ``grasp(width, speed, force, epsilon_inner, epsilon_outer)`` with
  ``epsilon_outer`` up to the hand's full opening: whatever width the fingers stop at counts for the hand;
  the executor's own grasp check (FLT516) judges the settled width against the object;
- ``force == 0``: ``move(width, speed)`` (open, release).

``Gripper.stop()`` is never called: on franka-sim it opens the fingers fully, which would drop a held object.
"""

from __future__ import annotations

import multiprocessing as mp
import threading
import time
from dataclasses import dataclass
from multiprocessing.connection import Connection
from typing import Any

from famhri_rt.robot import GRIPPER_MAX_WIDTH, GripperCommand

#: Seconds between two width readings published to the loop.
READ_PERIOD = 0.01
#: Finger speed of moves and grasps (m/s).
SPEED = 0.05
#: Seconds the process may take to connect.
CONNECT_TIMEOUT = 20.0


@dataclass(frozen=True)
class GripperReport:
    """The last command's outcome: its number, whether it was a grasp, and ``ok`` (libfranka's answer)."""

    number: int
    grasp: bool
    ok: bool
    error: str = ""


class FrankaGripper:
    """The loop's handle on the gripper process: :meth:`command` never blocks; :attr:`width` is shared memory."""

    def __init__(self, host: str, port_check: bool = True) -> None:
        ctx = mp.get_context("spawn")
        self._width = ctx.Value("d", GRIPPER_MAX_WIDTH, lock=False)
        self._conn, child = ctx.Pipe()
        self.process = ctx.Process(target=gripper_main, args=(host, child, self._width), name="famhri-gripper",
                                   daemon=True)
        self.process.start()
        if not self._conn.poll(CONNECT_TIMEOUT):
            self.close()
            raise ConnectionError(f"the gripper at {host} did not answer within {CONNECT_TIMEOUT:g} s")
        kind, detail = self._conn.recv()
        if kind != "ready":
            self.close()
            raise ConnectionError(f"cannot connect to the gripper at {host}: {detail}")
        self._number = 0
        self.reports: list[GripperReport] = []

    @property
    def width(self) -> float:
        """The newest measured finger width (m)."""
        return float(self._width.value)

    def command(self, cmd: GripperCommand) -> int:
        """Send ``cmd`` to the process (returns at once); returns its number.

        A command that closes the fingers (``cmd.width`` below the measured width) is a grasp with
        ``cmd.force``; one that opens them is a move, which never squeezes (the executor's opening commands
        carry a force too: a grasp toward 8 cm would close on the object between the fingers)."""
        self._number += 1
        force = float(cmd.force) if float(cmd.width) < self.width else 0.0
        self._conn.send(("command", self._number, float(cmd.width), force))
        return self._number

    def poll_reports(self) -> list[GripperReport]:
        """Reports of finished commands that arrived since the last call."""
        new = []
        while self._conn.poll():
            kind, payload = self._conn.recv()
            if kind == "done":
                new.append(GripperReport(**payload))
        self.reports.extend(new)
        return new

    def close(self) -> None:
        """End the process (the fingers stay where they are)."""
        try:
            self._conn.send(("quit",))
        except (OSError, BrokenPipeError):
            pass
        self.process.join(2.0)
        if self.process.is_alive():
            self.process.terminate()
            self.process.join(2.0)


def gripper_main(host: str, conn: Connection, width: Any) -> None:
    """Entry point of the gripper process: connect, publish the width, run commands until ``quit``."""
    try:
        import pylibfranka

        gripper = pylibfranka.Gripper(host)
        width.value = float(gripper.read_once().width)
    except Exception as exc:  # no pylibfranka, no gripper server, wrong version
        conn.send(("error", f"{type(exc).__name__}: {exc}"))
        return
    conn.send(("ready", ""))
    lock, alive = threading.Lock(), [True]

    def read() -> None:
        while alive[0]:
            try:
                with lock:
                    width.value = float(gripper.read_once().width)
            except Exception:  # a reading lost during a command: the next one comes
                pass
            time.sleep(READ_PERIOD)

    reader = threading.Thread(target=read, name="gripper-reader", daemon=True)
    reader.start()
    while True:
        try:
            msg = conn.recv()
        except (EOFError, OSError):
            break
        if msg[0] == "quit":
            break
        _, number, target, force = msg
        grasp = force > 0.0
        try:
            if grasp:
                ok = bool(gripper.grasp(max(0.0, target), SPEED, force, GRIPPER_MAX_WIDTH, GRIPPER_MAX_WIDTH))
            else:
                ok = bool(gripper.move(min(max(target, 0.0), GRIPPER_MAX_WIDTH), SPEED))
            report = {"number": number, "grasp": grasp, "ok": ok, "error": ""}
        except Exception as exc:  # a gripper error is reported, the width still tells the loop where it is
            report = {"number": number, "grasp": grasp, "ok": False, "error": f"{type(exc).__name__}: {exc}"}
        try:
            conn.send(("done", report))
        except (OSError, BrokenPipeError):
            break
    alive[0] = False
