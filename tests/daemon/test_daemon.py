"""``famhri serve`` driven through its HTTP API, as a subprocess on a port the test picks.

Covered: an interaction with a confirmation answered through the API (and its
episode, replayed), an e-stop in the middle of a motion, a cancel, 401 with a
token, 413/422/404, 409 for a second interaction, kill -9 in the middle of an
interaction and a restart, SIGTERM during a motion (exit 0).
"""

from __future__ import annotations

import json
import os
import signal
import subprocess
import sys
import time
from pathlib import Path

import pytest

from famhri_rt.interaction.episode import EpisodeWriter, list_episodes

from .conftest import Daemon

#: Three hovers in S3 seed 1: about 5 s of motion.
MOVES = {"steps": [{"action": "move_to", "target": "plate_1"}, {"action": "move_to", "target": "cup_2"},
                   {"action": "move_to", "target": "plate_1"}]}
SAY = {"say": "put this on that plate", "look": ["fruit_1", "plate_2"]}


def _executing(d: Daemon, timeout: float = 120.0) -> dict:
    return d.wait("/status", lambda s: s["state"] == "executing", timeout=timeout, every=0.02)


def test_an_interaction_through_the_api_asks_and_acts_on_the_answer_and_its_episode_replays(daemon: Daemon) -> None:
    started = daemon.ok("POST", "/interactions", {**SAY, "answers": "api"}, status=202)
    iid = started["id"]
    asked = daemon.wait(f"/interactions/{iid}", lambda j: j["question"] is not None or j["done"])
    assert not asked["done"], asked
    assert asked["question"]["object"] == "fruit_1" and "this" in asked["question"]["text"].lower()
    assert daemon.ok("GET", "/status")["state"] == "confirming"
    assert daemon.ok("POST", f"/interactions/{iid}/confirm", {"answer": "yes"}) == {"ok": True}
    asked2 = daemon.wait(f"/interactions/{iid}", lambda j: j["question"] is not None or j["done"])
    if asked2["question"] is not None:  # the plate is asked about too
        assert asked2["question"]["object"] == "plate_2"
        daemon.ok("POST", f"/interactions/{iid}/confirm", {"answer": "yes"})
    done = daemon.wait(f"/interactions/{iid}", lambda j: j["done"])
    assert done["state"] == "done" and done["success"], done
    assert done["referred"][:2] == ["fruit_1", "plate_2"]
    assert [c["answer"] for c in done["confirmations"]][:1] == [True]
    assert any(e["held"] for e in done["effects"])
    episodes = daemon.ok("GET", "/episodes")["episodes"]
    assert len(episodes) == 1 and episodes[0]["success"] is True
    one = daemon.ok("GET", f"/episodes/{episodes[0]['id']}")
    assert one["outcome"]["referred"][:2] == ["fruit_1", "plate_2"]
    replay = subprocess.run([sys.executable, "-m", "famhri_rt.cli", "replay", one["path"], "--json"],
                            capture_output=True, text=True, timeout=600)
    assert replay.returncode == 0, replay.stdout[-2000:] + replay.stderr[-2000:]
    assert json.loads(replay.stdout)["same"] is True


def test_an_estop_during_a_motion_brakes_within_two_ticks_and_refuses_work_until_a_reset(daemon: Daemon) -> None:
    out = daemon.ok("POST", "/plans", MOVES)
    assert out["verified"] is True, out
    _executing(daemon)
    time.sleep(0.8)
    e = daemon.ok("POST", "/estop")
    assert e["estopped"] is True
    run = daemon.wait(f"/runs/{out['run']}", lambda r: r["done"])
    assert run["state"] == "stopped" and run["faults"][0]["code"] == "FLT521", run
    assert run["stop_violations"] == []
    status = daemon.wait("/status", lambda s: s["estops"] and s["estops"][-1]["received_tick"] == e["received_tick"])
    assert status["estops"][-1]["ticks"] <= 2, status["estops"][-1]
    assert status["state"] == "stopped"
    code, _ = daemon.request("POST", "/plans", MOVES)
    assert code == 409
    code, _ = daemon.request("POST", "/interactions", SAY)
    assert code == 409
    assert daemon.ok("POST", "/reset") == {"estopped": False}
    assert daemon.ok("GET", "/status")["state"] == "idle"
    again = daemon.ok("POST", "/plans", {"steps": [{"action": "move_to", "target": "plate_2"}]})
    assert again["verified"] is True
    assert daemon.wait(f"/runs/{again['run']}", lambda r: r["done"])["state"] == "completed"


def test_a_cancel_ends_the_interaction_at_its_question(daemon: Daemon) -> None:
    iid = daemon.ok("POST", "/interactions", {**SAY, "answers": "api"}, status=202)["id"]
    daemon.wait(f"/interactions/{iid}", lambda j: j["question"] is not None)
    code, second = daemon.request("POST", "/interactions", SAY)
    assert code == 409 and "busy" in second["detail"]
    assert daemon.ok("POST", f"/interactions/{iid}/cancel")["cancelled"] is True
    done = daemon.wait(f"/interactions/{iid}", lambda j: j["done"])
    assert done["state"] == "cancelled"
    assert daemon.wait("/status", lambda s: s["state"] == "idle")["interaction"] is None


def test_bad_requests_get_413_422_404_and_a_bad_plan_gets_diagnostics(daemon: Daemon) -> None:
    code, _ = daemon.request("POST", "/plans", raw=b"{" + b" " * (1 << 20) + b"}")
    assert code == 413
    code, out = daemon.request("POST", "/interactions", {"say": "put this there"})
    assert code == 422 and "look" in json.dumps(out)
    code, out = daemon.request("POST", "/interactions", raw=b"not json")
    assert code == 422
    code, out = daemon.request("POST", "/interactions", {**SAY, "look": ["fruit_9", "plate_2"]})
    assert code == 422 and "fruit_9" in json.dumps(out)
    code, out = daemon.request("POST", "/plans", raw=b"{\"steps\": [")
    assert code == 422 and "not JSON" in json.dumps(out)
    code, out = daemon.request("POST", "/plans", {"steps": [{"action": "pick", "target": "fruit_9"}]})
    assert code == 200 and out["verified"] is False and out["diagnostics"][0]["code"] == "FAM101"
    code, out = daemon.request("POST", "/interactions/i999/confirm", {"answer": "maybe"})
    assert code == 422
    code, _ = daemon.request("GET", "/interactions/i999")
    assert code == 404
    code, _ = daemon.request("GET", "/nowhere")
    assert code == 404
    status = daemon.ok("GET", "/status")
    assert status["loop_alive"] and status["state"] == "idle"


def test_a_token_is_needed_on_every_route_but_status(tmp_path: Path) -> None:
    token = tmp_path / "token"
    token.write_text("s3cret-token\n")
    bad = subprocess.run([sys.executable, "-m", "famhri_rt.cli", "serve", "--host", "0.0.0.0", "--episodes",
                          str(tmp_path / "x")], capture_output=True, text=True, timeout=120)
    assert bad.returncode == 2 and "--token-file" in bad.stderr
    d = Daemon(tmp_path / "episodes", "--token-file", str(token))
    try:
        assert d.request("GET", "/status")[0] == 200
        assert d.request("GET", "/episodes")[0] == 401
        assert d.request("GET", "/episodes", headers={"Authorization": "Bearer wrong"})[0] == 401
        assert d.request("POST", "/estop")[0] == 401
        assert d.request("GET", "/episodes", headers={"Authorization": "Bearer s3cret-token"})[0] == 200
        assert d.request("GET", "/openapi.json", headers={"Authorization": "Bearer s3cret-token"})[0] == 200
    finally:
        assert d.stop() == 0


def test_kill_9_during_an_interaction_leaves_no_complete_episode_and_the_restart_is_clean(tmp_path: Path) -> None:
    episodes = tmp_path / "episodes"
    d = Daemon(episodes)
    loop_pid = d.ok("GET", "/status")["loop_pid"]
    d.ok("POST", "/interactions", SAY, status=202)
    _executing(d, timeout=300)
    d.stop(signal.SIGKILL)
    crashed = EpisodeWriter(episodes, "crashed")  # what a writer killed half-way leaves behind
    crashed.json("outcome.json", {"partial": True})
    assert list_episodes(episodes) == []
    for _ in range(100):  # the loop process dies with the daemon
        try:
            os.kill(loop_pid, 0)
        except ProcessLookupError:
            break
        time.sleep(0.1)
    else:
        pytest.fail(f"the loop process {loop_pid} outlived the daemon")
    d2 = Daemon(episodes)
    try:
        assert d2.ok("GET", "/episodes") == {"episodes": []}
        assert d2.ok("GET", "/status")["state"] == "idle"
        assert not any(p.name.endswith(".partial") for p in episodes.iterdir())
        assert "removed the unfinished episode" in d2.log.read_text()
    finally:
        assert d2.stop() == 0


def test_sigterm_during_a_motion_stops_the_arm_and_exits_0(tmp_path: Path) -> None:
    d = Daemon(tmp_path / "episodes")
    run = d.ok("POST", "/plans", MOVES)["run"]
    _executing(d)
    time.sleep(0.5)
    assert d.stop(signal.SIGTERM) == 0
    assert f"run {run} ended stopped (FLT521 shutdown)" in d.log.read_text()


def test_a_scene_reset_rebuilds_another_scenario_and_the_loop_keeps_ticking(daemon: Daemon) -> None:
    before = daemon.ok("GET", "/status")
    assert daemon.ok("POST", "/scene/reset", {"scenario": "S4", "seed": 2}) == {"scenario": "S4", "seed": 2}
    scene = daemon.ok("GET", "/scene")
    ids = {o["id"] for o in scene["objects"]}
    status = daemon.wait("/status", lambda s: s["tick"] > before["tick"] + 200)
    assert status["scenario"] == "S4" and status["loop_alive"]
    out = daemon.ok("POST", "/plans", {"steps": [{"action": "move_to", "target": sorted(ids)[0]}]})
    assert out["verified"] is True, out
    assert daemon.wait(f"/runs/{out['run']}", lambda r: r["done"])["state"] == "completed"
    code, bad = daemon.request("POST", "/scene/reset", {"scenario": "S9"})
    assert code == 422
    assert daemon.ok("POST", "/scene/reset", {"scenario": "S3", "seed": 1}) == {"scenario": "S3", "seed": 1}
