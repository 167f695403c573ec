"""The appendix plans on an FR3 through libfranka: franka-sim with both enforcement flags, the daemon in between.

    python benchmarks/bench_franka.py [--seeds 1 2 3] [--commands put_on_plate ...] [--estops 10] [--json]

For every appendix command and seed (8 x 3 by default) the MuJoCo scenario of
the command is built for the seed and its scene exported: that is the scene
model the Franka path runs on (``--scene``). The command's plan is split into
*parts*, one per grasped object (:func:`famhri_rt.faults.franka_parts.plan_parts`; a ``swap``, which grasps both
its objects in one step, is first written as its three pick-and-place moves,
:func:`~famhri_rt.faults.franka_parts.expand_swaps`): franka-sim's gripper is kinematic with one
object width set at start (the grasped object's ``horizontal_extent``), so a
plan that grasps two different objects runs as separate motion runs with
franka-sim restarted between them. A part that grasps nothing more than the
part before it stays with it.

Each part: franka-sim starts (``famhri_rt.robots.franka_sim_process``, off the
loop's CPU), then ``famhri serve --robot franka:127.0.0.1 --arm fr3 --scene
FILE`` (the daemon opens libfranka in its loop thread and makes the verified
ready move), a poller process sends 100 ``GET /status`` per second, the part
goes through ``POST /plans`` and is followed on ``GET /runs/ID``. Then the
daemon's scene (``GET /scene``: where the feed left every object) becomes the
next part's scene file, and the daemon and franka-sim stop. **Restarting
franka-sim drops libfranka's connection, so the benchmark reconnects by
starting a new daemon on the saved scene** (a new ``Robot`` and a new ready
move); nothing else survives from one part to the next.

Per run (command, seed): ``completed`` (every step of every part, no fault),
``reflexes`` (FLT526), libfranka's ``success_rate_min`` (from the 100th cycle
of each motion), ``missed_states`` (sum of Duration in ms - 1),
``sim_lost_commands`` (franka-sim's own count), our tick from ``readOnce``
returning to ``writeOnce`` being called (p50 and p99 of all its ticks, from
the parts' tick histograms, and max; the benchmark's p50 and p99 are those of
all ticks of all runs, and ``tick_p99_worst_run_us`` the worst run's p99; us
and units),
``tracking_max_mm`` (|FK(q) - FK(q_d)|), ``steal_s`` (CPU steal from
``/proc/stat`` during the run) and ``reflexes_in_steal`` (reflexes in a run
with steal, reported apart; they still count). The unit is
``speed_unit``'s ``pink.solve_ik`` median, the mean of a measurement at the
start and one at the end of the benchmark.

``--estops N`` then makes N e-stops through ``POST /estop`` at random moments
of ``move_to`` motions (one daemon, franka-sim with an empty hand; see
:func:`estops`) and reports for each the ticks from the request to the brake,
the time to rest against the FR3 brake bound, the commanded joint speed where
the stop began as a share of the move's top speed, stop violations and
reflexes.
"""

from __future__ import annotations

import argparse
import json
import multiprocessing as mp
import os
import random
import signal
import subprocess
import sys
import tempfile
import time
import urllib.error
import urllib.request
from pathlib import Path
from typing import Any

import numpy as np
from speed_unit import load_average, measure_unit_us

ROOT = Path(__file__).resolve().parent.parent
PORT = 8791
FRANKA_KEYS = ("success_rate_min", "missed_states", "tick_p50_us", "tick_p99_us", "tick_max_us", "tracking_max_mm")


def _http(method: str, path: str, body: Any = None, timeout: float = 10.0) -> Any:
    data = None if body is None else json.dumps(body).encode()
    req = urllib.request.Request(f"http://127.0.0.1:{PORT}{path}", data=data, method=method,
                                 headers={"Content-Type": "application/json"})
    with urllib.request.urlopen(req, timeout=timeout) as r:
        return json.loads(r.read())


def _poll_status(stop: Any, count: Any) -> None:
    """The second process: 100 GET /status per second until ``stop`` is set."""
    period, t_next = 0.01, time.perf_counter()
    while not stop.is_set():
        try:
            _http("GET", "/status", timeout=2.0)
            count.value += 1
        except OSError:
            pass
        t_next += period
        time.sleep(max(0.0, t_next - time.perf_counter()))


def _steal_s() -> float:
    """Total CPU steal time so far (s), from /proc/stat's cpu line."""
    with open("/proc/stat") as f:
        fields = f.readline().split()
    return int(fields[8]) / os.sysconf("SC_CLK_TCK") if len(fields) > 8 else 0.0


class Daemon:
    """``famhri serve --robot franka:127.0.0.1 --arm fr3 --scene FILE`` as a child process."""

    def __init__(self, scene_file: Path, log: Path) -> None:
        self.log = open(log, "wb")
        self.proc = subprocess.Popen([sys.executable, "-m", "famhri_rt.cli", "serve", "--robot", "franka:127.0.0.1",
                                      "--arm", "fr3", "--scene", str(scene_file), "--port", str(PORT)],
                                     stdout=self.log, stderr=subprocess.STDOUT, cwd=ROOT)
        deadline = time.monotonic() + 120
        while time.monotonic() < deadline:
            if self.proc.poll() is not None:
                raise RuntimeError(f"the daemon exited ({self.proc.returncode}); see {log}")
            try:
                if _http("GET", "/status", timeout=1.0).get("state") in ("idle", "stopped"):
                    return
            except OSError:
                pass
            time.sleep(0.2)
        raise RuntimeError(f"the daemon did not start; see {log}")

    def run(self, steps: list[dict[str, Any]], estop_after_s: float | None = None) -> dict[str, Any]:
        """POST /plans, follow GET /runs/ID to its end (an e-stop ``estop_after_s`` after it started running);
        a refused plan (the daemon busy or stopped: HTTP 409) is returned with the daemon's answer."""
        try:
            answer = _http("POST", "/plans", {"steps": steps}, timeout=60)
        except urllib.error.HTTPError as exc:
            return {"verified": False, "http_status": exc.code, "detail": exc.read().decode(errors="replace")[:500],
                    "daemon_status": _http("GET", "/status")}
        if not answer.get("verified"):
            return {"verified": False, "diagnostics": answer.get("diagnostics")}
        job, t_run = answer["run"], None
        while True:
            r = _http("GET", f"/runs/{job}")
            if r.get("state") == "running" and t_run is None:
                t_run = time.monotonic()
            if estop_after_s is not None and t_run is not None and time.monotonic() - t_run >= estop_after_s:
                _http("POST", "/estop")
                estop_after_s = None
            if r.get("done") or r.get("state") in ("completed", "stopped", "failed"):
                return {"verified": True, **r}
            time.sleep(0.02)

    def wait_idle(self, timeout_s: float = 30.0) -> None:
        """Until GET /status says idle (a reset's recovery runs in the loop, after the answer)."""
        deadline = time.monotonic() + timeout_s
        while _http("GET", "/status").get("state") != "idle":
            if time.monotonic() > deadline:
                raise RuntimeError(f"the daemon is not idle after {timeout_s} s: {_http('GET', '/status')}")
            time.sleep(0.05)

    def close(self) -> None:
        self.proc.send_signal(signal.SIGTERM)
        try:
            self.proc.wait(30)
        except subprocess.TimeoutExpired:
            self.proc.kill()
            self.proc.wait()
        self.log.close()


def run_one(command: str, seed: int, work: Path) -> dict[str, Any]:
    """One appendix command on one seed, part by part (see the module docstring)."""
    from famhri_rt.appendix import COMMANDS
    from famhri_rt.dsl.analysis import analyse
    from famhri_rt.dsl.bind import bind_pixels
    from famhri_rt.faults.franka_parts import expand_swaps, plan_parts
    from famhri_rt.robots.franka_sim_process import FrankaSimServer, cpus_off_loop
    from famhri_rt.sim.executor_channels import SimChannels
    from famhri_rt.sim.world import build_world

    scenario, build = COMMANDS[command]
    scene = SimChannels(build_world(scenario, seed)).latest()
    steps = expand_swaps(build(scene), scene)  # a swap grasps two objects in one step: its three moves
    analysis = analyse(json.dumps(steps), scene)
    out: dict[str, Any] = {"command": command, "seed": seed, "parts": [], "completed": False, "reflexes": 0}
    if not analysis.ok or analysis.plan is None:
        out["error"] = "the plan does not verify on the MuJoCo scene"
        return out
    scene_file = work / f"{command}-{seed}-0.json"
    scene_file.write_text(scene.model_dump_json())
    steal0, completed = _steal_s(), True
    for i, part_of in enumerate(plan_parts(steps, bind_pixels(analysis.plan, scene))):
        part, obj = list(part_of.steps), part_of.grasped
        o = scene.object(obj) if obj else None
        width = round(o.horizontal_extent, 4) if o is not None else None
        rec: dict[str, Any] = {"steps": len(part), "object": obj, "gripper_object_width": width}
        with FrankaSimServer(gripper_object_width=width, cpus=cpus_off_loop()) as sim:
            daemon = Daemon(scene_file, work / f"{command}-{seed}-{i}.log")
            stop, count = mp.Event(), mp.Value("i", 0)
            poller = mp.Process(target=_poll_status, args=(stop, count), daemon=True)
            poller.start()
            try:
                t0 = time.monotonic()
                r = daemon.run(part)
                rec["wall_s"] = round(time.monotonic() - t0, 2)
                scene_file = work / f"{command}-{seed}-{i + 1}.json"
                scene_file.write_text(json.dumps(_http("GET", "/scene")))
            finally:
                stop.set()
                poller.join(5)
                daemon.close()
            rec["status_requests"] = count.value
            rec["sim_lost_commands"] = sim.lost_commands().lost_cycles
        res = r if r.get("verified") else {}
        faults = res.get("faults", [])
        rec.update(verified=bool(r.get("verified")), state=res.get("state"), faults=[f["code"] for f in faults],
                   fault_detail=[f.get("detail", "") for f in faults], metrics=res.get("metrics", {}))
        rec["reflexes"] = sum(f["code"] == "FLT526" for f in faults)
        out["parts"].append(rec)
        out["reflexes"] += rec["reflexes"]
        if not (rec["verified"] and res.get("state") == "completed" and not faults):
            completed = False
            break
    out["completed"] = completed
    out["steal_s"] = round(_steal_s() - steal0, 3)
    out["reflexes_in_steal"] = out["reflexes"] if out["steal_s"] > 0 else 0
    m = [p["metrics"] for p in out["parts"] if p.get("metrics")]
    _merge(out, m)
    out["sim_lost_commands"] = sum(p.get("sim_lost_commands", 0) for p in out["parts"])
    return out


def _merge(out: dict[str, Any], ms: list[dict[str, Any]]) -> None:
    """A run's figures from its parts' metrics: min, sum, max or the percentile of all its ticks."""
    from famhri_rt.robots.franka_session import merged_histogram, pooled_percentile

    def vals(k: str) -> list[float]:
        return [float(m[k]) for m in ms if m.get(k) is not None]
    out["success_rate_min"] = min(vals("success_rate_min"), default=None)
    out["missed_states"] = int(sum(vals("missed_states")))
    for k in ("tick_max_us", "tracking_max_mm"):
        out[k] = max(vals(k), default=None)
    out["tick_histogram_us"] = merged_histogram([m.get("tick_histogram_us") or {} for m in ms])
    out["tick_p50_us"] = pooled_percentile([out["tick_histogram_us"]], 50)
    out["tick_p99_us"] = pooled_percentile([out["tick_histogram_us"]], 99)


def estops(n: int, work: Path, rng: random.Random) -> dict[str, Any]:
    """``n`` e-stops through ``POST /estop`` during ``move_to`` motions of one daemon (see the module docstring).

    The moves go from ``cup_1`` to ``plate_2`` (about 0.5 m): one complete move measures the move's duration
    and its top commanded joint speed; then each e-stop is a complete move back to ``cup_1`` and a move to
    ``plate_2`` stopped at a random share (0.15-0.85) of that duration after it started running, the first
    when the complete move had its top speed. Each row: the ticks from the request to the first brake tick, the time
    from the fault to rest against the FR3 brake bound, the commanded joint speed where the stop began as a
    share of the complete move's top speed, stop violations, reflexes."""
    from famhri_rt.motion.brake import brake_time_bound
    from famhri_rt.robots.franka_sim_process import FrankaSimServer, cpus_off_loop
    from famhri_rt.safety.limits import FR3

    bound = brake_time_bound(FR3)
    home, away = [{"action": "move_to", "target": "cup_1"}], [{"action": "move_to", "target": "plate_2"}]
    rows: list[dict[str, Any]] = []
    with FrankaSimServer(cpus=cpus_off_loop()) as sim:
        daemon = Daemon(ROOT / "examples" / "scene.json", work / "estops.log")
        try:
            daemon.run(home)
            ref = daemon.run(away)
            duration, top = float(ref["metrics"]["duration_s"]), float(ref["speed"]["dq_peak"])
            peak_share = float(ref["speed"]["peak_at_s"]) / duration
            for i in range(n):
                daemon.run(home)
                share = peak_share if i == 0 else rng.uniform(0.15, 0.85)
                r = daemon.run(away, estop_after_s=share * duration)
                stop, faults = r.get("stop") or {}, r.get("faults", [])
                requested, at = stop.get("requested_tick"), (r.get("speed") or {}).get("dq_at_stop")
                rows.append({"moment": round(share, 3), "faults": [f["code"] for f in faults],
                             "request_to_brake_ticks": None if requested is None else stop["start_tick"] - requested,
                             "rest_s": stop.get("rest_s"), "within_bound": (stop.get("rest_s") or 1e9) <= bound,
                             "speed_share_of_top": None if at is None else round(at / top, 3),
                             "stop_violations": len(r.get("stop_violations", [])),
                             "reflexes": sum(f["code"] == "FLT526" for f in faults)})
                _http("POST", "/reset")  # an e-stop (or a reflex) leaves the daemon stopped
                daemon.wait_idle()
        finally:
            daemon.close()
        lost = sim.lost_commands().lost_cycles
    return {"rows": rows, "bound_s": round(bound, 4), "move_s": duration, "top_dq": top, "sim_lost_commands": lost,
            "reflexes": sum(r["reflexes"] for r in rows),
            "worst_request_to_brake_ticks": max((r["request_to_brake_ticks"] or 0 for r in rows), default=None),
            "max_speed_share": max((r["speed_share_of_top"] or 0.0 for r in rows), default=None)}


def main(argv: list[str] | None = None) -> int:
    from famhri_rt.appendix import COMMANDS
    from famhri_rt.robots.franka_session import pooled_percentile
    from famhri_rt.robots.franka_sim_process import availability

    ap = argparse.ArgumentParser(description=__doc__.splitlines()[0])
    ap.add_argument("--seeds", type=int, nargs="+", default=[1, 2, 3])
    ap.add_argument("--commands", nargs="+", default=sorted(COMMANDS), choices=sorted(COMMANDS))
    ap.add_argument("--estops", type=int, default=0, metavar="N", help="N e-stops at random moments (default 0)")
    ap.add_argument("--json", action="store_true", help="print one JSON object")
    args = ap.parse_args(argv)
    found = availability()
    if not found.ok:
        print(f"bench_franka: {found.reason}; install it with: {found.install_line}", file=sys.stderr)
        return 2
    unit0 = measure_unit_us()
    work = Path(tempfile.mkdtemp(prefix="bench-franka-"))
    runs = []
    total = len(args.commands) * len(args.seeds)
    for seed in args.seeds:
        for command in args.commands:
            run = run_one(command, seed, work)
            runs.append(run)
            print(f"[{len(runs)}/{total}] {command} seed {seed}: completed {run['completed']} reflexes "
                  f"{run['reflexes']} success_rate_min {run.get('success_rate_min')} faults "
                  f"{[p['faults'] for p in run['parts']]}", file=sys.stderr, flush=True)
    stops = estops(args.estops, work, random.Random(21)) if args.estops else None
    unit1 = measure_unit_us()
    unit = (unit0 + unit1) / 2 if unit0 and unit1 else None
    def agg(k: str, f: Any) -> Any:
        xs = [r[k] for r in runs if r.get(k) is not None]
        return f(xs) if xs else None
    out = {"runs": runs, "completed": sum(r["completed"] for r in runs), "reflexes": sum(r["reflexes"] for r in runs),
           "success_rate_min": agg("success_rate_min", min), "missed_states": agg("missed_states", sum),
           "sim_lost_commands": agg("sim_lost_commands", sum),
           "tick_p50_us": pooled_percentile([r.get("tick_histogram_us") or {} for r in runs], 50),
           "tick_p99_us": pooled_percentile([r.get("tick_histogram_us") or {} for r in runs], 99),
           "tick_p99_worst_run_us": agg("tick_p99_us", max), "tick_max_us": agg("tick_max_us", max), "unit_us": unit,
           "tracking_max_mm": agg("tracking_max_mm", max), "steal_s": agg("steal_s", sum),
           "loadavg": load_average(), "estops": stops, "work": str(work)}
    out["tick_p50_units"] = out["tick_p50_us"] / unit if unit and out["tick_p50_us"] is not None else None
    out["tick_p99_units"] = out["tick_p99_us"] / unit if unit and out["tick_p99_us"] is not None else None
    worst = out["tick_p99_worst_run_us"]
    out["tick_p99_worst_run_units"] = worst / unit if unit and worst is not None else None
    if args.json:
        print(json.dumps(out, default=float))
    else:
        print(f"{out['completed']}/{len(runs)} runs completed, {out['reflexes']} reflexes, success_rate_min "
              f"{out['success_rate_min']}, missed_states {out['missed_states']}, franka-sim lost "
              f"{out['sim_lost_commands']}; tick p50 {out['tick_p50_us']} us ({out['tick_p50_units']} units), p99 "
              f"{out['tick_p99_us']} us ({out['tick_p99_units']} units), max {out['tick_max_us']} us; unit {unit} us; "
              f"tracking max {out['tracking_max_mm']} mm; steal {out['steal_s']} s; load {out['loadavg']}")
    return 0 if out["completed"] == len(runs) and out["reflexes"] == 0 else 1


if __name__ == "__main__":
    sys.exit(main())
