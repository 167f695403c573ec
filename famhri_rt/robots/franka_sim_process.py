"""franka-sim, the test robot, as a child process: find it, start it, wait, stop it.

franka-sim (``franka-sim==1.1.7``) is a MuJoCo FR3 that speaks libfranka's
network protocol (version 10) on TCP/UDP port 1337, with a Franka Hand on
1338. It lives in its own venv (it pins numpy 1.26.4 and mujoco < 3.3), named
by :data:`DEFAULT_VENV` (``$FAMHRI_FRANKA_SIM_VENV`` overrides it).

:class:`FrankaSimServer` always runs it with ``--enforce-comm-constraints
--enforce-motion-limits`` (so it aborts as a real FR3 does), headless, on the
local FR3 model of :mod:`famhri_rt.robots.franka_sim_model` (``$FR3_MJCF``),
through :mod:`famhri_rt.robots.franka_sim_launch` (a lost-command counter and
a clean SIGTERM). It is ready when its log says the arm server waits for a
client and both ports listen; clients talk to it only on 127.0.0.1. Times are
in seconds. Only the process it started is ever signalled.
"""

from __future__ import annotations

import json
import os
import signal
import subprocess
import tempfile
import time
from dataclasses import dataclass
from pathlib import Path
from types import TracebackType

from famhri_rt.robots import franka_sim_model
from famhri_rt.robots.franka_sim_errors import (
    FrankaSimError,
    FrankaSimPortBusy,
    FrankaSimStartTimeout,
    FrankaSimUnavailable,
)
from famhri_rt.robots.franka_sim_ports import ARM_PORT, GRIPPER_PORT, HOST, is_listening, port_holder, port_is_free

#: The franka-sim release the project tests against.
FRANKA_SIM_VERSION = "1.1.7"
#: Where scripts/install.sh makes franka-sim's venv.
DEFAULT_VENV = Path("/opt/famhri-franka-sim")
#: Environment variable that points at another venv.
VENV_ENV_VAR = "FAMHRI_FRANKA_SIM_VENV"
#: How to get the venv.
INSTALL_LINE = (f"bash scripts/install.sh   (or: python3 -m venv {DEFAULT_VENV} && "
                f"{DEFAULT_VENV}/bin/pip install franka-sim=={FRANKA_SIM_VERSION})")
#: The two flags that make franka-sim abort as a real FR3 does.
ENFORCEMENT_FLAGS = ("--enforce-comm-constraints", "--enforce-motion-limits")
#: The server's scheduling (see franka_sim_launch): the robot's cycle goes before the host's other work.
#: Under ordinary scheduling, sharing its CPU, it published 670-950 states/s and its servo lagged ``q_d``
#: by up to 11.5 mrad on joint 6 (put_on_plate, FLT522); under SCHED_FIFO 40, 990/s and at most 2.6 mrad.
SERVER_RT_PRIORITY = 40
#: Its niceness where the real-time class is refused.
SERVER_NICE = -10
#: Log lines that mean the arm server (and the gripper server) accept clients.
READY_LINE = "Server ready for new client connection"
GRIPPER_READY_LINE = "Gripper server listening"
_LAUNCHER = Path(__file__).with_name("franka_sim_launch.py")


def venv_dir() -> Path:
    """franka-sim's venv: ``$FAMHRI_FRANKA_SIM_VENV`` or :data:`DEFAULT_VENV`."""
    return Path(os.environ.get(VENV_ENV_VAR) or DEFAULT_VENV)


def venv_python() -> Path:
    """The venv's interpreter (it may not exist; see :func:`availability`)."""
    return venv_dir() / "bin" / "python"


@dataclass(frozen=True)
class Availability:
    """Whether franka-sim can run here; ``reason`` and ``install_line`` say why not."""

    ok: bool
    python: Path
    reason: str
    install_line: str = INSTALL_LINE


def _site_packages() -> Path | None:
    found = sorted((venv_dir() / "lib").glob("python3*/site-packages/franka_sim"))
    return found[-1].parent if found else None


def availability() -> Availability:
    """Check the venv, its franka-sim release and its FR3 URDF (never runs it)."""
    python = venv_python()
    if not python.exists():
        return Availability(False, python, f"franka-sim's venv is missing: no {python}")
    site = _site_packages()
    if site is None:
        return Availability(False, python, f"franka-sim is not installed in {venv_dir()}")
    if not (site / f"franka_sim-{FRANKA_SIM_VERSION}.dist-info").is_dir():
        return Availability(False, python, f"{venv_dir()} does not hold franka-sim=={FRANKA_SIM_VERSION}")
    return Availability(True, python, "")


def franka_sim_urdf() -> Path:
    """franka-sim's own FR3 URDF (``franka_sim/models/fr3.urdf``) in the venv."""
    site = _site_packages()
    if site is None:
        raise FrankaSimUnavailable(f"{availability().reason}; install it with: {INSTALL_LINE}")
    return site / "franka_sim" / "models" / "fr3.urdf"


def cpus_off_loop() -> tuple[int, ...]:
    """The CPUs this process may use except the last (the control loop's); () on one CPU."""
    cpus = sorted(os.sched_getaffinity(0))
    return tuple(cpus[:-1]) if len(cpus) > 1 else ()


@dataclass(frozen=True)
class LostCommands:
    """franka-sim's own count since it started (cycles of 1 ms).

    ``counted_cycles``: cycles of a running, answered motion; ``lost_cycles``:
    those whose command came too late; ``violations``: aborts with
    ``communication_constraints_violation`` (20 lost in a row).
    """

    counted_cycles: int
    lost_cycles: int
    max_consecutive_lost: int
    violations: int
    motions: int
    written_at: float


class FrankaSimServer:
    """A franka-sim child process (context manager); see the module docstring.

    ``gripper_object_width``: the simulated object's width across the fingers
    (m, 0..0.08), or None for an empty hand. ``cpus``: CPUs to pin it to
    (() or None: no pinning; :func:`cpus_off_loop` keeps it off the loop's).
    """

    def __init__(self, *, gripper_object_width: float | None = None, cpus: tuple[int, ...] | None = None,
                 start_timeout_s: float = 30.0, stop_timeout_s: float = 10.0, log_dir: Path | None = None) -> None:
        self.gripper_object_width = gripper_object_width
        self.cpus = tuple(cpus or ())
        self.start_timeout_s = start_timeout_s
        self.stop_timeout_s = stop_timeout_s
        self._log_dir = log_dir
        self._proc: subprocess.Popen[bytes] | None = None
        self.log_path: Path | None = None
        self.status_path: Path | None = None
        self.model_path: Path | None = None

    # -- lifecycle -----------------------------------------------------------

    def command(self) -> list[str]:
        """The child's argv (the launcher, then franka-sim's own flags)."""
        assert self.status_path is not None
        argv = [str(venv_python()), str(_LAUNCHER), "--status", str(self.status_path),
                f"--rt-priority={SERVER_RT_PRIORITY}", f"--nice={SERVER_NICE}", "--", *ENFORCEMENT_FLAGS]
        if self.gripper_object_width is not None:
            argv += ["--gripper-object-width", f"{self.gripper_object_width:g}"]
        return argv

    def start(self, wait_for_ports_s: float = 0.0) -> None:
        """Start franka-sim and return once it accepts connections on 127.0.0.1:1337 and 1338.

        ``wait_for_ports_s``: how long to wait while another process holds a
        port (it is never touched). Raises FrankaSimUnavailable (no venv),
        FrankaSimPortBusy (a port is still taken), FrankaSimStartTimeout, or
        FrankaSimError (it exited early).
        """
        if self.running:
            return
        found = availability()
        if not found.ok:
            raise FrankaSimUnavailable(f"{found.reason}; install it with: {found.install_line}")
        end = time.monotonic() + wait_for_ports_s
        while not all(port_is_free(p) for p in (ARM_PORT, GRIPPER_PORT)) and time.monotonic() < end:
            time.sleep(2.0)
        for port in (ARM_PORT, GRIPPER_PORT):
            if not port_is_free(port):
                raise FrankaSimPortBusy(
                    f"port {port} is already taken: another franka-sim or robot process holds it "
                    f"({port_holder(port)}); stop it first (libfranka can only use {ARM_PORT}/{GRIPPER_PORT})")
        try:
            self.model_path = franka_sim_model.build_model(franka_sim_urdf())
        except franka_sim_model.ModelBuildError as exc:
            raise FrankaSimError(f"cannot build the local FR3 model: {exc}") from exc
        folder = Path(tempfile.mkdtemp(prefix="franka-sim-", dir=self._log_dir))
        self.log_path, self.status_path = folder / "franka-sim.log", folder / "status.json"
        env = {**os.environ, "FR3_MJCF": str(self.model_path), "PYTHONUNBUFFERED": "1"}
        with open(self.log_path, "wb") as log:
            self._proc = subprocess.Popen(self.command(), stdin=subprocess.DEVNULL, stdout=log,
                                          stderr=subprocess.STDOUT, env=env, start_new_session=True)
        if self.cpus:
            self._pin(self.cpus)
        self._wait_ready()

    def _pin(self, cpus: tuple[int, ...]) -> None:
        assert self._proc is not None
        try:
            for task in Path(f"/proc/{self._proc.pid}/task").iterdir():
                os.sched_setaffinity(int(task.name), cpus)
        except OSError as exc:
            self.stop()
            raise FrankaSimError(f"cannot pin franka-sim to CPUs {cpus}: {exc}") from exc

    def _wait_ready(self) -> None:
        assert self._proc is not None
        deadline = time.monotonic() + self.start_timeout_s
        while time.monotonic() < deadline:
            code = self._proc.poll()
            if code is not None:
                self._proc = None
                tail = self.log_tail()
                if "already in use" in tail:
                    raise FrankaSimPortBusy(f"port {ARM_PORT} or {GRIPPER_PORT} was taken while franka-sim "
                                            f"started (another franka-sim or robot process):\n{tail}")
                raise FrankaSimError(f"franka-sim exited with code {code} before accepting connections:\n{tail}")
            text = self.log_path.read_text(errors="replace") if self.log_path else ""
            if (READY_LINE in text and GRIPPER_READY_LINE in text
                    and is_listening(ARM_PORT) and is_listening(GRIPPER_PORT)):
                return
            time.sleep(0.05)
        tail = self.log_tail()
        self.stop()
        raise FrankaSimStartTimeout(f"franka-sim did not accept connections on {HOST}:{ARM_PORT} within "
                                    f"{self.start_timeout_s:g} s; log {self.log_path}:\n{tail}")

    def stop(self) -> int | None:
        """SIGTERM, then SIGKILL after ``stop_timeout_s``; returns the exit code (None if not running)."""
        proc, self._proc = self._proc, None
        if proc is None:
            return None
        if proc.poll() is None:
            proc.send_signal(signal.SIGTERM)
            try:
                proc.wait(self.stop_timeout_s)
            except subprocess.TimeoutExpired:
                proc.kill()
                proc.wait(5.0)
        return proc.returncode

    def restart(self) -> None:
        """Stop and start again. Every libfranka client must reconnect (a new ``Robot``)."""
        self.stop()
        self.start()

    @property
    def running(self) -> bool:
        """Whether the child process is alive."""
        return self._proc is not None and self._proc.poll() is None

    @property
    def pid(self) -> int | None:
        """The child's pid while it runs."""
        return self._proc.pid if self.running and self._proc else None

    def __enter__(self) -> FrankaSimServer:
        self.start()
        return self

    def __exit__(self, exc_type: type[BaseException] | None, exc: BaseException | None,
                 tb: TracebackType | None) -> None:
        self.stop()

    # -- what it reports -----------------------------------------------------

    def log_tail(self, lines: int = 30) -> str:
        """The last ``lines`` lines of franka-sim's log ("" before it started)."""
        if self.log_path is None or not self.log_path.exists():
            return ""
        return "\n".join(self.log_path.read_text(errors="replace").splitlines()[-lines:])

    def lost_commands(self, fresh_within_s: float = 1.0) -> LostCommands:
        """franka-sim's own lost-command totals, written at most 0.2 s ago.

        Waits up to ``fresh_within_s`` for a status written after this call
        (so cycles up to now are in it). Raises FrankaSimError when none is.
        """
        called = time.time()
        deadline = time.monotonic() + fresh_within_s
        last = None
        while True:
            try:
                last = json.loads(self.status_path.read_text()) if self.status_path else None
            except (OSError, ValueError):
                last = None
            if last is not None and (last["written_at"] >= called or not self.running):
                break
            if time.monotonic() > deadline:
                break
            time.sleep(0.05)
        if last is None:
            raise FrankaSimError(f"franka-sim wrote no status file ({self.status_path})")
        return LostCommands(last["counted_cycles"], last["lost_cycles"], last["max_consecutive_lost"],
                            last["violations"], last["motions"], last["written_at"])
