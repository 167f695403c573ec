"""The per-tick fast paths give what the plain computations give: exact lower
bounds below FCL's distances, the same witnesses along a moving arm (and a refreshed scene), damper
rows equal to the point-Jacobian rows, the strided joint-placement view and the one-product
capsule poses, reused obstacles of an unchanged scene, the cached forward kinematics, and the
vectorised bounds, filter and monitors."""

from __future__ import annotations

import fcl
import numpy as np
import pytest
from famhri_rt.dsl.scene import Scene, SceneObject, Workspace
from famhri_rt.safety.limits import FR3_ARM, PANDA, PANDA_ARM, ArmModel
from famhri_rt.safety.monitors import JointMonitor

from famhri_rt.collision import (
    DistanceField,
    object_obstacle,
    panda_proxies,
    scene_obstacles,
    table_obstacle,
)
from famhri_rt.collision.distances import _capsule_object, _fcl_pair, capsule_shape, coal_pair
from famhri_rt.collision.segments import point_segment_distance_sq, segment_distance
from famhri_rt.ik import DamperRows, DiffIKConfig
from famhri_rt.ik.bounds import JointVelocityBounds
from famhri_rt.kinematics import PandaKinematics
from famhri_rt.motion import JointFilter, ScaledJointLimits
from famhri_rt.robot import READY_Q


def _capsule(a: np.ndarray, b: np.ndarray, r: float) -> fcl.CollisionObject:
    from famhri_rt.collision.distances import _capsule_transform

    return fcl.CollisionObject(fcl.Capsule(r, float(np.linalg.norm(b - a))), _capsule_transform(a, b))


def test_segment_distance_is_a_lower_bound_of_fcl_and_matches_sampling(rng: np.random.Generator) -> None:
    for _ in range(300):
        p1, q1, p2, q2 = rng.normal(size=(4, 3)) * 0.2
        if rng.random() < 0.2:  # near-parallel segments
            q2 = p2 + (q1 - p1) * rng.uniform(0.5, 1.5) + rng.normal(size=3) * 1e-7
        r1, r2 = rng.uniform(0.01, 0.08, 2)
        d = segment_distance(p1.tolist(), q1.tolist(), p2.tolist(), q2.tolist())
        s = np.linspace(0.0, 1.0, 201)
        sampled = np.linalg.norm((p1 + s[:, None] * (q1 - p1))[:, None] - (p2 + s[:, None] * (q2 - p2))[None], axis=2)
        assert d <= sampled.min() + 1e-6 and d > sampled.min() - 1e-2  # near-parallel rounding; the grid
        d_fcl, _, _ = _fcl_pair(_capsule(p1, q1, r1), _capsule(p2, q2, r2))
        if d_fcl > 0.0:
            assert d - r1 - r2 <= d_fcl + 1e-6  # never above FCL's distance (but by near-parallel rounding)
            assert d_fcl - (d - r1 - r2) < 2e-3  # FCL's GJK runs up to ~1.4 mm above the exact distance


def test_segment_distance_of_degenerate_segments() -> None:
    p = [0.0, 0.0, 0.0]
    assert segment_distance(p, p, [1.0, 0.0, 0.0], [1.0, 0.0, 0.0]) == pytest.approx(1.0)
    assert segment_distance(p, p, [1.0, -1.0, 0.0], [1.0, 1.0, 0.0]) == pytest.approx(1.0)
    assert segment_distance([0.0, -1.0, 0.0], [0.0, 1.0, 0.0], [0.0, 0.0, 2.0], [0.0, 0.0, 2.0]) == pytest.approx(2.0)


def test_point_segment_bound_never_exceeds_fcl(rng: np.random.Generator) -> None:
    a, b = rng.normal(size=(6, 3)) * 0.2, rng.normal(size=(6, 3)) * 0.2
    c = rng.normal(size=(5, 3)) * 0.3
    d = b - a
    dist = np.sqrt(point_segment_distance_sq(c, a, d, 1.0 / np.einsum("ij,ij->i", d, d)))
    for o in range(5):
        ball = fcl.CollisionObject(fcl.Sphere(0.03), fcl.Transform(np.eye(3), c[o]))
        for k in range(6):
            d_fcl, _, _ = _fcl_pair(_capsule(a[k], b[k], 0.02), ball)
            assert dist[o, k] - 0.05 <= d_fcl + 1e-6


def _objects(rng: np.random.Generator, near: list[np.ndarray] | None = None) -> list[SceneObject]:
    """Five blocks and cylinders, at random or within about 10 cm of the points ``near``."""
    def where(i: int) -> tuple[float, ...]:
        if near:
            return tuple(near[i % len(near)] + rng.normal(0.0, 0.07, 3))
        return (rng.uniform(0.25, 0.6), rng.uniform(-0.3, 0.3), rng.uniform(0.05, 0.4))

    return [SceneObject(id=f"o{i}", category="block", shape="cylinder" if i % 2 else "box", position=where(i),
                        size=(0.06, 0.06, 0.1), yaw=rng.uniform(-1, 1)) for i in range(5)]


def _scene(rng: np.random.Generator, objs: list[SceneObject] | None = None) -> list:
    return [table_obstacle(0.0)] + [object_obstacle(o) for o in (objs or _objects(rng))]


def _nudged(rng: np.random.Generator, objs: list[SceneObject]) -> list[SceneObject]:
    """The same objects a few millimetres and degrees away (a perception refresh)."""
    return [o.model_copy(update={"position": tuple(np.asarray(o.position) + rng.normal(0.0, 0.004, 3)),
                                 "yaw": o.yaw + rng.normal(0.0, 0.05)}) for o in objs]


def test_advanced_bounds_miss_no_pair_along_a_moving_arm(rng: np.random.Generator) -> None:
    """Brute force (FCL on every pair) against the field, tick after tick of a smooth
    motion (the bounds carried from tick to tick) with a jump, an opening gripper and
    a scene refreshed every 10 ticks with the objects slightly moved (bounds carried over)."""
    kin = PandaKinematics()
    field = DistanceField(kin, panda_proxies())
    q0, q1 = READY_Q, np.clip(READY_Q + rng.normal(0.0, 0.6, 7), kin.q_min, kin.q_max)
    objs = _objects(rng, [kin.tcp_pose(q0 + s * (q1 - q0)).translation for s in (0.2, 0.5, 0.8)])
    obs = _scene(rng, objs)
    kinds = set()
    for k, s in enumerate(np.linspace(0.0, 1.0, 120)):
        if k % 10 == 9:
            objs = _nudged(rng, objs)
            obs = _scene(rng, objs)
        q = q0 + s * (q1 - q0) if k != 60 else np.clip(READY_Q + rng.normal(0.0, 0.6, 7), kin.q_min, kin.q_max)
        width = 0.08 * (1.0 - s)
        kin.update(q)
        exclude = frozenset({"o1"}) if 40 <= k < 80 else frozenset()
        found = {(w.robot, w.other): w.distance for w in field.witnesses(obs, width, exclude)}
        pc = field.poser.pose(width)
        expected = {}
        for i, name in enumerate(pc.names):
            cap = capsule_shape(pc, i)
            for ob in obs:
                if ob.id in exclude or (ob.is_table and name in ("panda_link0", "panda_link1")):
                    continue
                d, _, _ = coal_pair(*cap, ob.shape, ob.placement)
                if d < field.influence:
                    expected[(name, ob.id)] = d
        for i, j in field.self_pairs:
            d, _, _ = coal_pair(*capsule_shape(pc, i), *capsule_shape(pc, j))
            if d < field.influence:
                expected[(pc.names[i], pc.names[j])] = d
        assert set(found) == set(expected), k
        for key, d in expected.items():  # the same capsule, framed differently about its axis: GJK's tolerance
            assert found[key] == pytest.approx(d, abs=1e-5)
        kinds |= {"self" if o.startswith("panda") else "table" if o == "__table__" else "object" for _, o in found}
    assert kinds >= {"self", "object"}


@pytest.mark.parametrize("kernel", [False, True])
def test_damper_rows_equal_the_point_jacobian_rows(rng: np.random.Generator, kernel: bool) -> None:
    """Both the numpy path and the compiled row kernel (into the buffer it is bound to)."""
    kin = PandaKinematics()
    field = DistanceField(kin, panda_proxies())
    out = DamperRows.empty(5)
    if kernel:
        field.use_row_kernel(out)
    obs = _scene(rng)
    seen_self, counts = False, set()
    for _ in range(60):
        kin.update(np.clip(READY_Q + rng.normal(0.0, 0.6, 7), kin.q_min, kin.q_max))
        ws = field.witnesses(obs, 0.04)
        seen_self |= any(w.other_frame is not None for w in ws)
        reference = sorted(field.rows(ws), key=lambda r: r.distance)[:5]
        rows = field.damper_rows(field.arrays, 5, out)
        assert rows.count == len(reference)
        counts.add(rows.count)
        for k, r in enumerate(reference):
            assert rows.distance[k] == r.distance
            np.testing.assert_allclose(rows.rate[k], r.distance_rate_row(), atol=1e-12)
    assert seen_self and len(counts) > 2


def test_row_kernel_hands_touching_witnesses_to_the_numpy_path() -> None:
    """Coinciding witness points: the normal comes from the centres (numpy path), in both."""
    kin = PandaKinematics()
    kin.update(READY_Q)
    fields = [DistanceField(kin, panda_proxies()) for _ in range(2)]
    outs = [DamperRows.empty(4), DamperRows.empty(4)]
    fields[1].use_row_kernel(outs[1])
    for field, out in zip(fields, outs):
        w = field.arrays
        w.clear()
        p = kin.tcp_pose(READY_Q).translation
        w.add(0.0, p.copy(), p.copy(), 9, -1, "o", p + np.array([0.0, 0.0, -0.1]))
        w.add(0.01, p.copy(), p + np.array([0.0, 0.0, -0.01]), 3, -1, "o", p)
        w.flush()
        field.damper_rows(w, 4, out)
    assert outs[0].count == outs[1].count == 2
    np.testing.assert_allclose(outs[1].rate[:2], outs[0].rate[:2], atol=1e-12)
    assert np.abs(outs[1].rate[0]).max() > 0.0


def test_joint_placement_view_follows_pinocchio(rng: np.random.Generator) -> None:
    kin = PandaKinematics()
    field = DistanceField(kin, panda_proxies())
    G = field.poser.placements()
    assert field.poser._G is not None  # the strided view, not the copying fallback
    for _ in range(5):
        kin.update(np.clip(READY_Q + rng.normal(0.0, 0.5, 7), kin.q_min, kin.q_max))
        for j, M in enumerate(kin.data.oMi):
            np.testing.assert_array_equal(G[j, :3].T, M.rotation)
            np.testing.assert_array_equal(G[j, 3], M.translation)


def test_update_is_skipped_only_for_the_same_configuration() -> None:
    kin = PandaKinematics()
    kin.update(READY_Q)
    p0 = kin.data.oMf[kin.tcp_id].translation.copy()
    q = READY_Q.copy()
    q[0] += 0.3
    kin.update(q)
    assert not np.allclose(kin.data.oMf[kin.tcp_id].translation, p0)
    q[0] -= 0.3  # same values, another array: the cached pass is reused and correct
    kin.update(q)
    np.testing.assert_array_equal(kin.data.oMf[kin.tcp_id].translation, p0)
    J = kin.tcp_jacobian(READY_Q)
    np.testing.assert_array_equal(J, kin.tcp_jacobian(READY_Q.copy()))


def test_bounds_into_equals_the_bounds(rng: np.random.Generator) -> None:
    bounds = JointVelocityBounds(DiffIKConfig())
    lo, hi = np.zeros(7), np.zeros(7)
    for _ in range(2000):
        q = rng.uniform(PANDA.q_min - 0.1, PANDA.q_max + 0.1)
        if rng.random() < 0.5:
            q = np.clip(q, PANDA.q_min + 0.5, PANDA.q_max - 0.5)
        dq = rng.normal(0.0, 1.5, 7)
        l_ref, h_ref, relaxed = bounds(q, dq)
        assert bounds.into(q, dq, lo, hi) == relaxed
        np.testing.assert_array_equal(lo, l_ref)
        np.testing.assert_array_equal(hi, h_ref)


@pytest.mark.parametrize("arm", [PANDA_ARM, FR3_ARM], ids=lambda a: a.name)
def test_monitor_fast_path_agrees_with_the_joint_checks(rng: np.random.Generator, arm: ArmModel) -> None:
    """The compiled pass test against the joint-by-joint checks, also within the FR3's envelope: near a
    position limit, moving toward it at about the bound."""
    lim = arm.joints
    fast, slow = (JointMonitor(limits=lim, envelope=arm.envelope) for _ in range(2))
    fast.seed(np.zeros(7))
    slow.seed(np.zeros(7))
    dq = np.zeros(7)
    centre = np.clip(READY_Q, lim.q_min + 0.1, lim.q_max - 0.1)
    flagged = 0
    for k in range(3000):
        q = centre + rng.normal(0.0, 0.01, 7)
        j = k % 7
        if k % 97 == 0:
            q[j] = lim.q_max[j] + rng.normal(0.0, 1e-6)  # at the position bound
        if arm.envelope is not None and k % 5 == 0:  # inside the envelope's ramp, at about its bound
            q[j] = lim.q_max[j] - rng.uniform(0.0, 0.05)
            dq[j] = float(arm.envelope.upper(lim, q)[j]) * (1.0 + rng.normal(0.0, 1e-3))
        dq = dq + rng.normal(0.0, 0.004, 7) * (5.0 if k % 53 == 0 else 1.0)
        a, b = fast.check(k, q, dq), slow._check_each(k, q, dq)
        assert (a is None) == (b is None) and (a is None or (a.code, a.values) == (b.code, b.values)), k
        if a is not None:
            flagged += 1
            fast.seed(dq)
            slow.seed(dq)
    assert flagged > 10  # both outcomes were exercised


def test_capsule_poses_and_fcl_frames_follow_the_placements(rng: np.random.Generator) -> None:
    """The one-product poses equal each capsule's own joint placement applied to its rows, at any opening."""
    kin = PandaKinematics()
    poser = DistanceField(kin, panda_proxies()).poser
    for width in (0.08, 0.031, 0.0, 0.08):
        kin.update(np.clip(READY_Q + rng.normal(0.0, 0.5, 7), kin.q_min, kin.q_max))
        poser.pose_into(width)
        for i, name in enumerate(poser.names):
            M = kin.data.oMi[int(poser.joint[i])]
            jMf = kin.model.frames[poser.frame_ids[i]].placement
            cap = panda_proxies()[i].capsule
            shift = 0.5 * width * panda_proxies()[i].finger_sign * np.array([0.0, 1.0, 0.0])
            np.testing.assert_allclose(poser.a[i], (M * jMf).act(cap.a + shift), atol=1e-12)
            np.testing.assert_allclose(poser.b[i], (M * jMf).act(cap.b + shift), atol=1e-12)
            np.testing.assert_allclose(poser.fcl_rotation(i), M.rotation @ poser.local_rotation[i], atol=1e-12)


def _scene_of(objs: list[SceneObject], height: float = 0.0) -> Scene:
    return Scene(table_height=height, workspace=Workspace(min=(0.0, -0.6, 0.0), max=(0.9, 0.6, 0.8)), objects=objs)


def test_scene_obstacles_reuse_what_did_not_move(rng: np.random.Generator) -> None:
    objs = _objects(rng)
    first = scene_obstacles(_scene_of(objs))
    assert scene_obstacles(_scene_of(objs), previous=first) is first  # nothing changed: the same list
    moved = [objs[0].model_copy(update={"position": (0.5, 0.1, 0.2)})] + objs[1:]
    second = scene_obstacles(_scene_of(moved), previous=first)
    assert second is not first and second[0] is first[0]  # the table kept
    assert second[1] is not first[1] and all(a is b for a, b in zip(second[2:], first[2:]))
    fresh = scene_obstacles(_scene_of(moved))
    for a, b in zip(second, fresh):  # what is reused is what would have been built
        assert (a.id, a.geometry, a.yaw, a.radius) == (b.id, b.geometry, b.yaw, b.radius)
        np.testing.assert_array_equal(a.centre, b.centre)
        np.testing.assert_array_equal(a.obj.getTranslation(), b.obj.getTranslation())
        np.testing.assert_array_equal(a.obj.getRotation(), b.obj.getRotation())
    lower = scene_obstacles(_scene_of(moved, height=-0.01), previous=second)
    assert lower[0] is not second[0] and lower[0].centre[2] == pytest.approx(-0.02)
    assert len(scene_obstacles(_scene_of(moved[1:]), previous=second)) == len(moved)  # one object fewer


@pytest.mark.parametrize("kernel", [False, True])
def test_filter_pass_through_test_equals_the_exact_test(rng: np.random.Generator, kernel: bool) -> None:
    """The cheaper first test (|dq| <= v_safe) never passes a command the stopping-velocity test rejects,
    and the filter passes exactly the commands the exact test accepts (numpy test and compiled kernel)."""
    lim = ScaledJointLimits()
    f = JointFilter(READY_Q, DT := 0.001, lim, use_kernel=kernel)
    vmax, amax, jmax = lim.dq_max, lim.ddq_max, lim.dddq_max
    passed = rejected = 0
    for _ in range(3000):
        dq = rng.uniform(-1.0, 1.0, 7) * vmax
        ddq = rng.uniform(-1.0, 1.0, 7) * amax
        f.reset(READY_Q, dq, ddq)
        target = dq + DT * (ddq + rng.normal(0.0, 1.0, 7) * jmax * DT * 0.6)
        a = (target - dq) / DT
        exact = (np.all(np.abs(a) <= amax) and np.all(np.abs(a - ddq) <= jmax * DT)
                 and np.all(np.abs(target + a * np.abs(a) / (2.0 * jmax)) <= vmax))
        out = f.step(target)
        assert (not f.active) == exact
        if exact:
            np.testing.assert_array_equal(out.dq, target)
        passed += exact
        rejected += not exact
    assert passed > 100 and rejected > 100


def test_filter_kernel_gives_the_numpy_commands(rng: np.random.Generator) -> None:
    """Along random targets (pass-through and Ruckig ticks, a NaN), both filters command the same states."""
    fast, slow = JointFilter(READY_Q, 0.001), JointFilter(READY_Q, 0.001, use_kernel=False)
    assert fast._kernel is not None and slow._kernel is None
    active = 0
    for k in range(2000):
        jerk = rng.normal(0.0, 1.0, 7) * slow.limits.dddq_max * 0.001 * (0.6 if k % 5 else 3.0)
        target = slow.state.dq + 0.001 * (slow.state.ddq + jerk)
        if k == 1000:
            target[3] = np.nan
        a, b = fast.step(target), slow.step(target)
        assert fast.active == slow.active and fast.result == slow.result
        active += slow.active
        for x, y in ((a.q, b.q), (a.dq, b.dq), (a.ddq, b.ddq)):
            np.testing.assert_allclose(x, y, rtol=0.0, atol=1e-12)
    assert 100 < active < 1900


def test_pose_kernel_gives_the_numpy_poses_motions_and_witnesses(rng: np.random.Generator) -> None:
    """The compiled poses and motions of the distance field against the poser's product and numpy's motions."""
    kin = PandaKinematics()
    fast, slow = DistanceField(kin, panda_proxies()), DistanceField(kin, panda_proxies())
    assert fast._pose_kernel is not None
    slow._pose_kernel = None
    obs = _scene(rng)
    q0, q1 = READY_Q, np.clip(READY_Q + rng.normal(0.0, 0.6, 7), kin.q_min, kin.q_max)
    for k, s in enumerate(np.linspace(0.0, 1.0, 80)):
        kin.update(q0 + s * (q1 - q0))
        width = 0.08 * abs(np.sin(k / 7.0))
        a, b = fast.measure(obs, width), slow.measure(obs, width)
        np.testing.assert_allclose(fast.poser._points, slow.poser._points, rtol=0.0, atol=1e-14)
        if k:  # (the first call has no previous pose: its motion is not used)
            np.testing.assert_allclose(fast._m_caps, slow._m_caps, rtol=0.0, atol=1e-14)
        assert a.count == b.count
        np.testing.assert_allclose(a.distance[:a.count], b.distance[:b.count], rtol=0.0, atol=1e-12)
        np.testing.assert_allclose(fast._pairs.bound, slow._pairs.bound, rtol=0.0, atol=1e-12)
