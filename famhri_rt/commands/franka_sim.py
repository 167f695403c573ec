"""``famhri franka-sim``: run the test robot (franka-sim, a MuJoCo FR3) in the foreground.

    famhri franka-sim                              # empty hand, pinned off the loop's CPU
    famhri franka-sim --gripper-object-width 0.05  # a 5 cm object between the fingers
    famhri franka-sim --cpu 0                      # pin it to CPU 0

It starts franka-sim from its own venv with ``--enforce-comm-constraints
--enforce-motion-limits`` on the local FR3 model (no download), prints one
line once it accepts connections on 127.0.0.1:1337 (gripper 1338), and stops
it cleanly on SIGTERM or SIGINT (exit 0). Exit 2 when the venv is missing
(with the install line) or a port is taken; exit 1 when franka-sim fails to
start or dies while running (with its log tail). See docs/franka.md.
"""

from __future__ import annotations

import argparse
import os
import signal
import sys
import threading
from typing import Any

from famhri_rt.robots.franka_sim_errors import FrankaSimError, FrankaSimPortBusy, FrankaSimUnavailable
from famhri_rt.robots.franka_sim_ports import ARM_PORT, GRIPPER_PORT, HOST
from famhri_rt.robots.franka_sim_process import FrankaSimServer, cpus_off_loop

#: How often the foreground loop checks that franka-sim is still alive (s).
_POLL_S = 0.5


def register(subparsers: Any) -> None:
    """Add the ``franka-sim`` subcommand."""
    p = subparsers.add_parser("franka-sim", help="run franka-sim (a simulated FR3 on 127.0.0.1:1337) in the foreground",
                              description=__doc__, formatter_class=argparse.RawDescriptionHelpFormatter)
    p.add_argument("--gripper-object-width", type=float, default=None, metavar="W",
                   help="width (m, 0..0.08) of the simulated object between the fingers; default: an empty hand")
    p.add_argument("--cpu", type=int, default=None, metavar="N",
                   help="pin franka-sim to CPU N (default: every CPU but the last, which the control loop uses)")
    p.add_argument("--start-timeout", type=float, default=30.0, metavar="S", help="seconds to wait for it (30)")
    p.set_defaults(func=run)


def run(args: argparse.Namespace) -> int:
    """Start franka-sim, announce it, wait for a signal or its death, stop it."""
    width = args.gripper_object_width
    if width is not None and not 0.0 <= width <= 0.08:
        print("famhri franka-sim: --gripper-object-width must be within 0..0.08 m", file=sys.stderr)
        return 2
    if args.cpu is not None and args.cpu not in os.sched_getaffinity(0):
        print(f"famhri franka-sim: CPU {args.cpu} is not available to this process", file=sys.stderr)
        return 2
    cpus = (args.cpu,) if args.cpu is not None else cpus_off_loop()
    asked = threading.Event()
    previous = {sig: signal.signal(sig, lambda signum, frame: asked.set()) for sig in (signal.SIGTERM, signal.SIGINT)}
    server = FrankaSimServer(gripper_object_width=width, cpus=cpus, start_timeout_s=args.start_timeout)
    try:
        server.start()
        if asked.is_set():
            return 0
        print(f"franka-sim accepting connections on {HOST}:{ARM_PORT} (gripper {GRIPPER_PORT}); "
              f"log {server.log_path}", flush=True)
        while not asked.wait(_POLL_S):
            if not server.running:
                print(f"famhri franka-sim: franka-sim stopped by itself:\n{server.log_tail()}", file=sys.stderr)
                return 1
        return 0
    except (FrankaSimUnavailable, FrankaSimPortBusy) as exc:
        print(f"famhri franka-sim: {exc}", file=sys.stderr)
        return 2
    except FrankaSimError as exc:
        print(f"famhri franka-sim: {exc}", file=sys.stderr)
        return 1
    finally:
        server.stop()
        for sig, handler in previous.items():
            signal.signal(sig, handler)
