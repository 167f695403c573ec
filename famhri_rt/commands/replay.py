"""``famhri replay EPISODE``: run an episode's interaction again and say whether it came out the same.

The world is rebuilt from the episode's scenario and seed and set to its
stored start state; the pipeline runs on the episode's recording (glasses
frames rendered from that state), the agents' recorded answers and the
recorded confirmation answers, and the plan executes on the simulated Panda
(simulated time). Printed: whether the same referred objects, plan (numbers
within 5 mm) and outcome (success, failure stage, faults, confirmations) came
out (``--json``: one object). ``--rerun FILE.rrd`` also writes a Rerun
recording (needs ``rerun-sdk``: ``pip install famhri-rt[viz]``). Exit status:
0 when all three are the same, 1 when one differs, 2 for a bad episode folder
(the message names the missing file) or a missing ``rerun-sdk``.
"""

from __future__ import annotations

import argparse
import json
import sys
from typing import Any


def register(subparsers: Any) -> None:
    """Add the ``replay`` subcommand."""
    p = subparsers.add_parser("replay", help="run an episode again and compare", description=__doc__.split("\n\n")[0])
    p.add_argument("episode", metavar="EPISODE", help="an episode folder (famhri interact --out, famhri serve)")
    p.add_argument("--tol", type=float, default=0.005, metavar="M",
                   help="tolerance on plan numbers and table points, m (default 0.005)")
    p.add_argument("--rerun", metavar="FILE.rrd", help="also write a Rerun recording of the replay")
    p.add_argument("--json", action="store_true", help="print one JSON object")
    p.set_defaults(func=run)


def _print(d: dict[str, Any]) -> None:
    for key in ("referred", "plan", "outcome"):
        c = d[key]
        print(f"{key:<9} {'same' if c['same'] else 'DIFFERENT: ' + c['why']}")
    for m in d["agents"]:
        why = f" ({m['reason']})" if m.get("reason") else ""
        print(f"agent {m['agent']} attempt {m['attempt']}: {m['how']}{why}")
    for n in d["notes"]:
        print(f"note: {n}")
    print("SAME" if d["same"] else "DIFFERENT")


def run(args: argparse.Namespace) -> int:
    """Replay one episode; returns the exit status."""
    from famhri_rt.replay import EpisodeError, replay

    if not args.tol >= 0:
        sys.stderr.write(f"famhri replay: --tol must be >= 0 m, got {args.tol}\n")
        return 2
    if args.rerun:
        from famhri_rt.replay.rerun_recording import RerunMissing, check_rerun

        try:
            check_rerun()
        except RerunMissing as exc:
            sys.stderr.write(f"famhri replay: {exc}\n")
            return 2
    try:
        result = replay(args.episode, tol_m=args.tol)
    except EpisodeError as exc:
        sys.stderr.write(f"famhri replay: {exc}\n")
        return 2
    try:
        d = result.to_json()
        if args.rerun:
            from famhri_rt.replay.rerun_recording import write_rerun

            try:
                d["rerun"] = str(write_rerun(result, args.rerun))
            except OSError as exc:
                sys.stderr.write(f"famhri replay: cannot write {args.rerun}: {exc}\n")
                return 2
    finally:
        result.close()
    if args.json:
        print(json.dumps(d, default=str))
    else:
        _print(d)
        if args.rerun:
            print(f"rerun: {d['rerun']}")
    return 0 if result.same else 1
