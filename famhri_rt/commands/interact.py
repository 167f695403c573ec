"""``famhri interact``: one interaction of a synthetic user with the simulated Panda.

The user wears the glasses, says ``--say`` and looks at each ``--look`` (one per
target without ``same_as``, in order of first mention: an object id or
``table:X,Y`` in metres) while saying its word; the pipeline hears, fuses,
aligns, confirms, plans and executes. Success: every ``--expect KIND:ARGS``
holds (see :mod:`famhri_rt.interaction.expectations`), or, without it, the
referred objects equal the looks and the plan's effects hold. Prints the
stages with their times, the referred objects, the plan and the outcome
(``--json``: one object). ``--out DIR`` writes the episode. Exit status: 0 on
success, 1 on failure, 2 for bad input (an unknown object, a wrong number of
looks, a bad expectation).
"""

from __future__ import annotations

import argparse
import json
import sys
from typing import Any

from famhri_rt.agents import BACKENDS
from famhri_rt.agents.errors import AgentError
from famhri_rt.interaction.expectations import parse_expect


def register(subparsers: Any) -> None:
    """Add the ``interact`` subcommand."""
    p = subparsers.add_parser("interact", help="one synthetic-user interaction with the simulated Panda",
                              description=__doc__.split("\n\n")[0])
    p.add_argument("--scenario", default="S3", choices=("S1", "S2", "S3", "S4"), help="scene layout (default S3)")
    p.add_argument("--seed", type=int, default=1, help="scene seed (default 1)")
    p.add_argument("--say", required=True, help="the spoken command")
    p.add_argument("--look", action="append", default=[], metavar="ID|table:X,Y",
                   help="what the user means, one per target, in order (repeat)")
    p.add_argument("--expect", action="append", default=[], metavar="KIND:ARGS",
                   help="an effect that must hold, e.g. on:fruit_1,plate_2 (repeat)")
    p.add_argument("--pattern", choices=("G1", "G2", "G3", "G4"), help="one gaze pattern for every target")
    p.add_argument("--rate", type=float, default=10.0, help="eye-tracking rate in Hz (default 10)")
    p.add_argument("--neighbour", type=int, action="append", default=[], metavar="K",
                   help="look k (0-based) at a neighbour during the word (C4)")
    p.add_argument("--away", type=int, action="append", default=[], metavar="K",
                   help="look k (0-based) away from every object during the word (C2)")
    p.add_argument("--user-seed", type=int, default=0, help="the synthetic user's seed (default 0)")
    p.add_argument("--backend", choices=BACKENDS, default="embedded", help="language backend (default embedded)")
    p.add_argument("--no-execute", action="store_true", help="stop after planning")
    p.add_argument("--out", metavar="DIR", help="write the episode under DIR")
    p.add_argument("--json", action="store_true", help="print one JSON object")
    p.set_defaults(func=run)


def _print(result: Any) -> None:
    d = result.to_json()
    for s in d["stages"]:
        t = f" (target {s['target']})" if "target" in s else ""
        print(f"  {s['name']:<11}{t:<12} {s['ms']:9.1f} ms")
    print(f"referred: {', '.join(json.dumps(r) for r in d['referred']) or '-'}")
    for c in d["confirmations"]:
        print(f"asked: {c['question']} [{c['object']}] -> {c['answer']}")
    if d["plan"]:
        print("plan: " + ", ".join(s["action"] + (f"({s['target']})" if isinstance(s.get("target"), str) else "")
                                   for s in d["plan"]["steps"]))
    for e in d["effects"]:
        print(f"effect: {e['effect']}: {'held' if e['held'] else 'NOT held'}")
    print(f"interaction {d['interaction_time_s']:.2f} s, processing {d['processing_ms']:.0f} ms, "
          f"execution {d['execution_s']:.2f} s")
    print("SUCCESS" if d["success"] else f"FAILED: {d['failure'] or 'an intended effect does not hold'}")


def run(args: argparse.Namespace) -> int:
    """Run one interaction; returns the exit status."""
    from famhri_rt.sim.user.options import UserOptions
    from famhri_rt.trial import Agents, TrialSpec, parse_look, run_trial

    try:
        looks = [parse_look(x) for x in args.look]
        if not looks:
            raise ValueError("give one --look per target of the command (an object id or table:X,Y)")
        from famhri_rt.sim.world import build_world  # only to check the expectations' ids

        ids = list(build_world(args.scenario, args.seed).object_ids)
        expect = [parse_expect(x, ids) for x in args.expect] or None
        options = UserOptions(rate_hz=args.rate, pattern=args.pattern, neighbour_looks=tuple(args.neighbour),
                              away_looks=tuple(args.away))
        options.check()
        agents = Agents(args.backend)
        spec = TrialSpec(args.scenario, args.seed, args.say, looks, expect, args.user_seed, options,
                         execute=not args.no_execute)
        result = run_trial(spec, agents, out_dir=args.out)
    except (ValueError, AgentError) as exc:
        sys.stderr.write(f"famhri interact: {exc}\n")
        return 2
    if args.json:
        print(json.dumps(result.to_json()))
    else:
        _print(result)
        if result.episode:
            print(f"episode: {result.episode}")
    return 0 if result.success else 1
