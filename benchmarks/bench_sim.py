"""Simulator figures: physics step time, render time, joint tracking error.

    python benchmarks/bench_sim.py            # S4 seed 0, 3 s of arm motion per case
    python benchmarks/bench_sim.py --quick    # shorter runs

Prints (medians over every step or frame of the run):

* ``mj_step`` of S4 with the arm moving (a joint-space sinusoid around the
  ready pose, fingers open), objects resting (sleeping on, the default), the
  same with sleeping off, and while a cup is tilted so that the spheres are
  flowing (the most contacts the scenes have);
* render time per frame of the robot camera (1280 x 720) and the glasses
  (1408 x 1408): RGB, depth, segmentation;
* joint tracking error of the servos (max over joints and time) on that
  sinusoid, with and without an inverse-dynamics feed-forward torque.

Timing figures belong here, not in tests (the machine is shared).
"""

from __future__ import annotations

import os

os.environ.setdefault("MUJOCO_GL", "egl")

import argparse  # noqa: E402
import sys  # noqa: E402
import time  # noqa: E402
from pathlib import Path  # noqa: E402

import mujoco  # noqa: E402
import numpy as np  # noqa: E402

sys.path.insert(0, str(Path(__file__).resolve().parents[1] / "tests" / "sim"))
from sim_scripted import hold, pick_up, tilt  # noqa: E402

from famhri_rt.robot import READY_Q, JointCommand  # noqa: E402
from famhri_rt.sim.backend import MujocoPanda  # noqa: E402
from famhri_rt.sim.render import Renderer, place_glasses  # noqa: E402
from famhri_rt.sim.cameras import HeadPose  # noqa: E402
from famhri_rt.sim.world import World, build_world  # noqa: E402

AMPLITUDE = np.array([0.35, 0.3, 0.35, 0.35, 0.5, 0.5, 0.7])  # rad
FREQUENCY = np.array([0.40, 0.35, 0.45, 0.40, 0.55, 0.50, 0.60])  # Hz


def sinusoid(t: float) -> tuple[np.ndarray, np.ndarray, np.ndarray]:
    """Reference q, dq, ddq: ready pose plus per-joint sines, faded in over the first second."""
    w = 2 * np.pi * FREQUENCY
    x = min(t, 1.0)
    s = 10 * x**3 - 15 * x**4 + 6 * x**5
    ds = 30 * x**2 - 60 * x**3 + 30 * x**4
    dds = 60 * x - 180 * x**2 + 120 * x**3
    if t >= 1.0:
        ds = dds = 0.0
    sin, cos = np.sin(w * t), np.cos(w * t)
    q = READY_Q + s * AMPLITUDE * sin
    dq = ds * AMPLITUDE * sin + s * AMPLITUDE * w * cos
    ddq = dds * AMPLITUDE * sin + 2 * ds * AMPLITUDE * w * cos - s * AMPLITUDE * w * w * sin
    return q, dq, ddq


def inverse_dynamics(world: World, scratch: mujoco.MjData, q: np.ndarray, dq: np.ndarray,
                     ddq: np.ndarray) -> np.ndarray:
    """``M(q) ddq + c(q, dq)`` of the arm joints minus gravity (compensated by the model), N m."""
    m, r = world.model, world.robot
    scratch.qpos[:] = world.data.qpos
    scratch.qvel[:] = 0.0
    scratch.qacc[:] = 0.0
    scratch.qpos[r.qpos], scratch.qvel[r.dof], scratch.qacc[r.dof] = q, dq, ddq
    mujoco.mj_inverse(m, scratch)
    return scratch.qfrc_inverse[r.dof] - scratch.qfrc_gravcomp[r.dof]


def run_sinusoid(world: World, seconds: float, feedforward: bool = False) -> tuple[np.ndarray, float]:
    """Track the sinusoid; returns per-step ``mj_step`` wall times (s) and the max tracking error (rad)."""
    robot = MujocoPanda(world)
    scratch = mujoco.MjData(world.model)
    times, worst = [], 0.0
    for k in range(int(seconds / robot.dt)):
        q, dq, ddq = sinusoid(k * robot.dt)
        tau = inverse_dynamics(world, scratch, q, dq, ddq) if feedforward else None
        robot.write_command(JointCommand(q=q, dq=dq, tau_ff=tau))
        t0 = time.perf_counter()
        robot.step()
        times.append(time.perf_counter() - t0)
        q_next, _, _ = sinusoid((k + 1) * robot.dt)
        worst = max(worst, float(np.abs(robot.read_state().q - q_next).max()))
    return np.asarray(times), worst


def step_times_while_pouring(seed: int) -> np.ndarray:
    """``mj_step`` wall times (s) of the 2.4 s tilt and 1 s hold of a scripted pour."""
    world = build_world("S4", seed)
    robot = MujocoPanda(world)
    _, tcp, psi = pick_up(robot, world, "cup_1", lift=0.15, below_top=0.02)
    times: list[float] = []
    original = world.step

    def timed(n: int = 1) -> None:
        t0 = time.perf_counter()
        original(n)
        times.append(time.perf_counter() - t0)

    world.step = timed  # type: ignore[method-assign]
    q = tilt(robot, world, psi, tcp, -135.0)
    hold(robot, q, 1.0)
    return np.asarray(times)


def render_times(world: World, frames: int) -> dict[str, float]:
    """Median wall time (s) per frame for each camera and image kind."""
    out = {}
    place_glasses(world, HeadPose(0.55, 0.5, 50.0, 45.0))
    with Renderer(world) as r:
        for cam in ("robot", "glasses"):
            for kind in ("rgb", "depth", "segmentation"):
                fn = getattr(r, kind)
                fn(cam)  # warm up the context
                ts = []
                for _ in range(frames):
                    t0 = time.perf_counter()
                    fn(cam)
                    ts.append(time.perf_counter() - t0)
                out[f"{cam} {kind}"] = float(np.median(ts))
    return out


def main() -> int:
    """Run every measurement and print the figures."""
    parser = argparse.ArgumentParser(description=__doc__, formatter_class=argparse.RawDescriptionHelpFormatter)
    parser.add_argument("--seed", type=int, default=0)
    parser.add_argument("--quick", action="store_true", help="1.5 s runs and 5 frames")
    args = parser.parse_args()
    seconds, frames = (1.5, 5) if args.quick else (3.0, 15)

    print(f"MuJoCo {mujoco.__version__}, S4 seed {args.seed}, {seconds} s of arm motion per case")
    t, err = run_sinusoid(build_world("S4", args.seed), seconds)
    print(f"mj_step, S4, arm moving, objects resting (sleep on):  median {np.median(t) * 1e6:7.1f} us"
          f"  p99 {np.percentile(t, 99) * 1e6:7.1f} us")
    t_off, _ = run_sinusoid(build_world("S4", args.seed, sleep=False), seconds)
    print(f"mj_step, S4, arm moving, sleep off:                  median {np.median(t_off) * 1e6:7.1f} us"
          f"  p99 {np.percentile(t_off, 99) * 1e6:7.1f} us")
    t_pour = step_times_while_pouring(args.seed)
    print(f"mj_step, S4, cup tilting, spheres flowing:           median {np.median(t_pour) * 1e6:7.1f} us"
          f"  p99 {np.percentile(t_pour, 99) * 1e6:7.1f} us")
    _, err_ff = run_sinusoid(build_world("S4", args.seed), seconds, feedforward=True)
    peak_v = float(np.abs(AMPLITUDE * 2 * np.pi * FREQUENCY).max())
    print(f"joint tracking error, sinusoid up to {peak_v:.2f} rad/s: max {err * 1e3:.2f} mrad servo only, "
          f"{err_ff * 1e3:.2f} mrad with inverse-dynamics feed-forward")
    for name, value in render_times(build_world("S4", args.seed), frames).items():
        print(f"render {name:22s} median {value * 1e3:6.1f} ms per frame")
    return 0


if __name__ == "__main__":
    raise SystemExit(main())
