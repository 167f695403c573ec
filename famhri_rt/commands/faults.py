"""``famhri faults``: the fault-injection campaign against the simulated Panda.

Every fault type of the expectation table (:mod:`famhri_rt.faults.expectations`)
is injected once at each moment where it applies (rest, approach, grasp,
carry, place, pour) of ``put_then_pour`` and ``lift_and_turn`` on ``--seeds``
seeds from ``--first-seed`` (``--full``: all eight appendix commands), and
each case is judged against its row. ``--faults NAME,...`` picks fault types.
Cases run in ``--jobs N`` worker processes (default), or as Ray tasks with
``--ray`` (a local cluster of ``--jobs`` CPUs) or ``--ray ray://HOST:PORT``.

``--robot franka:HOST --arm fr3`` runs them on a Franka Research 3 through
libfranka instead (:mod:`famhri_rt.faults.run_case_franka`; on 127.0.0.1 the
campaign runs franka-sim itself): only the faults that act on the executor
(``request_stop`` and the loop injections: overruns, QP failure, non-finite
command; ``all`` means those), one case at a time (``--jobs 1``, no Ray),
effects not judged, and each case's codes, stop time and reflexes printed.

Prints one row per fault type (cases, as expected, worst stop time, limit
violations, unplanned contacts), every unexpected case with its reasons, and
the wall time; ``--json`` prints ``{"rows": [...], "wall_s": ...}`` instead.
``--out DIR`` writes ``faults.md`` (the table), ``heatmap.png`` (share as
expected, fault type x moment), ``cases.jsonl`` (every record, in case order;
``cases.partial.jsonl`` fills as cases finish) and, under
``cases/CASE_ID/``, the plots of ``famhri run-plan --out`` for every
unexpected case. Exit status: 0 when the campaign ran (whatever it found),
2 for bad input (unknown fault, bad count, Ray missing, a robot/arm pair or a
fault the Franka path does not take, --jobs > 1 or --ray on the Franka).
"""

from __future__ import annotations

import argparse
import json
import sys
import time
from pathlib import Path
from typing import Any


def register(subparsers: Any) -> None:
    """Add the ``faults`` subcommand."""
    p = subparsers.add_parser("faults", help="the fault-injection campaign on the simulated Panda or a Franka",
                              description=__doc__.split("\n\n")[0])
    p.add_argument("--seeds", type=int, default=2, metavar="N", help="seeds per plan (default 2)")
    p.add_argument("--first-seed", type=int, default=1, metavar="N", help="first seed (default 1)")
    p.add_argument("--faults", default="all", metavar="all|NAME,...", help="fault types (default all)")
    p.add_argument("--full", action="store_true", help="all 8 appendix commands instead of the two default plans")
    p.add_argument("--jobs", type=int, default=1, metavar="N", help="worker processes (or local Ray CPUs; default 1)")
    p.add_argument("--ray", nargs="?", const="", default=None, metavar="ADDRESS",
                   help="run one Ray task per case (a local cluster without ADDRESS, or ray://HOST:PORT)")
    p.add_argument("--robot", default="sim", help="sim (default: the MuJoCo Panda) or franka:HOST (an FR3 through libfranka)")
    p.add_argument("--arm", choices=("panda", "fr3"), default=None, help="arm model (default: panda on sim, fr3 on franka)")
    p.add_argument("--json", action="store_true", help="print one JSON object")
    p.add_argument("--out", metavar="DIR", help="write the table, the heat map, the records and unexpected cases' plots")
    p.set_defaults(func=run)


def _write_out(out: Path, records: list[Any], recorders: dict[str, Any], table: list[dict[str, Any]],
               wall_s: float) -> None:
    from famhri_rt.executor.plots import write_plots
    from famhri_rt.faults.report import heat_map, markdown_table, unexpected_lines

    out.mkdir(parents=True, exist_ok=True)
    md = markdown_table(table) + f"\n{len(records)} cases in {wall_s:.0f} s.\n"
    bad = unexpected_lines(records)
    if bad:
        md += "\nUnexpected cases:\n\n" + "".join(f"- {line}\n" for line in bad)
    (out / "faults.md").write_text(md, encoding="utf-8")
    (out / "cases.jsonl").write_text("".join(json.dumps(r.to_dict()) + "\n" for r in records), encoding="utf-8")
    heat_map(records, out / "heatmap.png")
    for case_id, rec in recorders.items():
        write_plots(rec, out / "cases" / case_id)


def _franka_target(args: argparse.Namespace, host: str, arm: Any, names: list[str]) -> tuple[Any, list[str]]:
    """The Franka target and its fault names; CampaignError (exit 2) for what the Franka path does not take."""
    from famhri_rt.faults.errors import CampaignError
    from famhri_rt.faults.run_case_franka import FRANKA_FAULTS, FrankaTarget

    if args.jobs != 1 or args.ray is not None:
        raise CampaignError("--robot franka runs one case at a time on one robot (franka-sim: one at a time on "
                            "its fixed port 1337): use --jobs 1 and no --ray")
    if args.faults.strip() == "all":
        names = list(FRANKA_FAULTS)
    other = [n for n in names if n not in FRANKA_FAULTS]
    if other:
        raise CampaignError(f"--robot franka: {other[0]} needs the simulated world (no ground truth on a robot); "
                            f"the Franka takes {', '.join(FRANKA_FAULTS)}")
    return FrankaTarget(host, arm), names


def franka_case_line(r: Any) -> dict[str, Any]:
    """One Franka case in brief: codes, stop time against the bound, reflexes, lost commands, verdict."""
    f = r.franka
    return {"case": r.case_id, "codes": r.codes, "latency_ticks": r.latency_ticks, "stop_s": r.stop_s,
            "stop_ticks": f.get("stop_ticks"), "stop_robot_s": f.get("stop_robot_s"), "bound_s": r.brake_bound_s,
            "limit_ratio": r.limit_ratio, "limit_violations": len(r.limit_violations), "reflexes": f.get("reflexes"),
            "missed_states": f.get("missed_states"), "sim_lost_commands": f.get("sim_lost_commands"),
            "part": f.get("part"), "as_expected": r.as_expected, "why": r.why}


def run(args: argparse.Namespace) -> int:
    """Run the campaign; returns the exit status."""
    from famhri_rt.faults.cases import fault_names, make_cases
    from famhri_rt.faults.campaign import run_campaign
    from famhri_rt.faults.errors import CampaignError
    from famhri_rt.faults.report import rows, text_table, unexpected_lines

    from famhri_rt.commands.run_plan import robot_option

    choice = robot_option(args.robot, args.arm)
    if isinstance(choice, str):
        sys.stderr.write(f"famhri faults: {choice}\n")
        return 2
    host, arm = choice
    franka = None
    try:
        if args.jobs < 1:
            raise CampaignError(f"--jobs must be >= 1, got {args.jobs}")
        names = fault_names(args.faults)
        if host is not None:
            franka, names = _franka_target(args, host, arm, names)
        cases = make_cases(names, args.seeds, args.first_seed, args.full)
    except CampaignError as exc:
        sys.stderr.write(f"famhri faults: {exc}\n")
        return 2
    if args.out:
        from dataclasses import replace

        cases = [replace(c, plots=True) for c in cases]
    where = f"on the Franka at {host}, one at a time" if franka is not None else (
        "Ray" if args.ray is not None else f"{args.jobs} job(s)")
    sys.stderr.write(f"famhri faults: {len(cases)} cases, {where}\n")
    t0 = time.perf_counter()
    try:
        records, recorders = run_campaign(cases, jobs=args.jobs, use_ray=args.ray is not None,
                                          ray_address=args.ray or None,
                                          stream=Path(args.out) / "cases.partial.jsonl" if args.out else None,
                                          franka=franka)
    except RuntimeError as exc:
        sys.stderr.write(f"famhri faults: {exc}\n")
        return 2
    wall_s = round(time.perf_counter() - t0, 1)
    table = rows(records)
    if args.out:
        _write_out(Path(args.out), records, recorders, table, wall_s)
    if args.json:
        out: dict[str, Any] = {"rows": table, "wall_s": wall_s}
        if franka is not None:
            out.update(robot=args.robot, arm=arm.name, cases=[franka_case_line(r) for r in records])
        print(json.dumps(out))
    else:
        print(text_table(table))
        if franka is not None:
            for r in records:
                c = franka_case_line(r)
                print(f"{c['case']}: {','.join(c['codes']) or 'completed'} stop {c['stop_s']} s (bound {c['bound_s']}) "
                      f"reflexes {c['reflexes']} lost {c['sim_lost_commands']} {'ok' if c['as_expected'] else 'UNEXPECTED'}")
        for line in unexpected_lines(records):
            print(f"unexpected: {line}")
        print(f"{len(records)} cases in {wall_s:.0f} s" + (" (--full)" if args.full else ""))
    return 0
