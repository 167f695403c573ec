"""``famhri serve --robot franka:127.0.0.1 --arm fr3 --scene SCENE.json`` against franka-sim (both enforcement
flags), driven through its HTTP API.

Covered: the loop opens the FR3 in its loop thread (libfranka's SCHED_FIFO) and ticks on the robot's states
between plans; ``GET /status`` and ``GET /scene`` (the scene file, the TCP measured); interactions are refused
(409, no robot camera); a plan is verified with the FR3's reachability and runs (no effects judged); a robot
abort (a 0.1 s stall of the loop process mid-motion: libfranka's communication reflex, FLT526) leaves the
daemon ``stopped`` until ``POST /reset`` recovers the robot, after which a motion runs again; an e-stop
during a motion is honoured; ``POST /scene/reset`` reloads the file; SIGTERM stops the loop (no process with
libfranka's real-time thread left). These tests assert the daemon's behaviour, not that whole plans complete:
on a slow machine a run may end in a reflex by itself (FLT526), which the daemon must then handle the same way.
"""

from __future__ import annotations

import json
import os
import shutil
import signal
import time
from collections.abc import Iterator
from pathlib import Path
from typing import Any

import pytest

from famhri_rt.robots.franka_cell import NO_INTERACTIONS
from famhri_rt.robots.franka_sim_errors import FrankaSimPortBusy
from famhri_rt.robots.franka_sim_process import FrankaSimServer, availability, cpus_off_loop

from .conftest import Daemon

pytest.importorskip("pylibfranka")
ROOT = Path(__file__).resolve().parents[2]
#: Seconds to wait for another franka-sim (the port is fixed) to finish before skipping.
PORT_WAIT_S = 600.0
#: A short hover (ready pose to above cup_2: about 2 s of motion).
HOVER = {"steps": [{"action": "move_to", "target": "cup_2"}]}
BACK = {"steps": [{"action": "move_to", "target": "cup_1"}]}


def _franka_sim() -> FrankaSimServer:
    """A started franka-sim; waits while another holds the port (never touches it), then fails."""
    found = availability()
    if not found.ok:
        if os.environ.get("CI") == "true":
            pytest.fail(f"franka-sim is missing under CI: {found.reason}; {found.install_line}")
        pytest.skip(f"franka-sim is not installed ({found.reason}): {found.install_line}")
    server = FrankaSimServer(gripper_object_width=0.05, cpus=cpus_off_loop())
    try:
        server.start(wait_for_ports_s=PORT_WAIT_S)
    except FrankaSimPortBusy as exc:
        pytest.fail(f"franka-sim's port stayed busy for {PORT_WAIT_S:g} s: {exc}")
    return server


@pytest.fixture(scope="module")
def franka(tmp_path_factory: pytest.TempPathFactory) -> Iterator[tuple[Daemon, Path, FrankaSimServer]]:
    folder = tmp_path_factory.mktemp("franka-daemon")
    scene = folder / "scene.json"
    shutil.copy(ROOT / "examples" / "scene.json", scene)
    server = _franka_sim()
    daemon = None
    try:
        daemon = Daemon(folder / "episodes", "--robot", "franka:127.0.0.1", "--arm", "fr3", "--scene", str(scene))
        yield daemon, scene, server
    finally:
        if daemon is not None:
            try:
                daemon.stop(timeout=60.0)
            except Exception:  # it did not stop: it is ours, so it is killed (its loop dies with it)
                daemon.proc.kill()
                daemon.proc.wait(10.0)
        server.stop()


def _children(pid: int) -> list[int]:
    out: list[int] = []
    for tid in os.listdir(f"/proc/{pid}/task"):
        out += [int(c) for c in Path(f"/proc/{pid}/task/{tid}/children").read_text().split()]
    assert out, "the loop process started no gripper process"
    return out


def _loop_gone(pid: int, timeout: float = 10.0) -> bool:
    end = time.monotonic() + timeout
    while time.monotonic() < end:
        try:
            os.kill(pid, 0)
        except ProcessLookupError:
            return True
        time.sleep(0.1)
    return False


def _done(d: Daemon, run: str) -> dict[str, Any]:
    return d.wait(f"/runs/{run}", lambda r: r["done"], timeout=120.0, every=0.05)


def _settle(d: Daemon, run: dict[str, Any]) -> None:
    """After a run: ``stopped`` when the robot aborted it (then reset), else ``idle`` whatever ended it (another
    fault, e.g. a tracking error of the controller, is the executor's business, not a robot abort)."""
    aborted = any(f["code"] == "FLT526" for f in run["faults"])
    status = d.ok("GET", "/status")
    assert status["state"] == ("stopped" if aborted else "idle"), (status, run)
    if aborted:
        _reset_to_idle(d)


def _reset_to_idle(d: Daemon) -> None:
    assert d.ok("POST", "/reset") == {"estopped": False}
    status = d.ok("GET", "/status")
    assert status["state"] == "idle" and status["robot_abort"] is None, status


def test_the_loop_opens_the_fr3_in_its_loop_thread_and_reads_it_between_plans(franka: tuple[Daemon, Path, FrankaSimServer]) -> None:
    d, scene_file, _ = franka
    first = d.ok("GET", "/status")
    assert first["robot"] == "franka:127.0.0.1" and first["scene_file"] == str(scene_file)
    assert first["state"] == "idle" and first["loop_alive"] and first["robot_abort"] is None
    assert first["scheduling"]["robot_thread"]["policy"] == "SCHED_FIFO"  # libfranka raised the loop thread
    time.sleep(0.5)
    later = d.ok("GET", "/status")
    assert later["tick"] - first["tick"] > 100  # idle ticks: read_once on the robot's states
    loop_cpu = first["scheduling"]["cpu"]
    for pid in _children(first["loop_pid"]):  # the gripper process: out of the loop's real-time class and CPU
        for tid in os.listdir(f"/proc/{pid}/task"):
            assert os.sched_getscheduler(int(tid)) == os.SCHED_OTHER
            assert loop_cpu is None or loop_cpu not in os.sched_getaffinity(int(tid))
    scene = d.ok("GET", "/scene")
    assert [o["id"] for o in scene["objects"]] == [o["id"] for o in json.loads(scene_file.read_text())["objects"]]
    assert abs(scene["tcp"][0] - 0.307) < 0.01 and abs(scene["tcp"][2] - 0.487) < 0.01  # the ready move was made


def test_interactions_are_refused_without_a_robot_camera(franka: tuple[Daemon, Path, FrankaSimServer]) -> None:
    d, _, _ = franka
    code, out = d.request("POST", "/interactions", {"say": "put this on that plate", "look": ["cup_1", "plate_1"]})
    assert code == 409 and out["detail"] == NO_INTERACTIONS


def test_a_plan_is_verified_with_the_fr3_and_runs_without_judged_effects(franka: tuple[Daemon, Path, FrankaSimServer]) -> None:
    d, _, _ = franka
    bad = d.ok("POST", "/plans", {"steps": [{"action": "pick", "target": "cup_9"}]})
    assert bad["verified"] is False and "FAM101" in [x["code"] for x in bad["diagnostics"]]
    out = d.ok("POST", "/plans", HOVER)
    assert out["verified"] is True, out
    run = _done(d, out["run"])
    assert run["effects"] == []
    assert run["metrics"]["cycles"] > 0 and "success_rate_min" in run["metrics"]  # libfranka's figures of the run
    assert run["state"] == "completed" or run["faults"], run
    _settle(d, run)  # a reflex on a slow machine: the daemon treats it as any robot abort


def test_a_robot_abort_stops_the_daemon_until_a_reset_recovers_the_robot(franka: tuple[Daemon, Path, FrankaSimServer]) -> None:
    d, _, server = franka
    out = d.ok("POST", "/plans", BACK)
    assert out["verified"] is True, out
    d.wait("/status", lambda s: s["state"] == "executing", timeout=60.0, every=0.02)
    loop_pid = d.ok("GET", "/status")["loop_pid"]
    time.sleep(0.15)  # the motion is open; the first step compiles in the job process while the arm holds
    os.kill(loop_pid, signal.SIGSTOP)  # the loop stalls: libfranka's 20 lost commands in a row
    time.sleep(0.1)
    os.kill(loop_pid, signal.SIGCONT)
    run = _done(d, out["run"])
    assert run["state"] == "stopped" and run["faults"][0]["code"] == "FLT526", run
    status = d.ok("GET", "/status")
    assert status["state"] == "stopped" and status["loop_alive"], status
    assert "communication_constraints_violation" in status["robot_abort"], status["robot_abort"]
    assert status["last_fault"]["code"] == "FLT526"
    code, refused = d.request("POST", "/plans", HOVER)
    assert code == 409 and "POST /reset" in refused["detail"]
    _reset_to_idle(d)  # automatic_error_recovery in the loop
    motions = server.lost_commands().motions
    again = d.ok("POST", "/plans", HOVER)
    assert again["verified"] is True
    ran = _done(d, again["run"])
    assert server.lost_commands().motions == motions + 1  # the robot took a motion again
    _settle(d, ran)


def test_an_estop_during_a_motion_is_honoured_and_refuses_work_until_a_reset(franka: tuple[Daemon, Path, FrankaSimServer]) -> None:
    d, _, _ = franka
    out = d.ok("POST", "/plans", BACK)
    assert out["verified"] is True, out
    d.wait("/status", lambda s: s["state"] == "executing", timeout=60.0, every=0.02)
    time.sleep(0.15)
    e = d.ok("POST", "/estop")
    assert e["estopped"] is True
    run = _done(d, out["run"])
    assert run["state"] == "stopped" and run["faults"][0]["code"] in ("FLT521", "FLT526"), run
    status = d.wait("/status", lambda s: s["estops"] and s["estops"][-1]["received_tick"] == e["received_tick"])
    assert status["estops"][-1]["ticks"] <= 2, status["estops"][-1]
    assert status["state"] == "stopped"
    code, _ = d.request("POST", "/plans", HOVER)
    assert code == 409
    _reset_to_idle(d)


def test_a_scene_reset_reloads_the_scene_file(franka: tuple[Daemon, Path, FrankaSimServer]) -> None:
    d, scene_file, _ = franka
    scene = json.loads(scene_file.read_text())
    scene["objects"][0]["position"][1] -= 0.05
    scene_file.write_text(json.dumps(scene))
    code, out = d.request("POST", "/scene/reset", {"scenario": "S1"})
    assert code == 422 and "the scene is the file" in json.dumps(out)
    assert d.ok("POST", "/scene/reset")["scene_file"] == str(scene_file)
    served = d.wait("/scene", lambda s: s["objects"][0]["position"][1] == scene["objects"][0]["position"][1],
                    timeout=5.0)
    assert served["objects"][0]["id"] == scene["objects"][0]["id"]


def test_sigterm_stops_the_loop_and_its_real_time_thread(franka: tuple[Daemon, Path, FrankaSimServer]) -> None:
    d, _, _ = franka
    loop_pid = d.ok("GET", "/status")["loop_pid"]
    assert d.stop() == 0
    assert _loop_gone(loop_pid)
