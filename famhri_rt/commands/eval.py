"""``famhri eval``: the paper's evaluation with the synthetic user and the simulated Panda, beside the paper's table.

Runs ``--trials`` seeds of each scenario protocol (``--scenarios``, default
S1-S4, 25 seeds each) and/or of the paper's per-command rows (``--commands
paper`` for all 21, or a comma list of row keys; 5 seeds each by default),
with ``--ablation`` as the command processing (``full``, ``keyword``,
``fixed3``, ``tree``; see :mod:`famhri_rt.evaluation.ablation`). Seeds run from
``--first-seed``; ``--jobs N`` worker processes, or ``--ray [ADDRESS]``.

Prints the table (success %, median interaction time, processing time by
stage, execution time) beside the paper's, the ablation line and every
failure with its stage; ``--json`` prints one object instead.
``--out DIR`` writes ``results.md``, ``chart.png``, ``summary.json``,
``trials.jsonl`` and the failed trials' episodes under ``episodes/``.
Exit status: 0 when the campaign ran, 2 for bad input (an unknown scenario or
row, Ray missing).
"""

from __future__ import annotations

import argparse
import json
import sys
from pathlib import Path
from typing import Any

from famhri_rt.agents import BACKENDS

SCENARIO_KEYS = ("S1", "S2", "S3", "S4")
ABLATION_NAMES = ("full", "keyword", "fixed3", "tree")


def register(subparsers: Any) -> None:
    """Add the ``eval`` subcommand."""
    p = subparsers.add_parser("eval", help="the paper's evaluation on the simulated Panda, beside the paper's table",
                              description=__doc__.split("\n\n")[0])
    p.add_argument("--scenarios", metavar="S1,S2,...", help="scenario protocols (default S1,S2,S3,S4 unless --commands)")
    p.add_argument("--commands", metavar="paper|ROW,...", help="per-command rows: 'paper' for all 21, or row keys")
    p.add_argument("--trials", type=int, metavar="N", help="seeds per group (default 25 per scenario, 5 per row)")
    p.add_argument("--first-seed", type=int, default=1, metavar="N", help="first seed (default 1)")
    p.add_argument("--jobs", type=int, default=1, metavar="N", help="worker processes (default 1)")
    p.add_argument("--ray", nargs="?", const="", default=None, metavar="ADDRESS",
                   help="run one Ray task per trial (ray.init(ADDRESS); a local cluster without ADDRESS)")
    p.add_argument("--backend", choices=BACKENDS, default="embedded", help="language backend (default embedded)")
    p.add_argument("--ablation", choices=ABLATION_NAMES, default="full", help="command processing (default full)")
    p.add_argument("--json", action="store_true", help="print one JSON object")
    p.add_argument("--out", metavar="DIR", help="write the table, the chart and the failed episodes under DIR")
    p.set_defaults(func=run)


def _keys(args: argparse.Namespace) -> list[tuple[str, int]]:
    """(template key, trials) of every group asked for; ``ValueError`` for an unknown name."""
    from famhri_rt.evaluation import ROWS

    rows = [t.key for t in ROWS]
    out: list[tuple[str, int]] = []
    scen = args.scenarios if args.scenarios is not None else (None if args.commands else ",".join(SCENARIO_KEYS))
    for s in [x.strip() for x in (scen or "").split(",") if x.strip()]:
        if s not in SCENARIO_KEYS:
            raise ValueError(f"--scenarios: unknown scenario {s!r}; choose from {', '.join(SCENARIO_KEYS)}")
        out.append((s, args.trials or 25))
    names = [x.strip() for x in (args.commands or "").split(",") if x.strip()]
    for c in rows if names == ["paper"] else names:
        if c not in rows:
            raise ValueError(f"--commands: unknown row {c!r}; 'paper' or any of {', '.join(rows)}")
        out.append((c, args.trials or 5))
    if args.trials is not None and args.trials < 1:
        raise ValueError("--trials must be >= 1")
    return out


def run(args: argparse.Namespace) -> int:
    """Run the campaign; returns the exit status."""
    from famhri_rt.evaluation.report import chart, markdown_table, summarise, text_table
    from famhri_rt.evaluation.run import Job, run_jobs

    try:
        groups = _keys(args)
    except ValueError as exc:
        sys.stderr.write(f"famhri eval: {exc}\n")
        return 2
    out = Path(args.out) if args.out else None
    episodes = str(out / "episodes") if out else None
    jobs = [Job(key, seed, args.ablation, args.backend, episodes)
            for key, n in groups for seed in range(args.first_seed, args.first_seed + n)]
    try:
        results = run_jobs(jobs, n_jobs=args.jobs, ray_address=args.ray or None, use_ray=args.ray is not None)
    except RuntimeError as exc:
        sys.stderr.write(f"famhri eval: {exc}\n")
        return 2
    summary = summarise(results, args.ablation)
    if out is not None:
        out.mkdir(parents=True, exist_ok=True)
        (out / "results.md").write_text(markdown_table(summary), encoding="utf-8")
        (out / "summary.json").write_text(json.dumps(summary, indent=1), encoding="utf-8")
        (out / "trials.jsonl").write_text("".join(json.dumps(r) + "\n" for r in results), encoding="utf-8")
        chart(summary, out / "chart.png")
    print(json.dumps(summary) if args.json else text_table(summary))
    return 0
