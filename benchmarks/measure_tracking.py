"""Joint tracking error of the simulated Panda under normal runs and injected faults.

For each case the appendix command runs with the tracking monitor disarmed
(bound = infinity) while a hook records, every tick, the joint tracking error
``e_k = max_j |q_measured - q_commanded|`` (rad). Printed per case: the largest
``e_k`` and the largest value that persisted ``N`` ticks in a row (the largest
running minimum over ``N`` ticks) for N = 3, 5, 10, and the largest
``max_j |f_j|`` of the per-joint error low-passed with the monitor's time
constant (``f += (dt / tau) (e - f)``, ``ema``), the quantity the monitor
bounds: no false alarm needs ``bound > ema`` of every normal case, detection
needs ``ema > bound`` of every faulty one. This is how
``famhri_rt.safety.tracking``'s bound was chosen.

    python benchmarks/measure_tracking.py [--cases normal,noise,push10,...] [--seed 1] [--json]
"""

from __future__ import annotations

import argparse
import json
import os
import sys
import time
from collections.abc import Callable

os.environ.setdefault("MUJOCO_GL", "egl")

import numpy as np  # noqa: E402

from famhri_rt.appendix import COMMANDS  # noqa: E402
from famhri_rt.dsl.analysis import analyse  # noqa: E402
from famhri_rt.executor.config import ExecutorConfig  # noqa: E402
from famhri_rt.executor.executor import Executor  # noqa: E402
from famhri_rt.safety.tracking import TRACKING_TAU  # noqa: E402
from famhri_rt.sim import faults  # noqa: E402
from famhri_rt.sim.backend import MujocoPanda  # noqa: E402
from famhri_rt.sim.executor_channels import SimChannels  # noqa: E402
from famhri_rt.sim.world import build_world  # noqa: E402

PERSIST = (1, 3, 5, 10)
TRACKING_DT = 0.001


def _persisted(e: np.ndarray, n: int) -> float:
    """Largest value that ``e`` exceeded on ``n`` consecutive ticks (max of the running minimum)."""
    if e.size < n:
        return 0.0
    w = np.lib.stride_tricks.sliding_window_view(e, n)
    return float(w.min(axis=1).max())


def run_case(command: str, seed: int, fault: str) -> dict[str, object]:
    """Run ``command`` on ``seed`` with ``fault`` injected at the first carry (or lift); returns the figures."""
    world = build_world(COMMANDS[command][0], seed)
    ch = SimChannels(world)
    robot = MujocoPanda(world)
    backend = robot
    noisy = fault.startswith("noise")  # "noise" alone or "noise+<fault>"
    fault = fault.removeprefix("noise").removeprefix("+") or ("noise" if noisy else fault)
    if noisy or fault.startswith("bias"):
        backend = faults.FaultySensors(robot, q_noise=0.001 if noisy else 0.0, seed=seed)
    cfg = ExecutorConfig(tracking_bound=float("inf"), stale_ticks=10**9)
    ex = Executor(backend, ch, ch, ch, cfg)  # type: ignore[arg-type]
    scene = ch.latest()
    plan = analyse(json.dumps(COMMANDS[command][1](scene)), scene).plan
    errors: list[np.ndarray] = []
    state: dict[str, int] = {}
    action = _action(world, backend, fault)

    def hook(k: int) -> None:
        errors.append(ex.measured.q - ex.last.command.q)
        seg = ex.segment
        if "start" not in state and seg is not None and seg.name in ("carry", "lift") and ex.ctrl.reference.state.v @ ex.ctrl.reference.state.v > 0.005:
            state["start"] = k
            action(True)
        if state.get("start") is not None and "end" not in state and k >= state["start"] + 200 and fault.startswith("push"):
            state["end"] = k
            action(False)
        if fault not in ("normal", "noise") and state.get("start") is not None and k == state["start"] + 1000:
            ex.request_stop("measured 1 s after the injection")  # what follows adds nothing

    ex.on_tick.append(hook)
    t0 = time.perf_counter()
    res = ex.run(plan)
    signed = np.asarray(errors).reshape(-1, 7)
    e = np.abs(signed).max(axis=1)
    out: dict[str, object] = {"command": command, "seed": seed, "fault": ("noise+" if noisy and fault != "noise" else "") + fault, "completed": res.completed,
                              "faults": [f.code for f in res.faults], "wall_s": round(time.perf_counter() - t0, 1),
                              "injected_tick": state.get("start")}
    for n in PERSIST:
        out[f"e{n}_mrad"] = round(1e3 * _persisted(e, n), 3)
    f, alpha, worst, joint = np.zeros(7), TRACKING_DT / TRACKING_TAU, 0.0, 0
    for row in signed:
        f += alpha * (row - f)
        m = float(np.max(np.abs(f)))
        if m > worst:
            worst, joint = m, int(np.argmax(np.abs(f))) + 1
    out["ema_mrad"], out["ema_joint"] = round(1e3 * worst, 3), joint
    return out


def _action(world, backend, fault: str) -> Callable[[bool], None]:  # type: ignore[no-untyped-def]
    if fault.startswith("push"):  # push<N>_<link>_<axis>
        _, rest = fault.split("push", 1)
        force, link, axis = rest.split("_")
        vec = [0.0, 0.0, 0.0]
        vec["xyz".index(axis[-1])] = float(force) * (-1.0 if axis.startswith("-") else 1.0)
        return lambda on: faults.push(world, f"panda_{link}", tuple(vec)) if on else faults.clear_push(world)  # type: ignore[arg-type]
    if fault.startswith("weak"):  # weak<joint 1-based>
        j = int(fault[4:]) - 1
        return lambda on: faults.weaken_joint(world, j, 0.1 if on else 1.0)
    if fault.startswith("bias"):  # bias<joint 1-based>
        j = int(fault[4:]) - 1

        def bias(on: bool) -> None:
            if on:
                b = np.zeros(7)
                b[j] = 0.05
                backend.q_bias = b
        if not isinstance(backend, faults.FaultySensors):
            raise SystemExit("bias needs FaultySensors")
        return bias
    return lambda on: None


def main() -> int:
    ap = argparse.ArgumentParser(description=__doc__.split("\n\n")[0])
    ap.add_argument("--commands", default=",".join(sorted(COMMANDS)))
    ap.add_argument("--faults", default="normal")
    ap.add_argument("--seed", type=int, default=1)
    ap.add_argument("--json", action="store_true")
    args = ap.parse_args()
    rows = []
    for fault in args.faults.split(","):
        for command in args.commands.split(","):
            r = run_case(command, args.seed, fault)
            rows.append(r)
            print(json.dumps(r), file=sys.stderr, flush=True)
    print(f"load average {os.getloadavg()[0]:.2f}", file=sys.stderr)
    if args.json:
        print(json.dumps(rows))
    else:
        for r in rows:
            print(f"{r['fault']:>18} {r['command']:>18}  " + "  ".join(f"e{n}={r[f'e{n}_mrad']:.2f}" for n in PERSIST)
                  + f"  ema={r['ema_mrad']:.2f} (joint {r['ema_joint']})  mrad  {r['faults']}")
    return 0


if __name__ == "__main__":
    raise SystemExit(main())
