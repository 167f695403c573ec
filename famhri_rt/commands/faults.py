"""``famhri faults``: the fault-injection campaign against the simulated Panda.

Every fault type of the expectation table (:mod:`famhri_rt.faults.expectations`)
is injected once at each moment where it applies (rest, approach, grasp,
carry, place, pour) of ``put_then_pour`` and ``lift_and_turn`` on ``--seeds``
seeds from ``--first-seed`` (``--full``: all eight appendix commands), and
each case is judged against its row. ``--faults NAME,...`` picks fault types.
Cases run in ``--jobs N`` worker processes (default), or as Ray tasks with
``--ray`` (a local cluster of ``--jobs`` CPUs) or ``--ray ray://HOST:PORT``.

Prints one row per fault type (cases, as expected, worst stop time, limit
violations, unplanned contacts), every unexpected case with its reasons, and
the wall time; ``--json`` prints ``{"rows": [...], "wall_s": ...}`` instead.
``--out DIR`` writes ``faults.md`` (the table), ``heatmap.png`` (share as
expected, fault type x moment), ``cases.jsonl`` (every record, in case order;
``cases.partial.jsonl`` fills as cases finish) and, under
``cases/CASE_ID/``, the plots of ``famhri run-plan --out`` for every
unexpected case. Exit status: 0 when the campaign ran (whatever it found),
2 for bad input (unknown fault, bad count, Ray missing).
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
    p = subparsers.add_parser("faults", help="the fault-injection campaign on the simulated Panda",
                              description=__doc__.split("\n\n")[0])
    p.add_argument("--seeds", type=int, default=2, metavar="N", help="seeds per plan (default 2)")
    p.add_argument("--first-seed", type=int, default=1, metavar="N", help="first seed (default 1)")
    p.add_argument("--faults", default="all", metavar="all|NAME,...", help="fault types (default all)")
    p.add_argument("--full", action="store_true", help="all 8 appendix commands instead of the two default plans")
    p.add_argument("--jobs", type=int, default=1, metavar="N", help="worker processes (or local Ray CPUs; default 1)")
    p.add_argument("--ray", nargs="?", const="", default=None, metavar="ADDRESS",
                   help="run one Ray task per case (a local cluster without ADDRESS, or ray://HOST:PORT)")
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


def run(args: argparse.Namespace) -> int:
    """Run the campaign; returns the exit status."""
    from famhri_rt.faults.cases import fault_names, make_cases
    from famhri_rt.faults.campaign import run_campaign
    from famhri_rt.faults.errors import CampaignError
    from famhri_rt.faults.report import rows, text_table, unexpected_lines

    try:
        if args.jobs < 1:
            raise CampaignError(f"--jobs must be >= 1, got {args.jobs}")
        cases = make_cases(fault_names(args.faults), args.seeds, args.first_seed, args.full)
    except CampaignError as exc:
        sys.stderr.write(f"famhri faults: {exc}\n")
        return 2
    if args.out:
        from dataclasses import replace

        cases = [replace(c, plots=True) for c in cases]
    sys.stderr.write(f"famhri faults: {len(cases)} cases, {'Ray' if args.ray is not None else f'{args.jobs} job(s)'}\n")
    t0 = time.perf_counter()
    try:
        records, recorders = run_campaign(cases, jobs=args.jobs, use_ray=args.ray is not None,
                                          ray_address=args.ray or None,
                                          stream=Path(args.out) / "cases.partial.jsonl" if args.out else None)
    except RuntimeError as exc:
        sys.stderr.write(f"famhri faults: {exc}\n")
        return 2
    wall_s = round(time.perf_counter() - t0, 1)
    table = rows(records)
    if args.out:
        _write_out(Path(args.out), records, recorders, table, wall_s)
    if args.json:
        print(json.dumps({"rows": table, "wall_s": wall_s}))
    else:
        print(text_table(table))
        for line in unexpected_lines(records):
            print(f"unexpected: {line}")
        print(f"{len(records)} cases in {wall_s:.0f} s" + (" (--full)" if args.full else ""))
    return 0
