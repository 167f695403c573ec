"""How each fault type breaks the run, once its moment has come (the tick hook calls these).

World faults go through :mod:`famhri_rt.sim.faults`; sensor faults through
the :class:`~famhri_rt.sim.faults.FaultySensors` wrapper the executor reads;
loop faults through the executor's own injection table
(:mod:`famhri_rt.sim.loop_faults`: scripted compute times, QP failures,
non-finite commands, a perception dropout), keyed on the next tick
(on a loop the robot paces, :mod:`.paced_overrun` keeps the single overrun's
report); the external stop through ``Executor.request_stop``. Units: N, m, rad, s.

Each function takes the :class:`~.context.FaultContext` and records what it
did in ``ctx.detail`` (and the thing it put into the world, whose contacts
are the fault's own, in ``ctx.injected_thing``).
"""

from __future__ import annotations

import math

import numpy as np

from .context import FaultContext

#: Push variants of the light push (force N, link), cycled by the case's variant.
LIGHT_PUSHES: tuple[tuple[float, str], ...] = ((10.0, "panda_link7"), (40.0, "panda_link4"),
                                               (40.0, "panda_link7"), (10.0, "panda_link4"))
PUSH_DURATION_TICKS = 200  # 0.2 s at 1 kHz
HARD_PUSH_N = 100.0
#: Pad frictions of the slip, cycled by variant: the issue's 0.05 (the grip holds) and 0.002 (it does not).
SLIP_FRICTIONS: tuple[float, ...] = (0.05, 0.002)
OBSTACLE = "obstacle_1"
OBSTACLE_AHEAD_M = 0.12
TARGET_SHIFT_M = 0.05
DROPOUT_FACTOR = 3.0  # a dropout lasts this many times the stale-scene bound


def _sim_faults():  # type: ignore[no-untyped-def]
    from famhri_rt.sim import faults

    return faults


def pick_target(plan: str) -> str:
    """The object the plan's first pick goes for (the appendix plans pick ``cup_1`` or ``fruit_1`` first)."""
    return "cup_1" if plan == "lift_and_turn" else "fruit_1"


def moving(ctx: FaultContext) -> bool:
    """True while the TCP reference moves faster than 2 cm/s (an obstacle is only dropped ahead of motion)."""
    v = ctx.executor.ctrl.reference.state.v
    return float(np.linalg.norm(v)) > 0.02


def obstacle(ctx: FaultContext) -> None:
    """Drop the 10 cm box ``obstacle_1`` centred 0.12 m ahead of the reference, along its velocity."""
    ref = ctx.executor.ctrl.reference.state
    ahead = ref.p + OBSTACLE_AHEAD_M * ref.v / max(float(np.linalg.norm(ref.v)), 1e-9)
    pos = (float(ahead[0]), float(ahead[1]), float(ahead[2]))
    _sim_faults().drop_obstacle(ctx.world, OBSTACLE, pos)
    ctx.injected_thing = OBSTACLE
    ctx.detail.update(position_m=[round(v, 4) for v in pos])


def _push(ctx: FaultContext, force: float, link: str, across: bool = False) -> None:
    """Push ``link`` horizontally with ``force`` (N) for 0.2 s: in a seeded direction, or with ``across``
    perpendicular to the horizontal line from the base to the link (seeded sign), where the push loads the joints
    with its whole lever instead of pressing along the arm."""
    f = _sim_faults()
    if across:
        x, y = f.body_position(ctx.world, link)[:2]
        angle = math.atan2(y, x) + (0.5 * math.pi if ctx.rng.uniform() < 0.5 else -0.5 * math.pi)
    else:
        angle = float(ctx.rng.uniform(0.0, 2.0 * math.pi))
    vec = (force * math.cos(angle), force * math.sin(angle), 0.0)
    f.push(ctx.world, link, vec)
    ctx.later(PUSH_DURATION_TICKS, lambda: f.clear_push(ctx.world, link))
    ctx.detail.update(force_n=force, link=link, direction_deg=round(math.degrees(angle), 1), duration_s=0.2)


def push_light(ctx: FaultContext) -> None:
    """A horizontal push of 10 or 40 N on link 7 or 4 for 0.2 s (variant), in a seeded direction."""
    force, link = LIGHT_PUSHES[ctx.variant % len(LIGHT_PUSHES)]
    _push(ctx, force, link)


def push_hard(ctx: FaultContext) -> None:
    """A horizontal push of 100 N for 0.2 s: across the arm on link 7, or in a seeded direction on link 4
    (alternating by variant)."""
    link = ("panda_link7", "panda_link4")[ctx.variant % 2]
    _push(ctx, HARD_PUSH_N, link, across=link == "panda_link7")


def slip(ctx: FaultContext) -> None:
    """Drop the finger pads' sliding friction to 0.05, or to 0.002 (alternating by variant): at 0.002 the
    held object slips out."""
    mu = SLIP_FRICTIONS[ctx.variant % len(SLIP_FRICTIONS)]
    _sim_faults().set_grip_friction(ctx.world, mu)
    ctx.injected_thing = ctx.held_at_injection
    ctx.detail.update(friction=mu, held=ctx.held_at_injection)


def weak_joint(ctx: FaultContext) -> None:
    """Weaken joint 2 or 4 (alternating by variant) to 10 % of its torque limit."""
    j = (1, 3)[ctx.variant % 2]
    _sim_faults().weaken_joint(ctx.world, j, 0.1)
    ctx.detail.update(joint=j + 1, torque_scale=0.1)


def jammed_gripper(ctx: FaultContext) -> None:
    """The finger drive stops producing force (the fingers no longer follow the close)."""
    _sim_faults().jam_gripper(ctx.world)
    ctx.detail.update(jammed=True)


def moved_target(ctx: FaultContext) -> None:
    """Move the target 5 cm across the table (first free direction from a seeded one), upright, at rest."""
    from famhri_rt.sim.table import TABLE_X, TABLE_Y

    oid = pick_target(ctx.plan)
    scene = ctx.perception.inner.latest()
    target = scene.object(oid)
    assert target is not None
    pos, _ = ctx.world.object_pose(oid)
    r = 0.5 * target.horizontal_extent
    start = float(ctx.rng.uniform(0.0, 2.0 * math.pi))
    for i in range(16):
        a = start + i * math.pi / 8
        x, y = pos[0] + TARGET_SHIFT_M * math.cos(a), pos[1] + TARGET_SHIFT_M * math.sin(a)
        if not (TABLE_X[0] + r < x < TABLE_X[1] - r and TABLE_Y[0] + r < y < TABLE_Y[1] - r):
            continue
        if all(math.hypot(x - o.position[0], y - o.position[1]) > r + 0.5 * o.horizontal_extent + 0.01
               for o in scene.objects if o.id != oid):
            break
    _sim_faults().move_object(ctx.world, oid, (float(x), float(y), float(pos[2])), float(target.yaw))
    ctx.detail.update(object=oid, shift_m=TARGET_SHIFT_M, direction_deg=round(math.degrees(a) % 360, 1))


def target_out_of_reach(ctx: FaultContext) -> None:
    """Move the target to the far table corner on its side, (0.85, +-0.50) m: beyond the Panda's reach."""
    oid = pick_target(ctx.plan)
    pos, _ = ctx.world.object_pose(oid)
    xy = (0.85, 0.50 if pos[1] >= 0 else -0.50)
    _sim_faults().move_object(ctx.world, oid, (xy[0], xy[1], float(pos[2])))
    ctx.detail.update(object=oid, position_m=list(xy))


def sensor_bias(ctx: FaultContext) -> None:
    """Add 0.05 rad to the reading of one joint (cycled by variant)."""
    j = ctx.variant % 7
    ctx.sensors.q_bias[j] = 0.05
    ctx.detail.update(joint=j + 1, bias_rad=0.05)


def sensor_noise(ctx: FaultContext) -> None:
    """Gaussian noise of 1 mrad on every joint reading from now on."""
    ctx.sensors.q_noise = 0.001
    ctx.detail.update(sigma_rad=0.001)


def sensor_frozen(ctx: FaultContext) -> None:
    """The joint readings freeze at their current value."""
    ctx.sensors.freeze()
    ctx.detail.update(frozen=True)


def _loop():  # type: ignore[no-untyped-def]
    from famhri_rt.sim import loop_faults

    return loop_faults


def _overrun(ctx: FaultContext, kind: str) -> None:
    """Script the compute times (never a sleep); on a paced loop (the Franka) a scripted run of misses that
    ends on time is also reported, as in simulated time (:mod:`.paced_overrun`)."""
    from .paced_overrun import report_scripted_runs

    script = _loop().script_overrun(ctx.executor, kind, ctx.executor.k)
    paced = report_scripted_runs(ctx.executor)
    ctx.detail.update(ticks=len(script), compute_s=max(script.values()), **({"paced": True} if paced else {}))


def single_overrun(ctx: FaultContext) -> None:
    """The next tick's compute time is scripted to 1.5 dt (one miss, then on time)."""
    _overrun(ctx, "single")


def consecutive_misses(ctx: FaultContext) -> None:
    """The next ``max_consecutive_misses`` ticks are scripted to 1.5 dt each."""
    _overrun(ctx, "consecutive")


def hard_overrun(ctx: FaultContext) -> None:
    """The next tick's compute time is scripted to twice the hard bound."""
    _overrun(ctx, "hard")


def qp_failure(ctx: FaultContext) -> None:
    """The next tick's diff-IK result counts as failed."""
    _loop().fail_qp(ctx.executor, ctx.executor.k)
    ctx.detail.update(tick=ctx.executor.k)


def non_finite(ctx: FaultContext) -> None:
    """The next tick's joint command carries a NaN."""
    _loop().non_finite_command(ctx.executor, ctx.executor.k)
    ctx.detail.update(tick=ctx.executor.k)


def perception_dropout(ctx: FaultContext) -> None:
    """Perception delivers nothing new for three times the stale-scene bound (``scene_max_age``)."""
    ticks = int(round(DROPOUT_FACTOR * ctx.executor.cfg.scene_max_age / ctx.executor.cfg.dt))
    ctx.perception.drop(ticks)
    ctx.detail.update(dropout_s=ticks * ctx.executor.cfg.dt)


def request_stop(ctx: FaultContext) -> None:
    """An external stop through ``Executor.request_stop``."""
    ex = ctx.executor
    ex.request_stop(f"fault campaign: stop requested at tick {ex.k}")
    ctx.detail.update(requested_tick=ex.k)
