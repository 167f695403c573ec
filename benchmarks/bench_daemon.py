"""The daemon under load: control-loop lateness, e-stop latency and API latency, from a second process.

    python benchmarks/bench_daemon.py [--seconds 60] [--estops 20] [--pour-every 3] [--port P] [--json]
                                      [--scenario S3 --seed 1] [--url URL]

Starts ``famhri serve`` as a subprocess (a free port unless ``--port``, its own
temporary episodes folder, its log in that folder), waits for ``GET /status``,
and loads it from this process:

- **status**: a thread sends ``GET /status`` 100 times a second on a
  keep-alive connection, on an absolute 10 ms schedule, timing each request
  (send to decoded answer, ms); it runs from the first load to the end;
- **events**: a thread holds ``GET /events`` open and counts the events by type;
- **interactions** (for ``--seconds``): a synthetic-user interaction with the
  embedded agents, started 1 s after the previous one ended:
  ``{"say": "put this on that plate", "look": [fruit, plate]}`` with a fruit
  that is on no plate and a plate that holds nothing, read from ``GET /scene``
  (``POST /scene/reset`` when there is none); every ``--pour-every``-th one is
  "put this on that then pour something from this on it" (fruit, plate, cup),
  so that the loop also runs pours, and the scene is reset after it (the
  synthetic user ends holding the cup);
- **e-stops** (then, ``--estops`` times): ``POST /plans`` with a plan of two
  straight moves (0.15 m sideways toward the workspace's middle and back; it
  verifies on every S3 layout: ``famhri-lint``), a random wait of 0.2-2 s,
  ``POST /estop``, the latency in ticks from the entry of ``GET /status``'s
  ``estops`` with the ``received_tick`` that ``POST /estop`` answered
  (request received -> brake started), then
  ``POST /reset`` until the arm is at rest (409 before).

Then it reads the loop statistics from ``GET /status`` (``ticks``, the whole
life of the daemon; ``ticks.pour``, the ticks during a pour), stops the daemon
with SIGTERM and checks that it exits 0.

References measured in this process, before the daemon starts and with the
same load on the machine: a bare Python 1 kHz ``time.sleep`` loop's wake-up
lateness (3 s), the status latency of the idle daemon (200 requests before any
load), and the speed unit (``speed_unit.py``: one ``pink.solve_ik``, 1000
calls; needs the ``bench`` extra); the figures are also printed as ratios
against them (``ratios``). The load
average is read at the start and the end.

``--json`` prints one object: ``lateness_p50_us``, ``lateness_p99_us``,
``lateness_max_us``, ``missed_deadlines``, ``tick_p99_us``, ``estop_ticks``
(the worst e-stop), ``api_p50_ms``, ``api_p99_ms``, ``pour`` (the loop keys for
pour ticks), ``interactions`` (``count``, ``successes``, ``pours``),
``estops`` (one object per e-stop), ``events``, ``reference``, ``targets``,
``daemon_exit``, ``load_avg`` (start and end), ``seconds``.
Targets (issue 11): 0 missed deadlines, p99 lateness < 200 us, e-stop <= 2
ticks (worst of 20), status p99 < 20 ms. Timing figures belong here, never in
tests; repeat runs to see the spread on a shared machine.
"""

from __future__ import annotations

import argparse
import json
import os
import random
import signal
import socket
import subprocess
import sys
import tempfile
import threading
import time
from dataclasses import dataclass, field
from pathlib import Path
from typing import Any

sys.path.insert(0, str(Path(__file__).resolve().parent))

from speed_unit import MissingBenchExtra, measure_unit  # noqa: E402

from famhri_rt.daemon_client import DaemonClient, DaemonError  # noqa: E402

SAY_PUT = "put this on that plate"
SAY_POUR = "put this on that then pour something from this on it"
STATUS_HZ = 100.0
#: How long one interaction may take before it is cancelled (s).
INTERACTION_TIMEOUT_S = 180.0
#: How long ``POST /reset`` is tried after an e-stop before the e-stop phase gives up (s).
REST_TIMEOUT_S = 60.0
LOOP_KEYS = ("count", "lateness_p50_us", "lateness_p99_us", "lateness_max_us", "missed_deadlines", "tick_p50_us",
             "tick_p99_us", "tick_max_us")


def percentile(xs: list[float], q: float) -> float:
    """The ``q`` quantile (0-1, nearest rank) of ``xs``; NaN when empty."""
    if not xs:
        return float("nan")
    s = sorted(xs)
    return s[min(len(s) - 1, int(round(q * (len(s) - 1))))]


def bare_loop_lateness(seconds: float = 3.0, period_s: float = 1e-3) -> dict[str, float]:
    """Wake-up lateness (us) of a plain ``time.sleep`` loop at 1/period_s Hz in this process: the reference."""
    late: list[float] = []
    next_t = time.perf_counter() + period_s
    end = next_t + seconds
    while next_t < end:
        delay = next_t - time.perf_counter()
        if delay > 0:
            time.sleep(delay)
        late.append(max(0.0, time.perf_counter() - next_t) * 1e6)
        next_t += period_s
    return {"lateness_p50_us": percentile(late, 0.5), "lateness_p99_us": percentile(late, 0.99),
            "lateness_max_us": max(late), "count": len(late)}


def free_port() -> int:
    """A TCP port free on 127.0.0.1 right now."""
    with socket.socket() as s:
        s.bind(("127.0.0.1", 0))
        return int(s.getsockname()[1])


@dataclass
class StatusLoad:
    """``GET /status`` at :data:`STATUS_HZ` on an absolute schedule, in a thread; each latency in ms."""

    url: str
    latencies_ms: list[float] = field(default_factory=list)
    errors: list[str] = field(default_factory=list)
    stop: threading.Event = field(default_factory=threading.Event)

    def run(self) -> None:
        client = DaemonClient(self.url, timeout_s=10.0)
        period = 1.0 / STATUS_HZ
        next_t = time.perf_counter()
        while not self.stop.is_set():
            t0 = time.perf_counter()
            try:
                client.status()
                self.latencies_ms.append((time.perf_counter() - t0) * 1e3)
            except DaemonError as exc:
                self.errors.append(str(exc))
            next_t += period
            delay = next_t - time.perf_counter()
            if delay > 0:
                self.stop.wait(delay)
            else:
                next_t = time.perf_counter()  # late: do not burst to catch up
        client.close()


@dataclass
class EventReader:
    """Holds ``GET /events`` open in a thread and counts the events by type."""

    url: str
    counts: dict[str, int] = field(default_factory=dict)
    errors: list[str] = field(default_factory=list)
    stop: threading.Event = field(default_factory=threading.Event)

    def run(self) -> None:
        client = DaemonClient(self.url)
        stream = client.events(timeout_s=5.0)
        try:
            for event in stream:
                self.counts[event.type] = self.counts.get(event.type, 0) + 1
                if self.stop.is_set():
                    break
        except DaemonError as exc:
            if not self.stop.is_set():
                self.errors.append(str(exc))
        finally:
            stream.close()


def _on(obj: dict[str, Any], plate: dict[str, Any]) -> bool:
    """Whether ``obj``'s centre is over ``plate``'s disc (horizontal distance below its radius)."""
    dx, dy = obj["position"][0] - plate["position"][0], obj["position"][1] - plate["position"][1]
    return (dx * dx + dy * dy) ** 0.5 < 0.5 * max(plate["size"][0], plate["size"][1])


def free_targets(scene: dict[str, Any]) -> tuple[str, str, str | None] | None:
    """A fruit on no plate, a plate holding nothing, and a cup on no plate, from a scene JSON; None when none fit."""
    objs = scene.get("objects", [])
    plates = [o for o in objs if o["category"] == "plate"]
    others = [o for o in objs if o["category"] != "plate"]
    fruits = [o["id"] for o in others if o["category"] == "fruit" and not any(_on(o, p) for p in plates)]
    empty = [p["id"] for p in plates if not any(_on(o, p) for o in others)]
    cups = [o["id"] for o in others if o["category"] == "cup" and not any(_on(o, p) for p in plates)]
    if not fruits or not empty:
        return None
    return fruits[0], empty[0], (cups[0] if cups else None)


def move_plan(scene: dict[str, Any], distance_m: float = 0.15) -> dict[str, Any]:
    """Two straight moves: ``distance_m`` sideways toward the workspace's middle (y = 0) and back."""
    tcp = scene.get("tcp") or [0.307, 0.0, 0.487]
    right = distance_m if tcp[1] >= 0.0 else -distance_m  # "right" is -y of the base
    return {"steps": [{"action": "move", "offset": {"right": right}}, {"action": "move", "offset": {"right": -right}}]}


def scene_of(client: DaemonClient, timeout_s: float = 30.0) -> dict[str, Any]:
    """``GET /scene``, asked again while the daemon answers 503 (no perceived scene yet, e.g. after a scene reset)."""
    t0 = time.perf_counter()
    while True:
        try:
            return client.scene()
        except DaemonError as exc:
            if exc.status != 503 or time.perf_counter() - t0 > timeout_s:
                raise
            time.sleep(0.2)


def run_interaction(client: DaemonClient, say: str, look: list[str]) -> dict[str, Any]:
    """Start one interaction and poll it to its end; returns its final report with ``wall_s``."""
    t0 = time.perf_counter()
    interaction_id = client.say(say, look)
    while True:
        d = client.interaction(interaction_id)
        if d.get("done"):
            break
        if time.perf_counter() - t0 > INTERACTION_TIMEOUT_S:
            client.cancel(interaction_id)
            d = {**d, "failure": f"no end within {INTERACTION_TIMEOUT_S:.0f} s (cancelled)"}
            break
        time.sleep(0.2)
    d["wall_s"] = time.perf_counter() - t0
    return d


def succeeded(d: dict[str, Any]) -> bool:
    """An ended interaction's verdict (the daemon's ``success`` when given, else no failure and no fault)."""
    if d.get("state") in ("cancelled", "stopped", "failed") or d.get("error"):
        return False
    return bool(d["success"]) if "success" in d else d.get("failure") is None and not d.get("faults")


def interaction_phase(client: DaemonClient, seconds: float, pour_every: int, log: Any) -> dict[str, Any]:
    """Synthetic-user interactions for ``seconds``, each started 1 s after the previous one ended."""
    count = successes = pours = resets = 0
    failures: list[str] = []
    end = time.perf_counter() + seconds
    while time.perf_counter() < end:
        found = free_targets(scene_of(client))
        if found is None:
            client.scene_reset()
            resets += 1
            found = free_targets(scene_of(client))
            if found is None:
                raise RuntimeError("the scene has no fruit on no plate and no empty plate, even after a reset")
        fruit, plate, cup = found
        pour = pour_every > 0 and (count + 1) % pour_every == 0 and cup is not None
        say, look = (SAY_POUR, [fruit, plate, cup]) if pour else (SAY_PUT, [fruit, plate])
        d = run_interaction(client, say, look)  # type: ignore[arg-type]
        count += 1
        pours += pour
        ok = succeeded(d)
        successes += ok
        if not ok:
            failures.append(f"{say} {look}: {d.get('state')}: {d.get('failure') or d.get('error') or d.get('faults')}")
        print(f"interaction {count}: {'ok' if ok else 'FAILED'} {d.get('state')} {say!r} {look} "
              f"{d['wall_s']:.1f} s", file=log, flush=True)
        if pour:
            client.scene_reset()  # the pour ends holding the cup
            resets += 1
        if time.perf_counter() + 1.0 >= end:
            break
        time.sleep(1.0)
    return {"count": count, "successes": successes, "pours": pours, "scene_resets": resets, "failures": failures}


def _wait_idle(client: DaemonClient, timeout_s: float = 30.0) -> None:
    """Until the daemon runs neither an interaction nor a plan."""
    t0 = time.perf_counter()
    while time.perf_counter() - t0 < timeout_s:
        s = client.status()
        if s.get("state") in ("idle", "stopped") and not s.get("run") and not s.get("interaction"):
            return
        time.sleep(0.1)


def estop_record(client: DaemonClient, received_tick: Any, timeout_s: float = 10.0) -> dict[str, Any]:
    """The loop's record of the e-stop received at ``received_tick`` from ``GET /status`` ``estops``, once it is there.

    The loop writes its record when the brake starts, a tick or two after the
    request, so the newest entry right after ``POST /estop`` may still be the
    previous e-stop's; an empty dict when no record comes within ``timeout_s``.
    """
    t0 = time.perf_counter()
    while time.perf_counter() - t0 < timeout_s:
        for record in reversed(client.status().get("estops") or []):
            if record.get("received_tick") == received_tick:
                return dict(record)
        time.sleep(0.02)
    return {}


def estop_phase(client: DaemonClient, n: int, rng: random.Random, log: Any) -> list[dict[str, Any]]:
    """``n`` e-stops at random moments of a moving plan; each with its latency in ticks and what was moving."""
    out: list[dict[str, Any]] = []
    for k in range(n):
        _wait_idle(client)
        plan = move_plan(scene_of(client))
        answer = client.plan(plan)
        if not answer.get("verified"):
            client.scene_reset()
            plan = move_plan(scene_of(client))
            answer = client.plan(plan)
        if not answer.get("verified"):
            out.append({"k": k, "error": "the move plan did not verify", "diagnostics": answer.get("diagnostics")})
            continue
        wait_s = rng.uniform(0.2, 2.0)
        time.sleep(wait_s)
        before = client.run(str(answer["run"]))
        stop = client.estop()
        last = estop_record(client, stop.get("received_tick"))
        rest_t0 = time.perf_counter()
        error = None
        while True:
            try:
                client.reset()
                break
            except DaemonError as exc:
                if exc.status != 409 or time.perf_counter() - rest_t0 > REST_TIMEOUT_S:
                    error = f"POST /reset: {exc}"
                    break
                time.sleep(0.05)
        after = client.run(str(answer["run"]))
        row = {"k": k, "wait_s": round(wait_s, 3), "run_state": before.get("state"),
               "at_step": before.get("step", before.get("steps_done")),
               "received_tick": stop.get("received_tick"), "ticks": last.get("ticks"),
               "brake_tick": last.get("brake_tick"), "rest_s": round(time.perf_counter() - rest_t0, 3),
               "run_end": after.get("state"),
               "faults": [f.get("code") for f in after.get("faults") or [] if isinstance(f, dict)]}
        if error:
            row["error"] = error
        out.append(row)
        if error:
            print(f"e-stop {k + 1}/{n}: the arm did not come to rest within {REST_TIMEOUT_S:.0f} s ({error}); "
                  f"the e-stop phase ends here", file=log, flush=True)
            break
        print(f"e-stop {k + 1}/{n}: {row['ticks']} ticks (run {row['run_state']} at step {row['at_step']}, "
              f"after {wait_s:.2f} s; at rest {row['rest_s']:.2f} s later)", file=log, flush=True)
    return out


# -- the daemon process -------------------------------------------------------------------------------------------
def start_daemon(port: int, episodes: Path, scenario: str, seed: int, log_path: Path) -> subprocess.Popen[bytes]:
    """``famhri serve`` on 127.0.0.1:``port`` as a subprocess, its output in ``log_path``."""
    cmd = [sys.executable, "-m", "famhri_rt.cli", "serve", "--port", str(port), "--episodes", str(episodes),
           "--scenario", scenario, "--seed", str(seed)]
    log = open(log_path, "wb")  # noqa: SIM115 - closed with the process
    return subprocess.Popen(cmd, stdout=log, stderr=subprocess.STDOUT)


def wait_ready(client: DaemonClient, proc: subprocess.Popen[bytes] | None, timeout_s: float,
               log_path: Path | None) -> None:
    """Until ``GET /status`` answers; raises ``RuntimeError`` with the daemon's log tail if it exits or times out."""
    t0 = time.perf_counter()
    while time.perf_counter() - t0 < timeout_s:
        if proc is not None and proc.poll() is not None:
            raise RuntimeError(f"famhri serve exited with {proc.returncode} before answering:\n{_tail(log_path)}")
        try:
            client.status()
            return
        except DaemonError:
            time.sleep(0.2)
    raise RuntimeError(f"famhri serve did not answer GET /status within {timeout_s:.0f} s:\n{_tail(log_path)}")


def stop_daemon(proc: subprocess.Popen[bytes], timeout_s: float = 60.0) -> dict[str, Any]:
    """SIGTERM, then wait; the exit code and the seconds it took (SIGKILL and ``exit: null`` after the timeout)."""
    t0 = time.perf_counter()
    proc.send_signal(signal.SIGTERM)
    try:
        code: int | None = proc.wait(timeout_s)
    except subprocess.TimeoutExpired:
        proc.kill()
        proc.wait()
        code = None
    return {"signal": "SIGTERM", "exit": code, "seconds": round(time.perf_counter() - t0, 2), "ok": code == 0}


def _tail(path: Path | None, lines: int = 30) -> str:
    if path is None or not path.exists():
        return ""
    return "\n".join(path.read_text(errors="replace").splitlines()[-lines:])


# -- report -------------------------------------------------------------------------------------------------------
def loop_figures(ticks: dict[str, Any]) -> dict[str, Any]:
    """The loop keys of a ``ticks`` object of ``GET /status`` (missing ones as None)."""
    return {k: ticks.get(k) for k in LOOP_KEYS}


def build_report(args: argparse.Namespace, final: dict[str, Any], status: StatusLoad, events: EventReader,
                 interactions: dict[str, Any], estops: list[dict[str, Any]], reference: dict[str, Any],
                 daemon_exit: dict[str, Any] | None, load: dict[str, Any]) -> dict[str, Any]:
    """The ``--json`` object (see the module docstring)."""
    ticks = final.get("ticks") or {}
    loop = loop_figures(ticks)
    measured = [e["ticks"] for e in estops if isinstance(e.get("ticks"), int)]
    api = status.latencies_ms
    report: dict[str, Any] = {
        **{k: loop[k] for k in ("lateness_p50_us", "lateness_p99_us", "lateness_max_us", "missed_deadlines",
                                "tick_p99_us")},
        "tick_p50_us": loop["tick_p50_us"], "tick_max_us": loop["tick_max_us"], "ticks": loop["count"],
        "estop_ticks": max(measured) if measured else None,
        "api_p50_ms": percentile(api, 0.5), "api_p99_ms": percentile(api, 0.99),
        "api_max_ms": max(api, default=float("nan")),
        "api_requests": len(api), "api_errors": len(status.errors), "api_error_samples": status.errors[:5],
        "pour": loop_figures(ticks.get("pour") or {}),
        "interactions": interactions, "estops": estops,
        "events": {"counts": events.counts, "errors": events.errors[:5]},
        "last_fault": final.get("last_fault"), "scheduling": final.get("scheduling"),
        "lost_tick_rows": final.get("lost_tick_rows"),
        "reference": reference, "daemon_exit": daemon_exit, "load_avg": load, "seconds": args.seconds,
    }
    bare, idle = reference["bare_loop"], reference["idle_status"]
    report["ratios"] = {
        "lateness_p99_vs_bare_loop": _ratio(report["lateness_p99_us"], bare["lateness_p99_us"]),
        "api_p99_vs_idle": _ratio(report["api_p99_ms"], idle["api_p99_ms"]),
        "tick_p99_in_pink_solves": _ratio(report["tick_p99_us"], reference.get("pink_solve_ik_us")),
    }
    report["targets"] = {
        "missed_deadlines_0": report["missed_deadlines"] == 0,
        "lateness_p99_under_200us": _lt(report["lateness_p99_us"], 200.0),
        "estop_within_2_ticks": report["estop_ticks"] is not None and report["estop_ticks"] <= 2,
        "status_p99_under_20ms": _lt(report["api_p99_ms"], 20.0),
    }
    return report


def _ratio(a: Any, b: Any) -> float | None:
    return float(a) / float(b) if isinstance(a, (int, float)) and isinstance(b, (int, float)) and b > 0 else None


def _lt(a: Any, bound: float) -> bool:
    return isinstance(a, (int, float)) and a < bound


def _f(x: Any, fmt: str = ".1f") -> str:
    return format(x, fmt) if isinstance(x, (int, float)) else "-"


def print_table(r: dict[str, Any]) -> None:
    """The report as a short table."""
    bare, idle, pour = r["reference"]["bare_loop"], r["reference"]["idle_status"], r["pour"]
    print(f"{'':<26}{'p50':>10}{'p99':>10}{'max':>10}   reference (this process, same load)")
    print(f"{'loop lateness us':<26}{_f(r['lateness_p50_us']):>10}{_f(r['lateness_p99_us']):>10}"
          f"{_f(r['lateness_max_us']):>10}   bare 1 kHz sleep loop p99 {_f(bare['lateness_p99_us'])} "
          f"(x{_f(r['ratios']['lateness_p99_vs_bare_loop'], '.2f')})")
    print(f"{'  during pours':<26}{_f(pour['lateness_p50_us']):>10}{_f(pour['lateness_p99_us']):>10}"
          f"{_f(pour['lateness_max_us']):>10}   {pour['count'] or 0} pour ticks, missed {pour['missed_deadlines']}")
    print(f"{'tick compute us':<26}{_f(r['tick_p50_us']):>10}{_f(r['tick_p99_us']):>10}{_f(r['tick_max_us']):>10}   "
          f"pours p99 {_f(pour['tick_p99_us'])}; p99 = {_f(r['ratios']['tick_p99_in_pink_solves'], '.2f')} "
          f"pink.solve_ik ({_f(r['reference']['pink_solve_ik_us'])} us)")
    print(f"{'GET /status ms':<26}{_f(r['api_p50_ms'], '.2f'):>10}{_f(r['api_p99_ms'], '.2f'):>10}"
          f"{_f(r['api_max_ms'], '.2f'):>10}   idle daemon p99 {_f(idle['api_p99_ms'], '.2f')} "
          f"(x{_f(r['ratios']['api_p99_vs_idle'], '.2f')}); {r['api_requests']} requests, {r['api_errors']} errors")
    measured = [e.get("ticks") for e in r["estops"]]
    print(f"missed deadlines {r['missed_deadlines']} of {r['ticks']} ticks; e-stop ticks {measured} "
          f"(worst {r['estop_ticks']})")
    i = r["interactions"]
    print(f"interactions {i['successes']}/{i['count']} succeeded ({i['pours']} with a pour, {i['scene_resets']} scene "
          f"resets); events {r['events']['counts']}")
    d = r["daemon_exit"]
    if d is not None:
        print(f"daemon: SIGTERM -> exit {d['exit']} in {d['seconds']} s")
    print("targets: " + ", ".join(f"{k} {'met' if v else 'NOT met'}" for k, v in r["targets"].items()))
    la = r["load_avg"]
    print(f"load average start {' '.join(f'{x:.2f}' for x in la['start'])}, "
          f"end {' '.join(f'{x:.2f}' for x in la['end'])} "
          f"on {os.cpu_count()} cores; {r['seconds']:.0f} s of interactions")


def main(argv: list[str] | None = None) -> int:
    ap = argparse.ArgumentParser(description=__doc__.splitlines()[0])
    ap.add_argument("--seconds", type=float, default=60.0, help="length of the interaction phase (default 60)")
    ap.add_argument("--estops", type=int, default=20, help="e-stops at random moments (default 20)")
    ap.add_argument("--pour-every", type=int, default=3, help="every N-th interaction pours (default 3; 0: never)")
    ap.add_argument("--port", type=int, default=0, help="the daemon's port (default: a free one)")
    ap.add_argument("--scenario", default="S3", choices=("S1", "S2", "S3", "S4"))
    ap.add_argument("--seed", type=int, default=1)
    ap.add_argument("--rng-seed", type=int, default=0, help="seed of the e-stop moments (default 0)")
    ap.add_argument("--url", help="load a daemon that already runs there instead of starting one (it is not stopped)")
    ap.add_argument("--ready-timeout", type=float, default=180.0, help="seconds to wait for the daemon (default 180)")
    ap.add_argument("--json", action="store_true", help="print one JSON object")
    args = ap.parse_args(argv)
    if args.seconds < 0 or args.estops < 0 or args.pour_every < 0 or not 0 <= args.port < 65536:
        print("bench_daemon: --seconds, --estops, --pour-every must be >= 0 and --port in 0-65535", file=sys.stderr)
        return 2
    log = sys.stderr
    load_start = os.getloadavg()
    print("reference: a bare 1 kHz sleep loop for 3 s ...", file=log, flush=True)
    bare = bare_loop_lateness()
    try:
        unit_us: float | None = measure_unit(1000).median_ms * 1e3
    except MissingBenchExtra as exc:
        print(f"bench_daemon: no speed unit ({exc})", file=log)
        unit_us = None
    tmp = tempfile.TemporaryDirectory(prefix="bench_daemon_")
    proc: subprocess.Popen[bytes] | None = None
    log_path: Path | None = None
    url = args.url
    if url is None:
        port = args.port or free_port()
        url = f"http://127.0.0.1:{port}"
        log_path = Path(tmp.name) / "serve.log"
        proc = start_daemon(port, Path(tmp.name) / "episodes", args.scenario, args.seed, log_path)
    client = DaemonClient(url, timeout_s=30.0)
    daemon_exit = None
    try:
        print(f"waiting for the daemon at {url} ...", file=log, flush=True)
        wait_ready(client, proc, args.ready_timeout, log_path)
        idle = []
        for _ in range(200):
            t0 = time.perf_counter()
            client.status()
            idle.append((time.perf_counter() - t0) * 1e3)
            time.sleep(0.01)
        reference = {"bare_loop": bare, "pink_solve_ik_us": unit_us,
                     "idle_status": {"api_p50_ms": percentile(idle, 0.5), "api_p99_ms": percentile(idle, 0.99),
                                     "requests": len(idle)}}
        status, events = StatusLoad(url), EventReader(url)
        threads = [threading.Thread(target=status.run, daemon=True), threading.Thread(target=events.run, daemon=True)]
        for t in threads:
            t.start()
        print(f"interactions for {args.seconds:.0f} s, with GET /status at {STATUS_HZ:.0f}/s and the event stream open",
              file=log, flush=True)
        interactions = interaction_phase(client, args.seconds, args.pour_every, log)
        estops = estop_phase(client, args.estops, random.Random(args.rng_seed), log)
        final = client.status()
        status.stop.set()
        events.stop.set()
        for t in threads:
            t.join(10.0)
    except (DaemonError, RuntimeError) as exc:
        print(f"bench_daemon: {exc}", file=sys.stderr)
        if proc is not None:
            print(f"daemon log tail:\n{_tail(log_path)}", file=sys.stderr)
            stop_daemon(proc)
        tmp.cleanup()
        return 1
    finally:
        client.close()
    if proc is not None:
        daemon_exit = stop_daemon(proc)
        if not daemon_exit["ok"]:
            print(f"daemon log tail:\n{_tail(log_path)}", file=sys.stderr)
    tmp.cleanup()
    load = {"start": list(load_start), "end": list(os.getloadavg())}
    report = build_report(args, final, status, events, interactions, estops, reference, daemon_exit, load)
    if args.json:
        print(json.dumps(report))
    else:
        print_table(report)
    return 0 if daemon_exit is None or daemon_exit["ok"] else 1


if __name__ == "__main__":
    sys.exit(main())
