"""The two fixed TCP ports franka-sim serves, and who holds them.

libfranka always dials port 1337 (the arm) and 1338 (the gripper), so only
one franka-sim (or robot bridge) can run on a machine at a time. franka-sim
binds them on all interfaces, without ``SO_REUSEPORT``; a free port is one
this process can bind the same way. Listening sockets are read from
``/proc/net/tcp`` (Linux), so checking never connects: a connection would
take franka-sim's single client slot.
"""

from __future__ import annotations

import errno
import os
import socket
from pathlib import Path

#: libfranka's arm command port (fixed in libfranka; it cannot be changed).
ARM_PORT = 1337
#: The Franka Hand's command port.
GRIPPER_PORT = 1338
#: The only address clients use to reach franka-sim.
HOST = "127.0.0.1"
_TCP_LISTEN = "0A"


def port_is_free(port: int) -> bool:
    """Whether ``0.0.0.0:port`` can be bound now (what franka-sim will try)."""
    sock = socket.socket(socket.AF_INET, socket.SOCK_STREAM)
    sock.setsockopt(socket.SOL_SOCKET, socket.SO_REUSEADDR, 1)
    try:
        sock.bind(("0.0.0.0", port))
    except OSError as exc:
        if exc.errno == errno.EADDRINUSE:
            return False
        raise
    finally:
        sock.close()
    return True


def _listening_inodes(port: int) -> set[str]:
    inodes: set[str] = set()
    for table in ("/proc/net/tcp", "/proc/net/tcp6"):
        try:
            lines = Path(table).read_text().splitlines()[1:]
        except OSError:
            continue
        for line in lines:
            fields = line.split()
            if len(fields) > 9 and fields[3] == _TCP_LISTEN and int(fields[1].rsplit(":", 1)[1], 16) == port:
                inodes.add(fields[9])
    return inodes


def is_listening(port: int) -> bool:
    """Whether some process listens on TCP ``port`` (any address)."""
    return bool(_listening_inodes(port))


def port_holder(port: int) -> str:
    """``"pid 123 (python run_server.py ...)"`` for the process listening on ``port``, or a hint.

    Only processes this user may inspect are found; otherwise the answer says so.
    """
    inodes = {f"socket:[{inode}]" for inode in _listening_inodes(port)}
    if not inodes:
        return "no listener found (the port may be in TIME_WAIT or bound without listening)"
    for proc in Path("/proc").iterdir():
        if not proc.name.isdigit():
            continue
        try:
            for fd in (proc / "fd").iterdir():
                if os.readlink(fd) in inodes:
                    cmdline = (proc / "cmdline").read_bytes().replace(b"\0", b" ").decode(errors="replace").strip()
                    return f"pid {proc.name} ({cmdline[:160]})"
        except OSError:
            continue
    return "a process this user cannot inspect"
