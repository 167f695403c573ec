"""Like-for-like cost of one diff-IK step: ours (OSQP) against pink + daqp.

Both track the same 10 cm circle (radius 0.05 m) at 0.25 m/s from the ready
pose, in the same process, interleaved tick by tick so machine load hits both
alike. Timed per tick:

- ours: ``DiffIK.step`` = Pinocchio FK + TCP Jacobian, QP value update
  (Hessian, gradient, bounds) and the warm-started OSQP solve; no collision rows;
- pink: ``Configuration.update`` (FK + Jacobians) and ``pink.solve_ik`` with
  daqp, a ``FrameTask`` on ``panda_hand_tcp`` and a ``PostureTask``, default
  configuration limits.

The reference generation and the integration ``q += dq dt`` are not timed.
Needs the benchmark extras ``pin-pink`` and ``daqp``. Prints medians and the
ratio ours / pink (target < 0.5); ``--json`` prints one object.
"""

from __future__ import annotations

import argparse
import json
import time

import numpy as np
import pinocchio as pin

from famhri_rt.ik import DiffIK, DiffIKConfig
from famhri_rt.kinematics import TCP_FRAME, PandaKinematics
from famhri_rt.motion import CircleReference
from famhri_rt.robot import READY_Q

DT = 0.001


def run(ticks: int, warmup: int) -> dict[str, float]:
    import pink
    from pink.tasks import FrameTask, PostureTask

    kin = PandaKinematics()
    ours = DiffIK(kin, DiffIKConfig(max_collision_rows=0))
    M0 = kin.tcp_pose(READY_Q)
    ref = CircleReference(M0.translation, M0.rotation, radius=0.05, speed=0.25, dt=DT)
    conf = pink.Configuration(kin.model, kin.model.createData(), READY_Q.copy())
    frame_task = FrameTask(TCP_FRAME, position_cost=1.0, orientation_cost=1.0)
    posture = PostureTask(cost=1e-3)
    posture.set_target(READY_Q)
    check = PandaKinematics()
    q, dq = READY_Q.copy(), np.zeros(7)
    t_ours, t_pink, e_ours, e_pink = [], [], [], []
    for k in range(ticks + warmup):
        r = ref.state
        t0 = time.perf_counter()
        res = ours.step(q, dq, r, READY_Q)
        t1 = time.perf_counter()
        ref.step()
        nxt = ref.state
        frame_task.set_target(pin.SE3(nxt.R, nxt.p))
        t2 = time.perf_counter()
        conf.update(conf.q)
        v = pink.solve_ik(conf, [frame_task, posture], DT, solver="daqp")
        t3 = time.perf_counter()
        dq = res.dq
        q = q + dq * DT
        conf.q = conf.q + v * DT
        if k >= warmup:
            t_ours.append(t1 - t0)
            t_pink.append(t3 - t2)
            e_ours.append(np.linalg.norm(check.tcp_pose(q).translation - nxt.p))
            e_pink.append(np.linalg.norm(check.tcp_pose(conf.q).translation - nxt.p))
    mo, mp = float(np.median(t_ours)), float(np.median(t_pink))
    return {"ticks": ticks, "ours_median_us": 1e6 * mo, "ours_p99_us": 1e6 * float(np.percentile(t_ours, 99)),
            "pink_median_us": 1e6 * mp, "pink_p99_us": 1e6 * float(np.percentile(t_pink, 99)),
            "ik_ratio_vs_pink": mo / mp, "ours_tracking_max_mm": 1e3 * max(e_ours),
            "pink_tracking_max_mm": 1e3 * max(e_pink)}


def main(argv: list[str] | None = None) -> int:
    ap = argparse.ArgumentParser(description=__doc__.splitlines()[0])
    ap.add_argument("--ticks", type=int, default=5000)
    ap.add_argument("--warmup", type=int, default=300)
    ap.add_argument("--json", action="store_true")
    args = ap.parse_args(argv)
    out = run(args.ticks, args.warmup)
    if args.json:
        print(json.dumps(out))
    else:
        print(f"ours (OSQP) : median {out['ours_median_us']:.1f} us, p99 {out['ours_p99_us']:.1f} us, "
              f"tracking max {out['ours_tracking_max_mm']:.3f} mm")
        print(f"pink (daqp) : median {out['pink_median_us']:.1f} us, p99 {out['pink_p99_us']:.1f} us, "
              f"tracking max {out['pink_tracking_max_mm']:.3f} mm")
        print(f"ratio ours/pink: {out['ik_ratio_vs_pink']:.3f} (target < 0.5)")
    return 0


if __name__ == "__main__":
    raise SystemExit(main())
