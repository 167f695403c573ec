"""The verifier's API: reports, configuration, and plug-in checks (the executor's kinematic pass joins later)."""

from __future__ import annotations

from collections.abc import Iterable

import pytest
from dsl_cases import CLOSE, OPEN, doc, make_scene, pick, put

from famhri_rt.dsl.analysis import analyse
from famhri_rt.dsl.checks import DEFAULT_CHECKS, Finding, StepContext
from famhri_rt.dsl.codes import CODES, CodeInfo, Severity, register
from famhri_rt.dsl.parse import parse
from famhri_rt.dsl.primitives import Pick, Plan
from famhri_rt.dsl.verify import VerifyConfig, verify

SCENE = make_scene()


class FarPick:
    """A toy reachability pass: a pick farther than ``reach`` metres from the base is refused."""

    name = "reach"
    scene_free = False

    def __init__(self, reach: float) -> None:
        self.reach = reach
        self.seen: list[int] = []

    def check_step(self, ctx: StepContext) -> Iterable[Finding]:
        self.seen.append(ctx.index)
        r = ctx.targets.get("target")
        if isinstance(ctx.step, Pick) and r is not None and r.object_id and ctx.scene is not None:
            x, y, _ = ctx.before.objects[r.object_id].center
            if (x * x + y * y) ** 0.5 > self.reach:
                yield Finding("FAM498", f"{r.object_id} is out of reach", ctx.index, "target", "move it closer")

    def finish(self, final, plan: Plan, scene) -> Iterable[Finding]:  # type: ignore[no-untyped-def]
        return ()


@pytest.fixture()
def fam401():  # type: ignore[no-untyped-def]
    register(CodeInfo("FAM498", Severity.ERROR, "target out of kinematic reach"))
    yield
    CODES.pop("FAM498", None)


def test_extra_checks_plug_in(fam401) -> None:  # type: ignore[no-untyped-def]
    text = doc([OPEN, pick("cup_2"), CLOSE, put("plate_1"), OPEN])
    plan = parse(text).plan
    assert plan is not None
    check = FarPick(reach=0.6)
    report = verify(plan, SCENE, extra_checks=[check])
    assert report.checks_run == [c.name for c in DEFAULT_CHECKS] + ["reach"]
    assert check.seen == [0, 1, 2, 3, 4]
    (d,) = report.errors
    assert (d.code, d.step, d.pointer, d.severity) == ("FAM498", 1, "/steps/1/target", Severity.ERROR)
    assert verify(plan, SCENE, extra_checks=[FarPick(reach=0.7)]).ok
    a = analyse(text, SCENE, extra_checks=[FarPick(reach=0.6)])
    k = text.index('"cup_2"')
    assert [x.code for x in a.diagnostics] == ["FAM498"]
    assert (a.diagnostics[0].line, a.diagnostics[0].column) == (text.count("\n", 0, k) + 1, k - text.rfind("\n", 0, k))


def test_scene_bound_checks_do_not_run_without_a_scene(fam401) -> None:  # type: ignore[no-untyped-def]
    plan = parse(doc([OPEN, pick("cup_2"), CLOSE])).plan
    assert plan is not None
    check = FarPick(reach=0.0)
    report = verify(plan, None, extra_checks=[check])
    assert check.seen == [] and "reach" not in report.checks_run and "geometry" not in report.checks_run


def test_report_views() -> None:
    plan = parse(doc([pick("apple_1"), CLOSE])).plan
    assert plan is not None
    r = verify(plan, SCENE)
    assert not r.ok and [d.code for d in r.errors] == ["FAM201"] and [d.code for d in r.warnings] == ["FAM208"]
    assert r.codes() == ["FAM201", "FAM208"]


def test_prefix_checks_leave_out_how_the_plan_ends() -> None:
    plan = parse(doc([OPEN, pick("apple_1"), CLOSE])).plan
    assert plan is not None
    assert "FAM208" in verify(plan, SCENE).codes()
    assert "FAM208" not in verify(plan, SCENE, whole_plan=False).codes()


def test_a_plan_with_a_parse_error_is_still_checked_up_to_it() -> None:
    a = analyse(doc([OPEN, pick("mug_1"), CLOSE, {"action": "fly"}]), SCENE)
    assert a.plan is None and not a.ok
    assert {(d.code, d.step) for d in a.diagnostics} == {("FAM101", 1), ("FAM006", 3)}


def test_default_margin_is_five_centimetres() -> None:
    assert VerifyConfig().margin == 0.05
