"""Mutation tests: break each valid plan in one place; the verifier must report an error at that step.

From every appendix plan (ids and pixels, scene without a ``gripper`` entry):

(a) drop the first ``open_gripper``: the pick (or swap) it opened for breaks;
(b) turn a put's target into the object being held: the put breaks;
(c) rename an object to one the scene lacks (ids), or move a pixel that must
    name an object onto the bare table (pixels): that step breaks;
(d) send a ``move`` into the table (an existing move, or one inserted at every
    position): that move breaks;
(e) remove the put between two picks: the ``open_gripper`` that now drops the
    object in mid-air (FAM207) and the second pick (FAM202) break.

Mutants are generated from the plans, not written out; each is checked in the
canonical shape and in the paper's bare-list shape.
"""

from __future__ import annotations

import copy
import json
from collections.abc import Iterator
from dataclasses import dataclass
from typing import Any

import pytest
from dsl_cases import FREE_SPOT, all_plans, doc, make_scene, move, pixel, table_pixel

from famhri_rt.dsl.analysis import analyse

SCENE = make_scene()
assert SCENE.gripper is None
PLANS = all_plans(SCENE)
TABLE_PX = pixel(table_pixel(SCENE, FREE_SPOT))
INTO_TABLE = move(up=-0.6)  # the TCP never starts above the 0.6 m workspace top


@dataclass(frozen=True)
class Mutant:
    """A broken plan and where it must be caught: ``{step index: acceptable error codes}``."""

    name: str
    steps: list[dict[str, Any]]
    broken: dict[int, frozenset[str]]


def _without(steps: list[dict[str, Any]], k: int) -> list[dict[str, Any]]:
    return steps[:k] + steps[k + 1 :]


def drop_first_open(plan: str, steps: list[dict[str, Any]]) -> Iterator[Mutant]:
    """(a) Without the first open_gripper, the first pick or swap after it has no open gripper."""
    opens = [k for k, s in enumerate(steps) if s["action"] == "open_gripper"]
    if not opens:
        return
    k = opens[0]
    needs = next((j for j in range(k + 1, len(steps)) if steps[j]["action"] in ("pick", "swap", "open_gripper")), None)
    if needs is None or steps[needs]["action"] == "open_gripper":
        return
    code = "FAM201" if steps[needs]["action"] == "pick" else "FAM206"
    yield Mutant(f"{plan}/a-drop-open@{k}", _without(steps, k), {needs - 1: frozenset({code})})


def put_onto_held(plan: str, steps: list[dict[str, Any]]) -> Iterator[Mutant]:
    """(b) Each put whose object was picked and grasped gets that object as its target."""
    held: Any = None
    for k, s in enumerate(steps):
        if s["action"] == "pick" and k + 1 < len(steps) and steps[k + 1]["action"] == "close_gripper":
            held = s["target"]
        elif s["action"] == "put" and held is not None:
            m = copy.deepcopy(steps)
            m[k]["target"] = copy.deepcopy(held)
            yield Mutant(f"{plan}/b-put-onto-held@{k}", m, {k: frozenset({"FAM104"})})
        elif s["action"] == "open_gripper":
            held = None


def rename_object(plan: str, steps: list[dict[str, Any]]) -> Iterator[Mutant]:
    """(c) Every id becomes one the scene lacks; every pixel that must name an object moves onto the table."""
    for k, s in enumerate(steps):
        for f in ("target", "a", "b"):
            t = s.get(f)
            if isinstance(t, str):
                m = copy.deepcopy(steps)
                m[k][f] = t.replace("_", "") + "_9"  # cup_1 -> cup1_9: not in the scene
                assert SCENE.object(m[k][f]) is None
                yield Mutant(f"{plan}/c-rename@{k}.{f}", m, {k: frozenset({"FAM101"})})
            elif isinstance(t, dict) and "pixel" in t and s["action"] in ("pick", "pour", "swap"):
                m = copy.deepcopy(steps)
                m[k][f] = TABLE_PX
                yield Mutant(f"{plan}/c-pixel-off-object@{k}.{f}", m, {k: frozenset({"FAM102"})})


def move_into_table(plan: str, steps: list[dict[str, Any]]) -> Iterator[Mutant]:
    """(d) Each move goes down into the table; and a move into the table is inserted at every position."""
    for k, s in enumerate(steps):
        if s["action"] == "move":
            m = copy.deepcopy(steps)
            m[k] = copy.deepcopy(INTO_TABLE)
            yield Mutant(f"{plan}/d-move-down@{k}", m, {k: frozenset({"FAM302"})})
    for k in range(len(steps) + 1):
        yield Mutant(f"{plan}/d-insert-move@{k}", steps[:k] + [copy.deepcopy(INTO_TABLE)] + steps[k:], {k: frozenset({"FAM302"})})


def remove_put_between_picks(plan: str, steps: list[dict[str, Any]]) -> Iterator[Mutant]:
    """(e) Between two picks with one put, remove the put: the next open drops the object, the second pick is refused."""
    picks = [k for k, s in enumerate(steps) if s["action"] == "pick"]
    for i, j in zip(picks, picks[1:]):
        puts = [k for k in range(i + 1, j) if steps[k]["action"] == "put"]
        if len(puts) != 1:
            continue
        p = puts[0]
        broken = {j - 1: frozenset({"FAM202"})}
        if steps[p + 1]["action"] == "open_gripper":
            broken[p] = frozenset({"FAM207"})
        yield Mutant(f"{plan}/e-remove-put@{p}", _without(steps, p), broken)


GENERATORS = {"a": drop_first_open, "b": put_onto_held, "c": rename_object, "d": move_into_table, "e": remove_put_between_picks}
MUTANTS = [m for case in PLANS for gen in GENERATORS.values() for m in gen(case.name, case.steps)]


@pytest.mark.parametrize("shape", ["steps", "list"])
@pytest.mark.parametrize("mutant", MUTANTS, ids=lambda m: m.name)
def test_mutant_is_caught_at_the_step_that_broke(mutant: Mutant, shape: str) -> None:
    text = doc(mutant.steps, shape)
    a = analyse(text, SCENE)
    assert a.plan is not None, "mutants are readable plans"
    assert not a.ok
    errors = [d for d in a.diagnostics if d.is_error]
    found = [(d.code, d.step) for d in errors]
    for step, codes in mutant.broken.items():
        at = [d for d in errors if d.step == step]
        assert any(d.code in codes for d in at), f"expected {sorted(codes)} at step {step}, got {found}\n{text}"
        prefix = f"/steps/{step}" if shape == "steps" else f"/{step}"
        assert all(d.pointer == prefix or d.pointer.startswith(prefix + "/") for d in at)
    first = min(d.step for d in errors if d.step is not None)
    assert first == min(mutant.broken), f"an error before the broken step: {found}"


def test_the_originals_are_valid() -> None:
    for case in PLANS:
        assert analyse(doc(case.steps), SCENE).ok, case.name


def test_every_mutation_applies_where_it_should() -> None:
    """Count the mutants of a few plans, so a generator that yields nothing cannot pass unseen."""

    def count(kind: str, plan: str) -> int:
        (case,) = [c for c in PLANS if c.name == plan]
        return len(list(GENERATORS[kind](case.name, case.steps)))

    assert count("a", "two_on_one_plate") == 1 and count("a", "swap") == 1 and count("a", "show_me") == 0
    assert count("b", "two_on_one_plate") == 2 and count("b", "put_then_pour") == 2 and count("b", "pick_up") == 0
    assert count("c", "two_on_one_plate") == 4 and count("c", "swap") == 2 and count("c", "swap_pixels") == 2
    assert count("c", "put_this_there_pixels") == 1  # the pick's pixel; the put's table pixel may stay on the table
    assert count("d", "lift_and_turn") == 1 + 6 and count("d", "show_me") == 2
    assert count("e", "two_on_one_plate") == 1 and count("e", "put_then_pour_pixels") == 1 and count("e", "hungry") == 0
    kinds = {m.name.split("/")[1][0] for m in MUTANTS}
    assert kinds == set(GENERATORS)


def test_mutant_e_reports_both_the_drop_and_the_second_pick() -> None:
    (case,) = [c for c in PLANS if c.name == "one_on_each_plate"]
    (m,) = remove_put_between_picks(case.name, case.steps)
    a = analyse(json.dumps({"steps": m.steps}), SCENE)
    errors = {(d.code, d.step) for d in a.diagnostics if d.is_error}
    assert {("FAM207", 3), ("FAM202", 4)} <= errors
