"""Fuzz every reader of outside data: 0 tracebacks, no input over 1 s, no memory blow-up.

    python benchmarks/fuzz.py [--n 100000] [--target NAME[,NAME...]] [--seed 0] [--json] [--out DIR]
                              [--memory-every K] [--max-s S] [--list] [--replay FILE]

For each target (``--list`` names them; see ``famhri_rt/fuzz/targets/``) it
feeds ``--n`` generated and mutated inputs, input ``i`` fixed by ``--seed`` and
``i``, and prints: inputs, tracebacks, slowest input (ms), peak traced memory of
one input (MB), hangs (over 1 s), blow-ups (over 256 MB), clear errors and
answers. ``--json`` prints ``{"targets": {NAME: {"inputs", "tracebacks",
"slowest_ms", "peak_mb", ...}}, "load_avg": [...], ...}``. ``--out DIR`` saves
each failing input as ``DIR/NAME/SEED-I.ext`` with a note; ``--replay FILE``
feeds one saved input again and prints what happened. Exit 1 when any target
had a traceback, hang or blow-up.

Time is the CPU time of each input (the hang bound, 1 s, applies to it, so that
the other jobs of a shared machine do not count); the slowest wall time and the
load average are printed with it. Memory is the growth of the peak resident set
during each input and, for every K-th input (``--memory-every K``, default 10),
the peak traced by :mod:`tracemalloc` in a second, untimed run.
"""

from __future__ import annotations

import argparse
import json
import os
import platform
import sys
from pathlib import Path

from famhri_rt.fuzz import HANG_S, MEMORY_LIMIT_MB, all_targets, feed_one, run_target
from famhri_rt.fuzz.workspace import Workspace


def _progress(total: int, name: str):  # type: ignore[no-untyped-def]
    try:
        from tqdm import tqdm
    except ImportError:  # pragma: no cover - tqdm is optional
        return None, None
    bar = tqdm(total=total, desc=f"{name:>18}", unit="in", file=sys.stderr, leave=True, mininterval=1.0,
               disable=None if sys.stderr.isatty() else False)
    return bar, bar.update


def main(argv: list[str] | None = None) -> int:
    targets = all_targets()
    p = argparse.ArgumentParser(description=__doc__.split("\n\n")[0])
    p.add_argument("--n", type=int, default=100_000, help="inputs per target (default 100000)")
    p.add_argument("--target", help=f"comma-separated targets (default all: {', '.join(targets)})")
    p.add_argument("--seed", type=int, default=0, help="seed of the inputs (default 0)")
    p.add_argument("--json", action="store_true", help="print one JSON object")
    p.add_argument("--out", type=Path, help="save failing inputs under this folder")
    p.add_argument("--memory-every", type=int, default=10, metavar="K",
                   help="also run every K-th input under tracemalloc (default 10; 0: resident-set growth only)")
    p.add_argument("--max-s", type=float, help="stop each target after this many seconds (inputs says how far it got)")
    p.add_argument("--list", action="store_true", help="list the targets and exit")
    p.add_argument("--replay", type=Path, help="feed this one saved input to --target and print the verdict")
    args = p.parse_args(argv)
    if args.list:
        for name, t in targets.items():
            print(f"{name:<20} {t.summary}")
        return 0
    names = [n.strip() for n in args.target.split(",")] if args.target else list(targets)
    unknown = [n for n in names if n not in targets]
    if unknown:
        p.error(f"unknown target(s) {', '.join(unknown)}; --list names them")
    if args.n < 0:
        p.error("--n must be >= 0")
    if args.replay is not None:
        if len(names) != 1:
            p.error("--replay needs exactly one --target")
        t = targets[names[0]]
        if t.setup is not None:
            t.setup()
        ws = Workspace()
        try:
            v = feed_one(t, args.replay.read_bytes(), ws, trace_memory=args.memory_every > 0)
        finally:
            ws.close()
        print(f"{names[0]}: {v.kind} in {v.ms:.1f} ms CPU ({v.wall_ms:.1f} ms wall), {v.peak_mb:.2f} MB\n{v.detail}")
        return 0 if v.kind in ("answer", "error") else 1
    rows = {}
    for name in names:
        bar, update = _progress(args.n, name)
        stats = run_target(targets[name], args.n, seed=args.seed, out=args.out, memory_every=args.memory_every,
                           progress=update, max_s=args.max_s)
        if bar is not None:
            bar.close()
        rows[name] = stats.row()
        if not args.json:
            print(f"{name:<20} inputs {stats.inputs:>7}  tracebacks {stats.tracebacks:>3}  hangs {stats.hangs:>3}  "
                  f"blowups {stats.blowups:>3}  slowest {stats.slowest_ms:7.1f} ms CPU (#{stats.slowest_input}; "
                  f"{stats.slowest_wall_ms:.0f} ms wall)  "
                  f"peak {stats.peak_mb:7.2f} MB  errors {stats.errors:>7}  answers {stats.answers:>7}  "
                  f"({stats.wall_s:.0f} s)", flush=True)
            if stats.first_failure:
                print(f"{'':<20} first failure: {stats.first_failure}", flush=True)
    load = os.getloadavg()
    bad = sum(r["tracebacks"] + r["hangs"] + r["blowups"] for r in rows.values())  # type: ignore[operator]
    if args.json:
        print(json.dumps({"targets": rows, "seed": args.seed, "n": args.n, "hang_s": HANG_S,
                          "memory_limit_mb": MEMORY_LIMIT_MB, "load_avg": [round(x, 2) for x in load],
                          "cpus": os.cpu_count(), "python": platform.python_version()}))
    else:
        print(f"load average {load[0]:.2f} {load[1]:.2f} {load[2]:.2f} on {os.cpu_count()} cores; "
              f"{bad} failing inputs" + (f", saved under {args.out}" if args.out and bad else ""))
    return 1 if bad else 0


if __name__ == "__main__":
    sys.exit(main())
