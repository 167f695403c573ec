"""``famhri serve``: the robot daemon on the simulated Panda or a Franka Research 3 (see ``docs/daemon.md``).

One service: the control loop in its own process at 1 kHz for the daemon's
whole life, the orchestrator running one interaction or plan at a time, and
the HTTP API (FastAPI on uvicorn) with its event stream. It binds to
127.0.0.1 unless ``--host`` says otherwise, which needs ``--token-file``.
SIGTERM and SIGINT stop the arm safely, end the interaction, and exit 0.

This is the composition root that picks the robot: ``--robot sim`` (default)
hands the daemon :class:`~famhri_rt.sim.daemon_cell.SimCell` (``--scenario``,
``--seed``), ``--robot franka:HOST --arm fr3 --scene SCENE.json`` hands it
:class:`~famhri_rt.robots.franka_cell.FrankaCell`; ``--robot``/``--arm`` are
read as ``famhri run-plan`` reads them
(:func:`famhri_rt.commands.run_plan.robot_option`).

Exit status 2 for bad arguments (a public address without a token, an
unreadable token file, an episodes folder that cannot be made, a robot/arm
pair libfranka cannot drive, a Franka without a readable ``--scene``, a
scenario or seed given to the Franka) or when the loop cannot start.
"""

from __future__ import annotations

import argparse
import ipaddress
import os
import signal
import socket
import sys
import threading
from pathlib import Path
from typing import Any

from famhri_rt.agents import BACKENDS

#: Where episodes go by default (relative to the working directory).
DEFAULT_EPISODES = "episodes"


def register(subparsers: Any) -> None:
    """Add the ``serve`` subcommand."""
    p = subparsers.add_parser("serve", help="the robot daemon: control loop, interactions, HTTP API",
                              description=__doc__.split("\n\n")[0])
    p.add_argument("--scenario", default=None, choices=("S1", "S2", "S3", "S4"),
                   help="scene layout of the simulation (default S3)")
    p.add_argument("--seed", type=int, default=None, help="scene seed of the simulation (default 1)")
    p.add_argument("--robot", default="sim", help="sim (default: the MuJoCo Panda) or franka:HOST (an FR3 through libfranka)")
    p.add_argument("--arm", choices=("panda", "fr3"), default=None, help="arm model (default: panda on sim, fr3 on franka)")
    p.add_argument("--scene", type=Path, help="scene model JSON (needed with --robot franka: a real robot has no ground truth)")
    p.add_argument("--realtime-config", choices=("ignore", "enforce"), default="ignore",
                   help="libfranka's RealtimeConfig: enforce refuses a kernel without PREEMPT_RT (default ignore)")
    p.add_argument("--host", default="127.0.0.1", help="address to bind (default 127.0.0.1)")
    p.add_argument("--port", type=int, default=8765, help="port (default 8765)")
    p.add_argument("--token-file", metavar="FILE", help="bearer token for every route but GET /status")
    p.add_argument("--episodes", metavar="DIR", default=DEFAULT_EPISODES,
                   help=f"where episodes are stored (default ./{DEFAULT_EPISODES})")
    p.add_argument("--backend", choices=BACKENDS, default="embedded", help="language backend (default embedded)")
    p.add_argument("--no-pin", action="store_true", help="do not pin the control loop to its own CPU")
    p.add_argument("--hard-bound-ms", type=float, default=5.0, metavar="MS",
                   help="FLT510: one tick's compute over this stops the arm (default 5, the Panda's)")
    p.add_argument("--log-level", default="warning", choices=("debug", "info", "warning", "error"),
                   help="server log level (default warning)")
    p.set_defaults(func=run)


def _loopback(host: str) -> bool:
    if host == "localhost":
        return True
    try:
        return ipaddress.ip_address(host).is_loopback
    except ValueError:
        return False


def _check_port(host: str, port: int) -> None:
    """``ValueError`` when ``host:port`` cannot be bound (another daemon there), before the loop starts."""
    try:
        with socket.socket(socket.AF_INET6 if ":" in host else socket.AF_INET) as s:
            s.setsockopt(socket.SOL_SOCKET, socket.SO_REUSEADDR, 1)
            s.bind((host, port))
    except OSError as exc:
        raise ValueError(f"cannot listen on {host}:{port}: {exc.strerror or exc} (is another daemon running?)") from None


def read_token(path: str) -> str:
    """The token in ``path`` (surrounding whitespace dropped); ``ValueError`` when unreadable or empty."""
    try:
        token = Path(path).read_text(encoding="utf-8").strip()
    except OSError as exc:
        raise ValueError(f"--token-file {path}: {exc.strerror or exc}") from None
    if not token:
        raise ValueError(f"--token-file {path}: the file is empty")
    return token


def robot_cell(args: argparse.Namespace) -> Any:
    """The robot cell ``--robot``, ``--arm``, ``--scene``, ``--scenario`` and ``--seed`` name; ``ValueError``
    with the usage error otherwise (exit 2)."""
    from famhri_rt.commands.run_plan import robot_option

    choice = robot_option(args.robot, args.arm)
    if isinstance(choice, str):
        raise ValueError(choice)
    host, arm = choice
    if host is None:
        if args.scene is not None:
            raise ValueError("--scene is the Franka's scene file; the simulation's scene is --scenario and --seed")
        from famhri_rt.sim.daemon_cell import SimCell

        return SimCell(args.scenario or "S3", 1 if args.seed is None else args.seed)
    if args.scenario is not None or args.seed is not None:
        raise ValueError("--scenario and --seed lay out the simulation; with --robot franka the scene is --scene's")
    if args.scene is None:
        raise ValueError("--robot franka needs --scene SCENE.json (a real robot has no ground-truth scene)")
    from famhri_rt.dsl.scene_io import load_scene
    from famhri_rt.robots.franka_cell import FrankaCell

    load_scene(args.scene)  # SceneError (a ValueError) names the file and the field, before anything starts
    return FrankaCell(host, str(args.scene), realtime=args.realtime_config, arm=arm.name)


def _describe(cell: Any) -> str:
    scenario = getattr(cell, "scenario", None)
    if scenario is not None:
        return f"scenario {scenario} seed {cell.seed}"
    return f"robot franka:{cell.host} ({cell.arm}) scene {cell.scene}"


def run(args: argparse.Namespace) -> int:
    """Start the daemon and serve until SIGTERM/SIGINT; returns the exit status."""
    os.environ.setdefault("LP_NUM_THREADS", "1")  # the CPU renderer leaves a core free (before any GL context)
    os.environ.setdefault("MUJOCO_GL", "egl")  # offscreen, before mujoco is imported
    try:
        if not _loopback(args.host) and not args.token_file:
            raise ValueError(f"--host {args.host} is not a loopback address: give --token-file")
        if not args.hard_bound_ms > 0:
            raise ValueError(f"--hard-bound-ms must be > 0, got {args.hard_bound_ms}")
        token = read_token(args.token_file) if args.token_file else None
        cell = robot_cell(args)
        _check_port(args.host, args.port)
        episodes = Path(args.episodes)
        episodes.mkdir(parents=True, exist_ok=True)
    except (ValueError, OSError) as exc:
        sys.stderr.write(f"famhri serve: {exc}\n")
        return 2
    import uvicorn

    from famhri_rt.daemon.api import create_app
    from famhri_rt.daemon.arm import Arm, ArmError
    from famhri_rt.daemon.events import EventBus
    from famhri_rt.daemon.orchestrator import Orchestrator
    from famhri_rt.interaction.episode import clean_partials, list_episodes
    from famhri_rt.trial import Agents

    removed = clean_partials(episodes)
    for p in removed:
        sys.stderr.write(f"famhri serve: removed the unfinished episode {p.name} (the daemon stopped while writing it)\n")
    asked: list[int] = []
    for sig in (signal.SIGTERM, signal.SIGINT):  # uvicorn re-raises the signal it shut down on: end here, cleanly
        signal.signal(sig, lambda signum, frame: asked.append(signum))
    bus = EventBus()
    agents: list[Any] = [] if cell.interactive else [None]  # the agents serve interactions only
    loading = threading.Thread(target=lambda: agents.append(Agents(args.backend)) if not agents else None,
                               name="agents-load")
    loading.start()  # the language model loads while the loop process starts
    try:
        arm = Arm(cell, on_event=bus.publish, pin=not args.no_pin, hard_bound=args.hard_bound_ms / 1e3)
    except (ArmError, ValueError) as exc:
        loading.join()  # an interpreter shutting down under a loading thread fails in its imports
        sys.stderr.write(f"famhri serve: {exc}\n")
        return 2
    loading.join()
    if not agents:
        arm.close()
        sys.stderr.write(f"famhri serve: the {args.backend} language backend did not load (see above)\n")
        return 2
    orch = Orchestrator(arm, agents[0], episodes, bus)
    sched = arm.info.get("scheduling", {})
    sys.stderr.write(f"famhri serve: http://{args.host}:{args.port} {_describe(cell)}; "
                     f"{len(list_episodes(episodes))} episode(s) in {episodes}; loop: {sched.get('policy')} "
                     f"on CPU {sched.get('cpu')}{'; token required' if token else ''}\n")
    server = uvicorn.Server(uvicorn.Config(create_app(orch, token), host=args.host, port=args.port,
                                           log_level=args.log_level, lifespan="off"))
    try:
        if not asked:  # a signal during the start skips serving
            server.run()
    finally:
        ended = orch.shutdown()
    sys.stderr.write(f"famhri serve: stopped{'; ' + ended if ended else ''}\n")
    return 0
