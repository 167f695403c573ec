"""Capsule proxies are conservative; FCL distances are signed, prefiltered
without misses, and become damper rows whose rate matches the motion."""

from __future__ import annotations

import fcl
import numpy as np
import pytest

from famhri_rt.collision import (DistanceField, fit_capsule, minimum_distance, object_obstacle, panda_proxies,
                                 scene_obstacles, table_obstacle)
from famhri_rt.collision.distances import _capsule_object, _fcl_pair
from famhri_rt.collision.proxies import BODIES, body_vertices
from famhri_rt.collision.stl import read_binary_stl
from famhri_rt.collision.swept import SweptChecker
from famhri_rt.dsl.scene import Scene, SceneObject, Workspace
from famhri_rt.ik import DiffIK
from famhri_rt.kinematics import PandaKinematics
from famhri_rt.motion import CartesianReference, CartesianState
from famhri_rt.robot import READY_Q


@pytest.fixture(scope="module")
def field(kin: PandaKinematics) -> DistanceField:
    return DistanceField(kin, panda_proxies())


def box(id_: str, pos: tuple[float, float, float], size=(0.06, 0.06, 0.1), shape="box", yaw=0.0) -> SceneObject:
    return SceneObject(id=id_, category="block", shape=shape, position=pos, size=size, yaw=yaw)


def test_stl_reader_reads_the_link_meshes() -> None:
    from famhri_rt.assets import share_dir
    path = share_dir() / "example-robot-data/robots/panda_description/meshes/collision/link3.stl"
    tris = read_binary_stl(path)
    assert tris.ndim == 3 and tris.shape[1:] == (3, 3) and len(tris) > 100
    assert np.abs(tris).max() < 0.5  # metres


def test_every_mesh_vertex_is_inside_its_capsule() -> None:
    proxies = panda_proxies()
    assert tuple(p.frame for p in proxies) == BODIES
    verts = body_vertices()
    for p in proxies:
        d = p.capsule.distance_to_axis(verts[p.frame])
        assert d.max() <= p.capsule.radius + 1e-9, p.frame
        assert d.max() > p.capsule.radius - 1e-6  # and tight: some vertex touches the surface
    assert max(p.capsule.radius for p in proxies) < 0.11


def test_capsule_fit_on_random_clouds(rng: np.random.Generator) -> None:
    for _ in range(5):
        pts = rng.normal(size=(200, 3)) * np.array([0.1, 0.02, 0.03]) + rng.normal(size=3)
        cap = fit_capsule(pts, pad=0.001)
        assert cap.contains(pts)
        assert cap.length > 0.1  # aligned with the long axis


def test_signed_distance_on_penetration() -> None:
    o = object_obstacle(box("b", (0.5, 0.0, 0.05)))
    s = fcl.CollisionObject(fcl.Sphere(0.05), fcl.Transform(np.eye(3), np.array([0.5, 0.0, 0.13])))
    d, _, _ = _fcl_pair(s, o.obj)
    assert d == pytest.approx(-0.02, abs=1e-6)  # not FCL's default -1


def test_ready_pose_is_clear_and_sees_the_table(kin: PandaKinematics, field: DistanceField) -> None:
    kin.update(READY_Q)
    ws = field.witnesses([table_obstacle(0.0)])
    assert all(w.distance > 0.0 for w in ws)
    assert all(w.other != "__table__" for w in ws)  # the hand is ~0.4 m above the table


def test_obstacle_under_the_hand_gives_a_witness_with_an_upward_normal(kin: PandaKinematics,
                                                                      field: DistanceField) -> None:
    kin.update(READY_Q)
    tcp = kin.tcp_pose(READY_Q).translation
    obs = [object_obstacle(box("b", (tcp[0], tcp[1], tcp[2] - 0.08), size=(0.2, 0.2, 0.1)))]
    ws = [w for w in field.witnesses(obs) if w.other == "b"]
    assert ws
    closest = min(ws, key=lambda w: w.distance)
    assert closest.robot in ("panda_leftfinger", "panda_rightfinger")
    assert closest.normal[2] > 0.9
    assert all(w.other != "b" for w in field.witnesses(obs, exclude=frozenset({"b"})))


def test_prefilter_misses_nothing(kin: PandaKinematics, field: DistanceField, rng: np.random.Generator) -> None:
    objs = [box(f"o{i}", (rng.uniform(0.2, 0.7), rng.uniform(-0.4, 0.4), rng.uniform(0.05, 0.5)),
                shape="cylinder" if i % 2 else "box", yaw=rng.uniform(-1, 1)) for i in range(6)]
    obs = [object_obstacle(o) for o in objs]
    for _ in range(20):
        q = np.clip(READY_Q + rng.normal(0.0, 0.5, 7), kin.q_min, kin.q_max)
        kin.update(q)
        found = {(w.robot, w.other) for w in field.witnesses(obs)}
        pc = field.poser.pose()
        for i, name in enumerate(pc.names):
            for ob in obs:
                d, _, _ = _fcl_pair(_capsule_object(pc, i), ob.obj)
                if d < field.influence:
                    assert (name, ob.id) in found


def test_damper_row_predicts_the_distance_rate(kin: PandaKinematics, field: DistanceField,
                                               rng: np.random.Generator) -> None:
    q0 = READY_Q.copy()
    tcp = kin.tcp_pose(q0).translation
    obs = [object_obstacle(box("b", (tcp[0] + 0.02, tcp[1] + 0.01, tcp[2] - 0.09)))]
    kin.update(q0)
    w0 = min((w for w in field.witnesses(obs) if w.other == "b"), key=lambda w: w.distance)
    row = field.rows([w0])[0]
    dq = rng.normal(size=7) * 0.1
    h = 1e-5
    kin.update(q0 + dq * h)
    w1 = [w for w in field.witnesses(obs) if w.other == "b" and w.robot == w0.robot][0]
    assert (w1.distance - w0.distance) / h == pytest.approx(row.distance_rate_row() @ dq, abs=2e-3)


def test_self_pairs_exclude_adjacent_links(field: DistanceField) -> None:
    names = field.poser.names
    pairs = {frozenset((names[i], names[j])) for i, j in field.self_pairs}
    assert frozenset(("panda_link3", "panda_link4")) not in pairs
    assert frozenset(("panda_link1", "panda_hand")) in pairs


def test_self_collision_is_reported(kin: PandaKinematics, field: DistanceField) -> None:
    q = np.array([0.0, 0.3, 0.0, -3.0, 0.0, 0.3, 0.785])  # elbow folded, hand toward the base column
    kin.update(q)
    ws = field.witnesses([])
    assert any(w.other.startswith("panda_") for w in ws)


def descend(kin: PandaKinematics, depth: float) -> list[np.ndarray]:
    """Joint path of a straight vertical descent of the TCP from the ready pose (every 10 ms)."""
    M = kin.tcp_pose(READY_Q)
    ik = DiffIK(kin)
    ref = CartesianReference(CartesianState.at_rest(M.translation, M.rotation))
    ref.set_target(M.translation - np.array([0.0, 0.0, depth]), M.rotation)
    q, dq, path = READY_Q.copy(), np.zeros(7), []
    for k in range(2500):
        dq = ik.step(q, dq, ref.state, READY_Q).dq
        ref.step()
        q = q + dq * 1e-3
        if k % 10 == 0:
            path.append(q.copy())
    return path


def test_swept_meshes_catch_a_path_into_a_box(kin: PandaKinematics) -> None:
    checker = SweptChecker(kin)
    tcp = kin.tcp_pose(READY_Q).translation
    scene = Scene(workspace=Workspace(min=(-1.0, -1.0, 0.0), max=(1.0, 1.0, 1.0)),
                  objects=[box("b", (tcp[0], tcp[1], 0.3), size=(0.08, 0.08, 0.12))])
    obs = scene_obstacles(scene)
    down = descend(kin, 0.3)
    clear = checker.check([READY_Q], obs, clearance=0.01)
    assert clear.clear and clear.min_distance > 0.05
    hit = checker.check(down, obs, clearance=0.0)
    assert not hit.clear and hit.obstacle == "b" and hit.sample is not None and hit.sample > 0
    # the capsules are conservative: they see it first
    field = DistanceField(kin, panda_proxies())
    kin.update(down[hit.sample])
    assert minimum_distance(field.witnesses(obs)) <= hit.min_distance
