"""The expectation table's judging, on fixed records (no simulation).

A record meets its row only when the outcome, the stop's quality (rest within
the brake bound, no limit broken, nothing unplanned touched) and the log all
hold; each miss is named in ``why``.
"""

from __future__ import annotations

import pytest

from famhri_rt.faults.catalog import FAULT_TYPES
from famhri_rt.faults.expectations import EXPECTATIONS
from famhri_rt.faults.judge import judge
from famhri_rt.faults.record import CaseRecord
from famhri_rt.faults.run_case import unplanned
from famhri_rt.motion.brake import BRAKE_TIME_BOUND


def _stopped(fault: str, code: str, **kw: object) -> CaseRecord:
    base = dict(case_id=f"{fault}-carry-put_then_pour-s1", fault=fault, moment="carry", plan="put_then_pour", seed=1,
                injected_tick=1000, codes=[code], fault_tick=1003, latency_ticks=3, completed=False, stop_s=0.12,
                brake_bound_s=0.327, log_complete=True)
    base.update(kw)
    return CaseRecord(**base)  # type: ignore[arg-type]


def _completed(fault: str, **kw: object) -> CaseRecord:
    base = dict(case_id=f"{fault}-rest-lift_and_turn-s1", fault=fault, moment="rest", plan="lift_and_turn", seed=1,
                injected_tick=49, completed=True, effects_held=True, log_complete=True)
    base.update(kw)
    return CaseRecord(**base)  # type: ignore[arg-type]


def test_every_fault_type_has_one_row_and_every_row_a_fault_type() -> None:
    assert list(EXPECTATIONS) == list(FAULT_TYPES)
    for e in EXPECTATIONS.values():
        assert (e.outcome == "stop") == bool(e.codes), e.fault


def test_a_stop_with_the_expected_code_at_rest_in_the_bound_is_as_expected() -> None:
    rec = judge(_stopped("push_hard", "FLT522"))
    assert rec.as_expected and rec.why == []


def test_an_obstacle_accepts_any_of_its_three_codes_and_nothing_else() -> None:
    for code in ("FLT520", "FLT507", "FLT514"):
        assert judge(_stopped("obstacle", code)).as_expected
    rec = judge(_stopped("obstacle", "FLT515"))
    assert not rec.as_expected and "expected FLT520 or FLT507 or FLT514, got FLT515" in rec.why[0]


@pytest.mark.parametrize(("change", "phrase"), [
    ({"stop_s": 0.5}, "beyond the brake bound"),
    ({"stop_s": None}, "never reached rest"),
    ({"limit_violations": ["joint 2 jerk 4000 > 3750"]}, "limits broken"),
    ({"unplanned_contacts": [["panda_link4", "plate_1", 5.0]]}, "unplanned contacts"),
    ({"log_complete": False}, "log is incomplete"),
    ({"fault_tick": 900, "latency_ticks": -100}, "before the injection"),
])
def test_a_right_code_does_not_excuse_a_bad_stop(change: dict[str, object], phrase: str) -> None:
    rec = judge(_stopped("qp_failure", "FLT511", **change))
    assert not rec.as_expected
    assert any(phrase in w for w in rec.why), rec.why


def test_a_frozen_sensor_must_be_named_within_k_ticks() -> None:
    k = EXPECTATIONS["sensor_frozen"].within_ticks
    assert k is not None
    assert judge(_stopped("sensor_frozen", "FLT523", latency_ticks=k)).as_expected
    late = judge(_stopped("sensor_frozen", "FLT523", latency_ticks=k + 1))
    assert not late.as_expected and "ticks after the injection" in late.why[0]


def test_completing_rows_need_the_effects_and_no_fault() -> None:
    assert judge(_completed("sensor_noise")).as_expected
    alarm = judge(_completed("sensor_noise", completed=False, codes=["FLT522"], fault_tick=60, stop_s=0.01))
    assert not alarm.as_expected and "expected to complete, stopped with FLT522" in alarm.why[0]
    spilled = judge(_completed("push_light", effects_held=False, failed_effects=["fruit_1 on plate_1"]))
    assert not spilled.as_expected and "fruit_1 on plate_1" in spilled.why[0]


def test_a_moved_target_must_be_retargeted() -> None:
    assert not judge(_completed("moved_target", moment="approach")).as_expected
    assert judge(_completed("moved_target", moment="approach", retargeted=1)).as_expected


def test_a_case_that_never_injected_or_broke_is_never_as_expected() -> None:
    never = judge(_stopped("slip", "FLT516", injected_tick=None))
    assert not never.as_expected and "never came (FLT516 first)" in never.why[0]
    missing = judge(_stopped("qp_failure", "FLT511", injection_error="NotImplementedError: no hook"))
    assert not missing.as_expected and missing.why[0].startswith("not injected")
    broken = judge(_stopped("qp_failure", "FLT511", error="RuntimeError: boom"))
    assert broken.why == ["campaign error: RuntimeError: boom"]


def test_records_survive_the_trip_through_json_dicts() -> None:
    rec = judge(_stopped("request_stop", "FLT521", latency_ticks=0))
    again = CaseRecord.from_dict({**rec.to_dict(), "unknown": 1})
    assert again == rec


def test_records_carry_the_brake_bound_of_the_safe_stop() -> None:
    from famhri_rt.faults.cases import Case
    from famhri_rt.faults.run_case import run_case

    rec = CaseRecord.from_dict(run_case(Case("request_stop", "rest", "no_such_plan", 1)))
    assert rec.brake_bound_s == pytest.approx(BRAKE_TIME_BOUND, abs=1e-4)
    assert rec.error and "no_such_plan" in rec.error and not rec.as_expected


def test_unplanned_contacts_skip_adjacent_links_planned_things_and_the_injected_one() -> None:
    pairs = [["panda_link6", "panda_link7", 3.0], ["panda_leftfinger", "panda_link7", 2.0],
             ["obstacle_1", "panda_link7", 9.0], ["fruit_1", "panda_rightfinger", 20.0],
             ["plate_1", "fruit_1", 4.0], ["cup_1", "table", 1.5],
             ["panda_link3", "panda_link7", 2.0], ["panda_link5", "table", 6.0]]
    out = unplanned(pairs, allowed={"obstacle_1", "plate_1", "liquid"}, held="fruit_1")
    assert out == [["panda_link3", "panda_link7", 2.0], ["panda_link5", "table", 6.0]]


def test_unplanned_contacts_leave_the_injected_things_own_to_it() -> None:
    pairs = [["cup_1", "plate_1", 120.0], ["cup_1", "panda_leftfinger", 30.0], ["fruit_1", "plate_1", 5.0]]
    assert unplanned(pairs, allowed={"liquid"}, held="cup_1", injected="cup_1") == []
    assert unplanned(pairs, allowed={"liquid"}, held="cup_1") == [["cup_1", "plate_1", 120.0]]


def test_a_rows_variant_applies_to_the_cases_injected_that_way() -> None:
    from famhri_rt.faults.expectations import EXPECTATIONS

    push = EXPECTATIONS["push_hard"]
    assert push.for_injection({"link": "panda_link7", "force_n": 100.0}).codes == ("FLT522",)
    assert push.for_injection({"link": "panda_link4", "force_n": 100.0}).outcome == "complete"
    slip = EXPECTATIONS["slip"]
    assert slip.for_injection({"friction": 0.05}).outcome == "complete"
    assert slip.for_injection({"friction": 0.002}).codes == ("FLT524",)
    elbow = _stopped("push_hard", "FLT522")
    elbow.injection = {"link": "panda_link4"}
    assert not judge(elbow).as_expected and "expected to complete" in elbow.why[0]


def test_on_the_franka_effects_are_not_judged_but_a_reflex_always_is() -> None:
    robot = dict(robot="franka:127.0.0.1", brake_bound_s=0.59)
    assert judge(_completed("sensor_noise", effects_held=False, **robot)).as_expected  # no ground truth there
    reflex = judge(_stopped("hard_overrun", "FLT510", franka={"reflexes": 1}, **robot))
    assert not reflex.as_expected and reflex.why == ["1 robot reflex(es) (FLT526)"]
    assert judge(_stopped("hard_overrun", "FLT510", stop_s=0.5, franka={"reflexes": 0}, **robot)).as_expected


def test_the_franka_parts_split_by_grasped_object_and_find_each_moment() -> None:
    from types import SimpleNamespace as NS

    from famhri_rt.faults.franka_parts import moment_part, plan_parts

    kinds = [("OpenGripper", None), ("Pick", "fruit_1"), ("CloseGripper", None), ("Put", None), ("OpenGripper", None),
             ("Pick", "cup_1"), ("CloseGripper", None), ("Pour", None)]
    plan = NS(steps=[type(k, (), {"target": t})() for k, t in kinds])
    parts = plan_parts([{"n": i} for i in range(len(kinds))], plan)
    assert [(p.first, p.grasped, len(p.steps)) for p in parts] == [(0, "fruit_1", 5), (5, "cup_1", 3)]
    assert {m: moment_part(parts, m).index for m in ("rest", "approach", "grasp", "carry", "place", "pour")} == {
        "rest": 0, "approach": 0, "grasp": 0, "carry": 0, "place": 0, "pour": 1}
