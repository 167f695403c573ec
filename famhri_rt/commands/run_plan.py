"""``famhri run-plan PLAN --scenario S3 --seed 1``: verify, execute on the simulated Panda, judge.

The plan is verified against the scene the simulation exports (scene checks
plus the kinematic pass); a plan with errors is refused before anything moves
(exit 1). Otherwise it runs in the control loop, and the intended effects are
judged by the simulation's predicates. Exit 0 only when the plan succeeded.

``--robot franka:HOST --arm fr3 --scene SCENE.json`` runs it on a Franka Research 3 through libfranka
(:mod:`famhri_rt.robots.franka_session`): the scene model comes from the file (a real robot has no ground
truth), the kinematic pass and the loop use the FR3's limits, the arm first makes a verified joint move to
the ready pose. There ``effects`` are not judged and ``success`` means completed without a fault; the
metrics add the libfranka figures (``reflexes``, ``success_rate_min``, ``missed_states``, our tick from
``readOnce`` to ``writeOnce``). The robot/arm pairs libfranka 0.21 cannot drive exit 2: ``franka`` with
``panda`` (a Panda needs libfranka 0.9), ``sim`` with ``fr3`` (the MuJoCo model has the Panda's ranges).
"""

from __future__ import annotations

import argparse
import json
import sys
from pathlib import Path
from typing import Any

from famhri_rt.dsl.analysis import analyse
from famhri_rt.dsl.render import to_text


def register(sub: argparse._SubParsersAction) -> None:  # type: ignore[type-arg]
    """Add the ``run-plan`` subcommand."""
    p = sub.add_parser("run-plan", help="verify a plan and run it on the simulated Panda")
    p.add_argument("plan", help="plan file (JSON, or an LLM answer with one JSON payload), or - for stdin")
    p.add_argument("--scenario", default="S3", choices=("S1", "S2", "S3", "S4"), help="scene (default S3)")
    p.add_argument("--seed", type=int, default=1, help="layout seed (default 1)")
    p.add_argument("--json", action="store_true", help="print one JSON object with the outcome")
    p.add_argument("--out", type=Path, help="write PNG plots (joints, TCP path, tick times) into this folder")
    p.add_argument("--viewer", action="store_true", help="show the MuJoCo viewer (needs a display; implies --realtime)")
    p.add_argument("--realtime", action="store_true", help="pace the loop to the wall clock")
    p.add_argument("--speed", type=float, default=None, help="TCP speed bound in m/s (default 0.25)")
    p.add_argument("--robot", default="sim", help="sim (default: the MuJoCo Panda) or franka:HOST (an FR3 through libfranka)")
    p.add_argument("--arm", choices=("panda", "fr3"), default=None, help="arm model (default: panda on sim, fr3 on franka)")
    p.add_argument("--scene", type=Path, help="scene model JSON (needed with --robot franka: a real robot has no ground truth)")
    p.add_argument("--realtime-config", choices=("ignore", "enforce"), default="ignore",
                   help="libfranka's RealtimeConfig: enforce refuses a kernel without PREEMPT_RT (default ignore)")
    p.set_defaults(func=run)


def _outcome(verified: bool, success: bool, verdicts: list[Any], diagnostics: list[Any], faults: list[Any],
             metrics: dict[str, Any]) -> dict[str, Any]:
    return {"verified": verified, "success": success, "effects": verdicts, "diagnostics": diagnostics,
            "faults": faults, "metrics": metrics}


def run(args: argparse.Namespace) -> int:
    """Run ``args.plan``; returns 0 on success, 1 on refusal or failure, 2 on usage errors."""
    from dataclasses import replace

    from famhri_rt.effects import intended_effects
    from famhri_rt.executor.config import ExecutorConfig
    from famhri_rt.executor.executor import Executor
    from famhri_rt.motion.limits import MotionLimits
    from famhri_rt.sim.backend import MujocoPanda
    from famhri_rt.sim.executor_channels import SimChannels
    from famhri_rt.sim.judge import Judge
    from famhri_rt.sim.world import build_world

    try:
        text = sys.stdin.read() if args.plan == "-" else Path(args.plan).read_text(encoding="utf-8-sig")
    except (OSError, UnicodeDecodeError) as exc:
        print(f"famhri run-plan: cannot read {args.plan}: {exc}", file=sys.stderr)
        return 2
    robot_choice = robot_option(args.robot, args.arm)
    if isinstance(robot_choice, str):
        print(f"famhri run-plan: {robot_choice}", file=sys.stderr)
        return 2
    host, arm = robot_choice
    cfg = ExecutorConfig(paced=args.realtime or args.viewer)
    if args.speed is not None:
        try:
            cfg = replace(cfg, motion=MotionLimits(v_max=args.speed).validate())
        except Exception as exc:  # MotionError: out of range
            print(f"famhri run-plan: --speed: {exc}", file=sys.stderr)
            return 2
    if host is not None:
        return _run_franka(args, text, host, replace(cfg, paced=True, cpu_time=True, arm=arm))
    print(f"building scenario {args.scenario} seed {args.seed} ...", file=sys.stderr)
    world = build_world(args.scenario, args.seed)
    channels = SimChannels(world)
    scene = channels.latest()
    name = "<stdin>" if args.plan == "-" else args.plan
    result, diags = _verify(args, text, scene, cfg)
    if result is None:
        return 1
    if result.diagnostics and not args.json:
        print(to_text(result.diagnostics, name))
    judge = Judge(world)
    robot = MujocoPanda(world)
    executor = Executor(robot, channels, channels, channels, cfg)
    viewer = _open_viewer(world) if args.viewer else None
    if viewer is not None:
        executor.on_tick.append(lambda k: viewer.sync() if k % 20 == 0 else None)
    print(f"executing {len(result.plan.steps)} steps ...", file=sys.stderr)
    run_result = executor.run(result.plan)
    if viewer is not None:
        viewer.close()
    verdicts = judge.judge(intended_effects(result.plan, scene, cfg.skills.geometry), completed=run_result.completed)
    success = run_result.completed and all(v.held for v in verdicts)
    m = run_result.metrics
    metrics = {k: m[k] for k in ("duration_s", "tracking_rms_mm", "tracking_max_mm", "tick_median_us", "tick_p99_us",
                                 "missed_deadlines", "min_distance_m", "realtime_factor")}
    metrics["missed_deadlines"] = int(metrics["missed_deadlines"])
    faults = [f.to_json() for f in run_result.faults]
    if executor.unplanned_contact:
        faults[-1]["contact"] = list(executor.unplanned_contact)
    if run_result.stop is not None:
        faults[-1]["stop"] = {"start_tick": run_result.stop.start_tick, "rest_tick": run_result.stop.rest_tick,
                              "violations": [v.to_json() for v in run_result.stop_violations]}
    if args.out is not None:
        from famhri_rt.executor.plots import write_plots

        for p in write_plots(run_result.recorder, args.out):
            print(f"wrote {p}", file=sys.stderr)
    if args.json:
        print(json.dumps(_outcome(True, success, [v.to_json() for v in verdicts], diags, faults, metrics)))
    else:
        for v in verdicts:
            print(f"{'ok  ' if v.held else 'FAIL'} {v.effect.describe()}")
        for f in faults:
            print(f"fault {f['code']} at tick {f['tick']}: {f['title']} {f['values']}")
        print(" ".join(f"{k}={v:.3g}" if isinstance(v, float) else f"{k}={v}" for k, v in metrics.items()))
        print("success" if success else "failed")
    return 0 if success else 1


def _verify(args: argparse.Namespace, text: str, scene: Any, cfg: Any) -> tuple[Any, list[dict[str, Any]]]:
    """The plan verified against ``scene`` (the static verifier and the kinematic pass under ``cfg.arm``'s
    limits) and its diagnostics; ``(None, diagnostics)`` when it is refused, which is printed here."""
    from famhri_rt.skills.reachability import ReachabilityCheck

    result = analyse(text, scene, extra_checks=[ReachabilityCheck(cfg.skills, arm=cfg.arm)])
    diags = [d.as_dict() for d in result.diagnostics]
    if result.ok and result.plan is not None:
        return result, diags
    if args.json:
        print(json.dumps(_outcome(False, False, [], diags, [], {})))
    else:
        print(to_text(result.diagnostics, "<stdin>" if args.plan == "-" else args.plan))
        print("refused: the plan has errors; nothing moved")
    return None, diags


def robot_option(robot: str, arm_name: str | None) -> tuple[str | None, Any] | str:
    """``(host or None, arm model)`` from ``--robot`` and ``--arm``, or the usage error (exit 2)."""
    from famhri_rt.safety.limits import arm_model

    if robot == "sim":
        if arm_name not in (None, "panda"):
            return "--robot sim drives the MuJoCo Panda, whose model has the Panda's ranges: --arm fr3 needs --robot franka:HOST"
        return None, arm_model("panda")
    if robot.startswith("franka:") and robot[len("franka:"):]:
        if arm_name == "panda":
            return ("--robot franka drives a Franka Research 3 through libfranka 0.21, which cannot drive a Panda "
                    "(it needs libfranka 0.9.x; see docs/franka.md): use --arm fr3")
        return robot[len("franka:"):], arm_model("fr3")
    return f"--robot must be sim or franka:HOST, got {robot!r}"


def _run_franka(args: argparse.Namespace, text: str, host: str, cfg: Any) -> int:
    """``run-plan`` on a Franka: verify against the scene file under the arm's limits, run, report."""
    from famhri_rt.dsl.scene_io import load_scene
    from famhri_rt.robots.franka import FrankaUnavailable
    from famhri_rt.robots.franka_session import franka_metrics, open_session
    from famhri_rt.robots.joint_move import JointMoveRefused
    from famhri_rt.speed_unit import measure_unit_us

    if args.scene is None:
        print("famhri run-plan: --robot franka needs --scene SCENE.json (a real robot has no ground-truth scene)",
              file=sys.stderr)
        return 2
    try:
        scene = load_scene(args.scene)
    except Exception as exc:  # SceneError, OSError: the message names the file and the field
        print(f"famhri run-plan: --scene: {exc}", file=sys.stderr)
        return 2
    result, diags = _verify(args, text, scene, cfg)
    if result is None:
        return 1
    unit = measure_unit_us()
    print(f"connecting to the FR3 at {host} ...", file=sys.stderr)
    try:
        session = open_session(host, scene, cfg.arm, args.realtime_config, cfg)
    except (FrankaUnavailable, ConnectionError, JointMoveRefused) as exc:
        print(f"famhri run-plan: {exc}", file=sys.stderr)
        return 2
    try:
        print(f"executing {len(result.plan.steps)} steps ...", file=sys.stderr)
        run_result = session.run(result.plan)
        log = session.arm.ticks
    finally:
        session.close()
    unit_end = measure_unit_us()
    unit_us = (unit + unit_end) / 2 if unit is not None and unit_end is not None else None
    m = run_result.metrics
    # no TCP probe on a real arm: tracking comes from the robot's q and q_d (franka_metrics)
    metrics: dict[str, Any] = {k: m[k] for k in ("duration_s", "missed_deadlines", "min_distance_m")}
    metrics["missed_deadlines"] = int(metrics["missed_deadlines"])
    metrics.update(franka_metrics(log, unit_us))
    metrics["reflexes"] = sum(f.code == "FLT526" for f in run_result.faults)
    metrics["scheduling"] = session.arm.scheduling
    faults = [f.to_json() for f in run_result.faults]
    success = run_result.completed and not faults
    if args.json:
        print(json.dumps(_outcome(True, success, [], diags, faults, metrics)))
    else:
        for f in faults:
            print(f"fault {f['code']} at tick {f['tick']}: {f['title']} {f.get('detail', '')}")
        print(" ".join(f"{k}={v:.3g}" if isinstance(v, float) else f"{k}={v}" for k, v in metrics.items()))
        print("completed" if success else "failed")
    return 0 if success else 1


def _open_viewer(world: Any) -> Any:
    """The passive MuJoCo viewer, or ``None`` (with a note) when there is no display."""
    import os

    if not os.environ.get("DISPLAY"):
        print("famhri run-plan: --viewer needs a display (DISPLAY is not set); running without it", file=sys.stderr)
        return None
    try:
        import mujoco.viewer

        return mujoco.viewer.launch_passive(world.model, world.data)
    except Exception as exc:  # no GL context, no GLFW
        print(f"famhri run-plan: cannot open the viewer ({exc}); running without it", file=sys.stderr)
        return None
