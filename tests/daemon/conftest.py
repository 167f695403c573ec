"""The daemon under test: ``famhri serve`` as a subprocess on a port the test picks.

:class:`Daemon` starts it, waits for ``GET /status``, sends requests with the
standard library (raw status codes, no client logic in between) and stops it
with a signal. The module-scoped ``daemon`` fixture is shared by the tests that
leave it idle and un-stopped at their end.
"""

from __future__ import annotations

import json
import os
import signal
import socket
import subprocess
import sys
import time
import urllib.error
import urllib.request
from collections.abc import Iterator
from pathlib import Path
from typing import Any

import pytest

START_TIMEOUT_S = 240.0
#: FLT510's bound for the daemons under test. The deadline rule is tested deterministically elsewhere
#: (scripted compute times, tests/executor and the fault campaign); here the API is under test, on shared
#: machines whose host stalls are charged to the loop thread's CPU time (several ms, now and then).
HARD_BOUND_MS = "50"


def free_port() -> int:
    with socket.socket() as s:
        s.bind(("127.0.0.1", 0))
        return int(s.getsockname()[1])


class Daemon:
    """One ``famhri serve`` process."""

    def __init__(self, episodes: Path, *extra: str) -> None:
        self.port = free_port()
        self.url = f"http://127.0.0.1:{self.port}"
        self.episodes = episodes
        self.log = episodes.parent / f"serve-{self.port}.log"
        env = {**os.environ, "MUJOCO_GL": os.environ.get("MUJOCO_GL", "egl")}
        self.proc = subprocess.Popen([sys.executable, "-m", "famhri_rt.cli", "serve", "--port", str(self.port),
                                      "--episodes", str(episodes), "--hard-bound-ms", HARD_BOUND_MS, *extra],
                                     stdout=self.log.open("w"), stderr=subprocess.STDOUT, env=env)
        end = time.monotonic() + START_TIMEOUT_S
        while time.monotonic() < end:
            if self.proc.poll() is not None:
                raise RuntimeError(f"famhri serve exited {self.proc.returncode}: {self.log.read_text()[-2000:]}")
            try:
                self.request("GET", "/status")
                return
            except OSError:
                time.sleep(0.5)
        self.proc.kill()
        raise RuntimeError(f"famhri serve did not answer within {START_TIMEOUT_S} s")

    def request(self, method: str, path: str, body: Any = None, raw: bytes | None = None,
                headers: dict[str, str] | None = None, timeout: float = 60.0) -> tuple[int, Any]:
        data = raw if raw is not None else (json.dumps(body).encode() if body is not None else None)
        req = urllib.request.Request(self.url + path, data=data, method=method,
                                     headers={"Content-Type": "application/json", **(headers or {})})
        try:
            with urllib.request.urlopen(req, timeout=timeout) as r:
                return r.status, json.loads(r.read() or b"null")
        except urllib.error.HTTPError as e:
            text = e.read()
            try:
                return e.code, json.loads(text)
            except ValueError:
                return e.code, text.decode(errors="replace")

    def ok(self, method: str, path: str, body: Any = None, status: int = 200) -> Any:
        code, out = self.request(method, path, body)
        assert code == status, (method, path, code, out)
        return out

    def wait(self, path: str, until: Any, timeout: float = 300.0, every: float = 0.2) -> Any:
        """Poll ``GET path`` until ``until(json)``; returns that JSON."""
        end = time.monotonic() + timeout
        last = None
        while time.monotonic() < end:
            code, last = self.request("GET", path)
            if code == 200 and until(last):
                return last
            time.sleep(every)
        raise AssertionError(f"GET {path} never satisfied the condition; last: {str(last)[:1500]}")

    def stop(self, sig: int = signal.SIGTERM, timeout: float = 60.0) -> int:
        if self.proc.poll() is None:
            self.proc.send_signal(sig)
        return self.proc.wait(timeout)


@pytest.fixture(scope="module")
def daemon(tmp_path_factory: pytest.TempPathFactory) -> Iterator[Daemon]:
    d = Daemon(tmp_path_factory.mktemp("daemon") / "episodes")
    yield d
    d.stop()
