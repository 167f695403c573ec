"""The fast kinematic pass gives today's verdicts: the same codes, pointers, steps and messages.

The reference is the old algorithm, kept in the code as ``ReachabilityCheck(exact=True)``:
every pose solved cold by IPOPT from each seed in turn. It runs in the same process on
the same scene, so the comparison follows any change of the scenes, the skills or the
static checks (a committed JSON of verdicts would go stale with them). Compared on every
appendix plan over the seeds of the campaign (``build_world(scenario, seed)`` as
``famhri_rt/campaign.py`` and ``benchmarks/bench_verify.py --kinematic`` build them), and
on plans built to be refused: targets moved out of reach or too close to the base, turns
past joint 7's range, moves into the table, offsets that leave the workspace, and a swap
on a table with no free spot, so that each of FAM401-FAM404 is issued. Beyond the
verdicts, the two walks must accept the same segments with the same joint solutions.
"""

from __future__ import annotations

import functools
import json
from collections import Counter
from typing import Any

import numpy as np
import pytest

from famhri_rt.appendix import COMMANDS
from famhri_rt.dsl.analysis import analyse
from famhri_rt.dsl.scene import Scene
from famhri_rt.skills.reachability import ReachabilityCheck
from famhri_rt.skills.segment import Segment

QUICK_SEEDS = (0, 1)
ALL_SEEDS = tuple(range(20))
#: Joint solutions of the fast and the exact walk agree to IPOPT's own precision (rad).
SAME_Q = 1e-5
#: Accepted segments whose solutions agree (True) or not (False), over the tests run so far.
AGREE: Counter[bool] = Counter()


@functools.cache
def _scene(scenario: str, seed: int) -> Scene:
    from famhri_rt.sim.executor_channels import SimChannels
    from famhri_rt.sim.world import build_world

    return SimChannels(build_world(scenario, seed)).latest()


@pytest.fixture(scope="module")
def checks() -> tuple[ReachabilityCheck, ReachabilityCheck]:
    return ReachabilityCheck(exact=True), ReachabilityCheck()


def _verdict(text: str, scene: Scene, check: ReachabilityCheck) -> list[tuple[Any, ...]]:
    a = analyse(text, scene, extra_checks=[check])
    return [(d.code, d.severity.value, d.pointer, d.step, d.message) for d in a.diagnostics]


def _assert_same(steps: list[dict[str, Any]], scene: Scene, checks: tuple[ReachabilityCheck, ReachabilityCheck]) -> list[str]:
    """Both verdicts equal and both walks accept the same segments; returns the codes.

    Also counts (in ``AGREE``) the accepted segments whose joint solutions agree within ``SAME_Q``.
    """
    exact, fast = checks
    text = json.dumps(steps)
    old = _verdict(text, scene, exact)
    new = _verdict(text, scene, fast)
    assert new == old
    assert [(s.step, s.name) for s in fast.solutions] == [(s.step, s.name) for s in exact.solutions]
    for a, b in zip(fast.solutions, exact.solutions):
        AGREE[bool(np.max(np.abs(a.q - b.q)) < SAME_Q)] += 1
    return [v[0] for v in old]


def _moved(scene: Scene, object_id: str, xy: tuple[float, float]) -> Scene:
    objs = [o.model_copy(update={"position": (xy[0], xy[1], o.position[2])}) if o.id == object_id else o
            for o in scene.objects]
    return scene.model_copy(update={"objects": objs})


def _crowded(scene: Scene) -> Scene:
    """The scene with plate-sized boxes on a 9 cm grid wherever the table is free: no spot for a swap."""
    filler = scene.object("plate_2")
    assert filler is not None
    grid = [(0.2 + 0.09 * i, -0.6 + 0.09 * j) for i in range(8) for j in range(14)]
    free = [xy for xy in grid if min(np.hypot(xy[0] - o.position[0], xy[1] - o.position[1]) for o in scene.objects) > 0.12]
    extra = [filler.model_copy(update={"id": f"box_{k}", "position": (x, y, filler.position[2])}) for k, (x, y) in enumerate(free)]
    return scene.model_copy(update={"objects": [*scene.objects, *extra]})


OPEN, CLOSE = {"OpenGripper": []}, {"CloseGripper": []}


def _refused(seed: int) -> list[tuple[str, Scene, list[dict[str, Any]], str]]:
    """(name, scene, plan, the code it must be refused with)."""
    s2, s3 = _scene("S2", seed), _scene("S3", seed)
    put = COMMANDS["put_on_plate"][1](s3)
    return [
        ("fruit beyond reach", _moved(s3, "fruit_1", (0.8, 0.3)), put, "FAM401"),
        ("fruit at the base", _moved(s3, "fruit_1", (0.15, 0.1)), put, "FAM401"),
        ("plate beyond reach", _moved(s3, "plate_1", (0.9, 0.0)), put, "FAM401"),
        ("two half turns", s2, [OPEN, {"pick": "cup_1"}, CLOSE, {"Rotate": [[180]]}, {"Rotate": [[180]]}], "FAM403"),
        ("two turns back", s2, [OPEN, {"pick": "cup_1"}, CLOSE, {"Rotate": [[-170]]}, {"Rotate": [[-170]]}], "FAM403"),
        ("into the table", s3, [OPEN, {"pick": "fruit_1"}, CLOSE, {"MoveXYZ": [[-0.5, 0, 0]]}], "FAM402"),
        ("far forward", s3, [OPEN, {"MoveXYZ": [[0, 0, 0.6]]}], "FAM401"),
        ("far right", s3, [OPEN, {"MoveXYZ": [[0, 0.8, 0]]}], "FAM401"),
        ("far up", s3, [OPEN, {"MoveXYZ": [[0.6, 0, 0]]}], "FAM401"),
        ("swap on a full table", _crowded(s3), [{"action": "open_gripper"}, {"action": "swap", "a": "fruit_1", "b": "fruit_2"}], "FAM404"),
    ]


@pytest.mark.parametrize("seed", QUICK_SEEDS)
@pytest.mark.parametrize("command", sorted(COMMANDS))
def test_appendix_plans_keep_their_verdicts(command: str, seed: int, checks) -> None:  # type: ignore[no-untyped-def]
    scenario, build = COMMANDS[command]
    scene = _scene(scenario, seed)
    codes = _assert_same(build(scene), scene, checks)
    assert not [c for c in codes if c.startswith("FAM4")]  # the appendix plans are all reachable


def test_the_walks_meet_the_same_joint_solutions() -> None:
    """Where both accept, the fast walk is at IPOPT's solutions: all but a rare pose where IPOPT's
    iterates wander to another minimum (3 poses of 1564 over 20 seeds)."""
    if not AGREE:
        for command, (scenario, build) in sorted(COMMANDS.items()):
            scene = _scene(scenario, 0)
            _assert_same(build(scene), scene, (ReachabilityCheck(exact=True), ReachabilityCheck()))
    assert AGREE[True] >= 0.95 * (AGREE[True] + AGREE[False])


#: Codes the plans built to be refused were refused with, over the tests run so far.
REFUSED_WITH: set[str] = set()


@pytest.mark.parametrize("index", range(10))
def test_plans_built_to_be_refused_keep_their_verdicts(index: int, checks) -> None:  # type: ignore[no-untyped-def]
    name, scene, plan, code = _refused(1)[index]
    codes = _assert_same(plan, scene, checks)
    assert [c for c in codes if c.startswith("FAM4")], name  # refused by the pass (on seed 1 with ``code``)
    REFUSED_WITH.update(codes)


def test_the_refused_plans_exercise_every_kinematic_code(checks) -> None:  # type: ignore[no-untyped-def]
    if not {"FAM401", "FAM402", "FAM403", "FAM404"} <= REFUSED_WITH:  # run alone or after a few: walk them all
        for _, scene, plan, _ in _refused(1):
            REFUSED_WITH.update(_assert_same(plan, scene, checks))
    assert {"FAM401", "FAM402", "FAM403", "FAM404"} <= REFUSED_WITH


@pytest.mark.slow
def test_every_appendix_plan_over_20_seeds_keeps_its_verdict(checks) -> None:  # type: ignore[no-untyped-def]
    seen: set[str] = set()
    refused = 0
    for seed in ALL_SEEDS:
        for command, (scenario, build) in sorted(COMMANDS.items()):
            scene = _scene(scenario, seed)
            _assert_same(build(scene), scene, checks)
        for name, scene, plan, _ in _refused(seed):
            codes = _assert_same(plan, scene, checks)
            refused += any(c.startswith("FAM4") for c in codes)  # the code, and whether at all, vary by seed
            seen.update(codes)
    assert {"FAM401", "FAM402", "FAM403", "FAM404"} <= seen
    assert refused >= 0.8 * len(ALL_SEEDS) * len(_refused(0))


def test_accepted_solutions_are_offered_for_reuse(checks) -> None:  # type: ignore[no-untyped-def]
    _, fast = checks
    scene = _scene("S3", 0)
    assert analyse(json.dumps(COMMANDS["put_on_plate"][1](scene)), scene, extra_checks=[fast]).ok
    assert fast.solutions
    for sol in fast.solutions:  # each solution reaches its pose
        pose = fast.kin.tcp_pose(sol.q)
        assert np.linalg.norm(pose.translation - sol.position) < 1e-4
    first = fast.solutions[0]
    seg = Segment("move", first.name, first.step, position=first.position, rotation=first.rotation)
    q = fast.solution_for(seg)
    assert q is not None and np.array_equal(q, first.q)
    assert fast.solution_for(Segment("move", first.name, first.step, position=first.position + 0.01, rotation=first.rotation)) is None
