"""Print this machine's speed unit: one ``pink.solve_ik`` call with daqp on the Panda.

The measurement lives in :mod:`famhri_rt.speed_unit` (its docstring states the
problem); the benchmarks import it from here.

    python benchmarks/speed_unit.py [--calls 2000] [--json]
"""

from __future__ import annotations

import argparse
import json
import os
import sys
from dataclasses import asdict

from famhri_rt.speed_unit import MissingBenchExtra, SpeedUnit, load_average, measure_unit, measure_unit_us, p99

__all__ = ["MissingBenchExtra", "SpeedUnit", "load_average", "measure_unit", "measure_unit_us", "p99"]


def main(argv: list[str] | None = None) -> int:
    ap = argparse.ArgumentParser(description=__doc__.splitlines()[0])
    ap.add_argument("--calls", type=int, default=2000)
    ap.add_argument("--json", action="store_true", help="print one JSON object")
    args = ap.parse_args(argv)
    if args.calls < 1:
        print("speed_unit: --calls must be at least 1", file=sys.stderr)
        return 2
    try:
        unit = measure_unit(args.calls)
    except MissingBenchExtra as exc:
        print(f"speed_unit: {exc}", file=sys.stderr)
        return 2
    load = load_average()
    if args.json:
        print(json.dumps({**asdict(unit), "loadavg": load}))
    else:
        print(f"pink.solve_ik (daqp) on the Panda: median {unit.median_ms * 1e3:.1f} us, p99 {unit.p99_ms * 1e3:.1f} us "
              f"over {unit.calls} calls; load average {load[0]:.2f} {load[1]:.2f} {load[2]:.2f} on {os.cpu_count()} cores")
    return 0


if __name__ == "__main__":
    sys.exit(main())
