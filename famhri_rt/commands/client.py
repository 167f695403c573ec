"""``famhri client``: talk to a running ``famhri serve`` daemon from the command line.

    famhri client status                                   # state, loop statistics, last fault, e-stops
    famhri client say "put this on that plate" --look fruit_1 --look plate_2 --wait
    famhri client say "put this on that plate" --look fruit_1 --look plate_2 --answers api --wait
    famhri client confirm ID yes                           # answer a pending question (from another terminal)
    famhri client cancel ID
    famhri client plan examples/plans/put_on_plate.json --wait
    famhri client estop ; famhri client reset
    famhri client events --count 5

``--url`` (default ``$FAMHRI_URL`` or http://127.0.0.1:8765) says where the
daemon listens; the token comes from ``--token-file`` (it wins) or
``$FAMHRI_TOKEN``. Every command takes ``--json`` (one JSON object; ``events``:
one per line). ``--wait`` follows an interaction or a run to its end: an
interaction's stages and questions are printed as they come (with ``--answers
api`` nobody is asked on this terminal: answer with ``famhri client confirm ID
yes|no``). Exit status: 0 on success, 1 when the daemon refused (a 4xx answer,
its detail printed), a plan did not verify, or a followed interaction or run
failed; 2 for usage errors, an unreadable file or token, or when the daemon
cannot be reached (the message says where it tried).
"""

from __future__ import annotations

import argparse
import json
import os
import sys
import time
from collections import Counter
from pathlib import Path
from typing import IO, Any

from famhri_rt.daemon_client import (DEFAULT_URL, DaemonClient, DaemonError, DaemonUnreachable, TokenError,
                                     describe_detail, resolve_token)

#: Seconds between two polls of ``--wait``.
POLL_S = 0.2
EXIT_OK, EXIT_REFUSED, EXIT_USAGE = 0, 1, 2


class UsageError(ValueError):
    """Bad local input (a plan file that cannot be read, conflicting options)."""


def register(subparsers: Any) -> None:
    """Add the ``client`` subcommand and its actions."""
    p = subparsers.add_parser("client", help="talk to a running famhri serve daemon",
                              description=__doc__, formatter_class=argparse.RawDescriptionHelpFormatter)
    p.add_argument("--url", default=os.environ.get("FAMHRI_URL", DEFAULT_URL),
                   help=f"the daemon's base URL (default $FAMHRI_URL or {DEFAULT_URL})")
    p.add_argument("--token-file", metavar="FILE", help="file holding the bearer token (wins over $FAMHRI_TOKEN)")
    p.add_argument("--timeout", type=float, default=10.0, metavar="S",
                   help="seconds to wait for an answer (default 10)")
    common = argparse.ArgumentParser(add_help=False)
    common.add_argument("--json", action="store_true", help="print JSON")
    actions = p.add_subparsers(dest="action", required=True, metavar="ACTION")
    actions.add_parser("status", parents=[common], help="the daemon's state and loop statistics")
    say = actions.add_parser("say", parents=[common], help="start an interaction of the synthetic user")
    say.add_argument("text", nargs="?", help="the spoken command")
    say.add_argument("--look", action="append", default=[], metavar="ID|table:X,Y",
                     help="what the user looks at, one per target, in order (repeat)")
    say.add_argument("--answers", choices=("user", "api"), default="user",
                     help="who answers questions: the synthetic user (default) or the API (famhri client confirm)")
    say.add_argument("--user-seed", type=int, default=0, help="the synthetic user's seed (default 0)")
    say.add_argument("--recording", metavar="PATH",
                     help="instead of TEXT: a recording or episode folder on the daemon's disk")
    say.add_argument("--wait", action="store_true", help="follow the interaction to its end")
    confirm = actions.add_parser("confirm", parents=[common], help="answer the pending question of an interaction")
    confirm.add_argument("id", help="interaction id")
    confirm.add_argument("answer", choices=("yes", "no"))
    cancel = actions.add_parser("cancel", parents=[common], help="stop an interaction (the arm brakes to rest)")
    cancel.add_argument("id", help="interaction id")
    show = actions.add_parser("interaction", parents=[common], help="an interaction's report so far")
    show.add_argument("id", help="interaction id")
    actions.add_parser("estop", parents=[common], help="emergency stop: brake to rest, refuse plans until reset")
    actions.add_parser("reset", parents=[common], help="clear the e-stop once the arm is at rest")
    plan = actions.add_parser("plan", parents=[common], help="verify a plan on the daemon and run it if it verifies")
    plan.add_argument("file", help="plan file (JSON, or an LLM answer with one JSON payload), or - for stdin")
    plan.add_argument("--wait", action="store_true", help="follow the run to its end")
    run = actions.add_parser("run", parents=[common], help="a plan run's progress and report")
    run.add_argument("id", help="run id")
    events = actions.add_parser("events", parents=[common], help="print the daemon's event stream")
    events.add_argument("--count", type=int, metavar="N", help="stop after N events (default: until interrupted)")
    scene = actions.add_parser("scene-reset", parents=[common], help="rebuild the simulated scene")
    scene.add_argument("--scenario", choices=("S1", "S2", "S3", "S4"), help="scenario (default: the daemon's)")
    scene.add_argument("--seed", type=int, help="layout seed (default: the daemon's)")
    episodes = actions.add_parser("episodes", parents=[common], help="the stored episodes, or one of them")
    episodes.add_argument("id", nargs="?", help="episode id")
    p.set_defaults(func=run_client)


def run_client(args: argparse.Namespace, out: IO[str] | None = None) -> int:
    """Run one client action; returns the exit status (see the module docstring)."""
    out = out or sys.stdout
    try:
        client = DaemonClient(args.url, resolve_token(args.token_file), timeout_s=args.timeout)
    except (TokenError, ValueError) as exc:
        return _fail(f"{exc}", EXIT_USAGE)
    try:
        with client:
            return ACTIONS[args.action](client, args, out)
    except DaemonUnreachable as exc:
        return _fail(str(exc), EXIT_USAGE)
    except DaemonError as exc:
        return _fail(f"the daemon refused ({exc.status}): {describe_detail(exc.detail)}", EXIT_REFUSED)
    except UsageError as exc:
        return _fail(str(exc), EXIT_USAGE)
    except KeyboardInterrupt:
        out.flush()
        return 130
    except BrokenPipeError:  # the reader went away (``famhri client events | head -3``): stop quietly
        if out is sys.stdout:
            os.dup2(os.open(os.devnull, os.O_WRONLY), sys.stdout.fileno())  # no second error at exit
        return EXIT_OK


def _fail(message: str, code: int) -> int:
    sys.stderr.write(f"famhri client: {message}\n")
    return code


def _emit(out: IO[str], value: Any) -> None:
    out.write(json.dumps(value) + "\n")
    out.flush()


# -- actions ------------------------------------------------------------------------------------------------------
def _status(client: DaemonClient, args: argparse.Namespace, out: IO[str]) -> int:
    s = client.status()
    if args.json:
        _emit(out, s)
        return EXIT_OK
    out.write(f"state {s.get('state')}{' (E-STOPPED)' if s.get('estopped') else ''}; interaction "
              f"{s.get('interaction') or '-'}; run {s.get('run') or '-'}"
              f"{'' if s.get('loop_alive', True) else '; the control loop is NOT running'}\n")
    where = (f"robot {s['robot']}, scene file {s.get('scene_file')}" if s.get("scene_file")
             else f"scene {s.get('scenario')} seed {s.get('seed')}")
    abort = f"; robot abort: {s['robot_abort']}" if s.get("robot_abort") else ""
    out.write(f"{where}; tick {s.get('tick')}; up {_num(s.get('uptime_s'), '.1f')} s{abort}\n")
    ticks = s.get("ticks") or {}
    out.write(f"loop: {_loop_line(ticks)}\n")
    if s.get("scheduling"):
        out.write(f"loop scheduling: {json.dumps(s['scheduling'])}\n")
    if ticks.get("pour"):
        out.write(f"pour: {_loop_line(ticks['pour'])}\n")
    fault = s.get("last_fault")
    out.write(f"last fault: {_fault_line(fault) if fault else '-'}\n")
    estops = s.get("estops") or []
    if estops:
        worst = max(int(e.get("ticks", 0)) for e in estops)
        out.write(f"e-stops: {len(estops)}, worst {worst} ticks from request to brake\n")
    return EXIT_OK


def _say(client: DaemonClient, args: argparse.Namespace, out: IO[str]) -> int:
    if args.recording is not None:
        if args.text is not None or args.look:
            raise UsageError("say: give either TEXT with --look, or --recording PATH, not both")
        interaction_id = client.replay_recording(args.recording)
    else:
        if not args.text:
            raise UsageError("say: give the spoken command, e.g. "
                             "say \"put this on that plate\" --look fruit_1 --look plate_2")
        if not args.look:
            raise UsageError("say: give one --look per target of the command (an object id or table:X,Y)")
        interaction_id = client.say(args.text, args.look, args.answers, args.user_seed)
    if not args.wait:
        if args.json:
            _emit(out, {"id": interaction_id})
        else:
            out.write(f"interaction {interaction_id} started (famhri client interaction {interaction_id})\n")
        return EXIT_OK
    if not args.json:
        out.write(f"interaction {interaction_id}\n")
    try:
        final = follow_interaction(client, interaction_id, out, quiet=args.json)
    except KeyboardInterrupt:
        sys.stderr.write(f"famhri client: stopped following interaction {interaction_id}; it goes on "
                         f"(famhri client cancel {interaction_id} stops it)\n")
        return 130
    if args.json:
        _emit(out, final)
    else:
        _print_interaction(final, out)
    return EXIT_OK if interaction_succeeded(final) else EXIT_REFUSED


def _confirm(client: DaemonClient, args: argparse.Namespace, out: IO[str]) -> int:
    answer = client.confirm(args.id, args.answer)
    _emit(out, answer) if args.json else out.write(f"answered {args.answer} to interaction {args.id}\n")
    return EXIT_OK


def _cancel(client: DaemonClient, args: argparse.Namespace, out: IO[str]) -> int:
    answer = client.cancel(args.id)
    _emit(out, answer) if args.json else out.write(f"interaction {args.id} cancelled\n")
    return EXIT_OK


def _interaction(client: DaemonClient, args: argparse.Namespace, out: IO[str]) -> int:
    d = client.interaction(args.id)
    if args.json:
        _emit(out, d)
    else:
        for stage in d.get("stages") or []:
            out.write(_stage_line(stage) + "\n")
        if d.get("question"):
            out.write(_question_line(args.id, d["question"]) + "\n")
        _print_interaction(d, out)
    return EXIT_OK


def _estop(client: DaemonClient, args: argparse.Namespace, out: IO[str]) -> int:
    answer = client.estop()
    if args.json:
        _emit(out, answer)
    else:
        out.write(f"e-stopped (request received at tick {answer.get('received_tick')}); "
                  "`famhri client reset` clears it\n")
    return EXIT_OK


def _reset(client: DaemonClient, args: argparse.Namespace, out: IO[str]) -> int:
    answer = client.reset()
    _emit(out, answer) if args.json else out.write("e-stop cleared\n")
    return EXIT_OK


def _plan(client: DaemonClient, args: argparse.Namespace, out: IO[str]) -> int:
    text = read_plan_text(args.file)
    answer = client.plan_text(text)
    if not answer.get("verified"):
        if args.json:
            _emit(out, answer)
        else:
            name = "<stdin>" if args.file == "-" else args.file
            for d in answer.get("diagnostics") or []:
                out.write(diagnostic_line(d, name) + "\n")
            out.write("refused: the plan did not verify\n")
        return EXIT_REFUSED
    run_id = str(answer.get("run"))
    if not args.wait:
        _emit(out, answer) if args.json else out.write(f"verified; run {run_id} started (famhri client run {run_id})\n")
        return EXIT_OK
    final = follow_run(client, run_id, out, quiet=args.json)
    if args.json:
        _emit(out, final)
    else:
        _print_run(final, out)
    return EXIT_OK if final.get("state") == "completed" else EXIT_REFUSED


def _run(client: DaemonClient, args: argparse.Namespace, out: IO[str]) -> int:
    d = client.run(args.id)
    _emit(out, d) if args.json else _print_run(d, out)
    return EXIT_OK


def _events(client: DaemonClient, args: argparse.Namespace, out: IO[str]) -> int:
    if args.count is not None and args.count < 1:
        raise UsageError("events: --count must be at least 1")
    seen = 0
    stream = client.events(timeout_s=None)
    try:
        for event in stream:
            if args.json:
                _emit(out, {"event": event.type, "data": event.data})
            else:
                data = event.data
                if isinstance(data, dict) and data.get("type") == event.type and "data" in data:
                    data = data["data"]  # the daemon wraps each event's payload with its type, time and sequence
                out.write(f"{event.type:<12} {json.dumps(data)}\n")
                out.flush()
            seen += 1
            if args.count is not None and seen >= args.count:
                break
    finally:
        stream.close()
    if args.count is not None and seen < args.count:
        return _fail(f"the daemon at {client.url} ended the event stream after {seen} of {args.count} events",
                     EXIT_USAGE)
    return EXIT_OK


def _scene_reset(client: DaemonClient, args: argparse.Namespace, out: IO[str]) -> int:
    answer = client.scene_reset(args.scenario, args.seed)
    _emit(out, answer) if args.json else out.write("scene rebuilt\n")
    return EXIT_OK


def _episodes(client: DaemonClient, args: argparse.Namespace, out: IO[str]) -> int:
    if args.id is not None:
        _emit(out, client.episode(args.id))
        return EXIT_OK
    episodes = client.episodes()
    if args.json:
        _emit(out, {"episodes": episodes})
    else:
        for e in episodes:
            out.write((e if isinstance(e, str) else json.dumps(e)) + "\n")
        out.write(f"({len(episodes)} episodes)\n")
    return EXIT_OK


ACTIONS = {"status": _status, "say": _say, "confirm": _confirm, "cancel": _cancel, "interaction": _interaction,
           "estop": _estop, "reset": _reset, "plan": _plan, "run": _run, "events": _events,
           "scene-reset": _scene_reset, "episodes": _episodes}


# -- following --------------------------------------------------------------------------------------------------
def follow_interaction(client: DaemonClient, interaction_id: str, out: IO[str], quiet: bool = False,
                       poll_s: float = POLL_S) -> dict[str, Any]:
    """Poll ``GET /interactions/{id}`` until ``done``, printing new stages and questions (to stderr when ``quiet``).

    A stage is new when its (name, target) has come more often than printed so
    far: the live list and the final report's list need not agree in order.
    """
    log = sys.stderr if quiet else out
    shown: Counter[tuple[Any, Any]] = Counter()  # stages printed, by (name, target)
    asked = None
    while True:
        d = client.interaction(interaction_id)
        here: Counter[tuple[Any, Any]] = Counter()
        for stage in d.get("stages") or []:  # the final report's list may hold more stages, in another order
            key = (stage.get("name"), stage.get("target")) if isinstance(stage, dict) else (str(stage), None)
            here[key] += 1
            if here[key] > shown[key]:
                log.write(_stage_line(stage) + "\n")
                shown[key] += 1
        question = d.get("question")
        if question and question != asked:
            log.write(_question_line(interaction_id, question) + "\n")
        asked = question
        log.flush()
        if d.get("done"):
            return d
        time.sleep(poll_s)


def follow_run(client: DaemonClient, run_id: str, out: IO[str], quiet: bool = False,
               poll_s: float = POLL_S) -> dict[str, Any]:
    """Poll ``GET /runs/{id}`` until ``done``, printing each change of state or step (to stderr when ``quiet``)."""
    log = sys.stderr if quiet else out
    shown: tuple[Any, Any, Any] | None = None
    while True:
        d = client.run(run_id)
        now = (d.get("state"), d.get("step"), d.get("steps_done"))
        if now != shown:
            shown = now
            log.write(f"  run {run_id}: {_progress(d)}\n")
            log.flush()
        if d.get("done"):
            return d
        time.sleep(poll_s)


def interaction_succeeded(d: dict[str, Any]) -> bool:
    """An ended interaction's verdict: its ``success`` when the daemon gives one, else no failure and no fault."""
    if d.get("state") in ("cancelled", "stopped", "failed") or d.get("error"):
        return False
    if "success" in d:
        return bool(d["success"])
    return d.get("failure") is None and not d.get("faults")


# -- reading and printing -----------------------------------------------------------------------------------------
def read_plan_text(file: str) -> str:
    """The plan's JSON text: the file (``-``: stdin) as it is when it is JSON, else its one JSON payload.

    Raises :class:`UsageError` naming the file (and the line and column) when it
    cannot be read or holds no JSON payload.
    """
    try:
        text = sys.stdin.read() if file == "-" else Path(file).read_text(encoding="utf-8-sig")
    except (OSError, UnicodeDecodeError) as exc:
        raise UsageError(f"cannot read the plan {file}: {exc}") from None
    try:
        json.loads(text)
        return text
    except ValueError:
        pass
    from famhri_rt.dsl.extract import Payload, extract

    found = extract(text)
    if not isinstance(found, Payload):
        raise UsageError(f"{file}:{found.line or 1}:{found.column or 1}: {found.message}")
    return json.dumps(found.value)


def diagnostic_line(d: Any, filename: str) -> str:
    """A linter diagnostic (its JSON form) as ``file:line:col: CODE severity [pointer]: message``."""
    if not isinstance(d, dict):
        return f"{filename}: {d}"
    return (f"{filename}:{d.get('line') or 1}:{d.get('column') or 1}: {d.get('code', '?')} "
            f"{d.get('severity', 'error')} "
            f"[{d.get('pointer', '')}]: {d.get('message', '')}")


def _num(x: Any, fmt: str) -> str:
    return format(x, fmt) if isinstance(x, (int, float)) else "-"


def _loop_line(t: dict[str, Any]) -> str:
    return (f"{t.get('count', 0)} ticks; lateness p50 {_num(t.get('lateness_p50_us'), '.0f')} us, p99 "
            f"{_num(t.get('lateness_p99_us'), '.0f')} us, max {_num(t.get('lateness_max_us'), '.0f')} us; "
            f"missed deadlines {t.get('missed_deadlines', '-')}; tick p50 {_num(t.get('tick_p50_us'), '.0f')} us, "
            f"p99 {_num(t.get('tick_p99_us'), '.0f')} us")


def _fault_line(f: Any) -> str:
    if not isinstance(f, dict):
        return str(f)
    where = f" at tick {f['tick']}" if f.get("tick") is not None else ""
    text = f.get("message") or f.get("detail") or ""
    values = ", ".join(f"{k} {v:.4g}" if isinstance(v, float) else f"{k} {v}"
                       for k, v in (f.get("values") or {}).items())
    return f"{f.get('code', '?')}{where}" + (f": {text}" if text else "") + (f" ({values})" if values else "")


def _stage_line(s: Any) -> str:
    if not isinstance(s, dict):
        return f"  {s}"
    target = f" (target {s['target']})" if "target" in s else ""
    return f"  {s.get('name', '?'):<11}{target:<12} {_num(s.get('ms'), '9.1f')} ms"


def _question_line(interaction_id: str, q: Any) -> str:
    if not isinstance(q, dict):
        return f"question: {q}"
    return (f"question: {q.get('text')} [{q.get('object')}] -> famhri client confirm {interaction_id} yes|no")


def _print_interaction(d: dict[str, Any], out: IO[str]) -> None:
    referred = d.get("referred") or []
    out.write(f"referred: {', '.join(json.dumps(r) for r in referred) or '-'}\n")
    for c in d.get("confirmations") or []:
        out.write(f"asked: {c.get('question')} [{c.get('object')}] -> {c.get('answer')}\n")
    plan = d.get("plan")
    if isinstance(plan, dict) and plan.get("steps"):
        out.write("plan: " + ", ".join(str(s.get("action")) + (f"({s['target']})" if isinstance(s.get("target"), str)
                                                              else "") for s in plan["steps"]) + "\n")
    for f in d.get("faults") or []:
        out.write(f"fault: {_fault_line(f)}\n")
    if not d.get("done"):
        out.write(f"state: {d.get('state')} (not done)\n")
    elif interaction_succeeded(d):
        out.write(f"SUCCESS ({d.get('state')})\n")
    else:
        reason = (d.get("failure") or d.get("error")
                  or ("cancelled" if d.get("state") == "cancelled" else "see faults and effects"))
        out.write(f"FAILED ({d.get('state')}): {reason}\n")


def _progress(d: dict[str, Any]) -> str:
    """``running, at step 1`` while a run runs (its ``step``), ``completed, 2 of 2 steps done`` once it ended."""
    if d.get("steps_done") is not None:
        of = f" of {d['steps']}" if isinstance(d.get("steps"), int) else ""
        return f"{d.get('state')}, {d['steps_done']}{of} steps done"
    return f"{d.get('state')}" + (f", at step {d['step']}" if d.get("step") is not None else "")


def _print_run(d: dict[str, Any], out: IO[str]) -> None:
    out.write(f"run {d.get('id')}: {_progress(d)}{': ' + str(d['error']) if d.get('error') else ''}\n")
    for f in d.get("faults") or []:
        out.write(f"fault: {_fault_line(f)}\n")
    metrics = d.get("metrics") or {}
    if metrics:
        out.write("metrics: " + ", ".join(f"{k} {v:.4g}" if isinstance(v, float) else f"{k} {v}"
                                          for k, v in metrics.items() if not isinstance(v, (dict, list))) + "\n")
