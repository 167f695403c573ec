"""The fault campaign on the FR3 through libfranka against franka-sim: three quick cases of the deadline and
stop faults judged by the unchanged expectation rows (the executor's own code, no reflex, at rest within the
FR3 brake bound, no FR3 limit broken), and the CLI refusing what the Franka path does not take."""

from __future__ import annotations

import os

import pytest

from famhri_rt.cli import main
from famhri_rt.faults.cases import Case
from famhri_rt.motion.brake import brake_time_bound
from famhri_rt.safety.limits import FR3, FR3_ARM

#: At rest (one tick scripted to 1.5 ms must still be reported on the robot-paced loop), and in the approach
#: (20 scripted misses while the arm moves: FLT509, then a real brake on the robot), the external stop, and
#: the controller's own faults in motion (scheduled by a hook for the next tick, which on the Franka is already
#: prepared in the slack time: it must be computed again, with the fault).
CASES = [Case("single_overrun", "rest", "lift_and_turn", 1, 0),
         Case("consecutive_misses", "approach", "lift_and_turn", 1, 1),
         Case("request_stop", "rest", "lift_and_turn", 1, 0),
         Case("qp_failure", "approach", "lift_and_turn", 1, 1),
         Case("non_finite", "approach", "lift_and_turn", 1, 1)]


@pytest.fixture(scope="module")
def records():
    pytest.importorskip("pylibfranka")
    from famhri_rt.robots.franka_sim_process import availability

    found = availability()
    if not found.ok:
        if os.environ.get("CI") == "true":
            pytest.fail(f"franka-sim is missing under CI: {found.reason}; {found.install_line}")
        pytest.skip(f"franka-sim is not installed ({found.reason}): {found.install_line}")
    from famhri_rt.faults.campaign import run_campaign
    from famhri_rt.faults.run_case_franka import FrankaTarget

    recs, _ = run_campaign(CASES, progress=False, franka=FrankaTarget("127.0.0.1", FR3_ARM))
    return {r.case_id: r for r in recs}


@pytest.mark.parametrize("case", CASES, ids=lambda c: c.case_id)
def test_each_case_stops_with_its_rows_code_and_no_reflex(records, case):
    r = records[case.case_id]
    assert r.as_expected, r.why
    assert r.robot == "franka:127.0.0.1"
    assert r.franka["reflexes"] == 0 and r.franka["sim_lost_commands"] is not None
    assert r.stop_s is not None and r.stop_s <= brake_time_bound(FR3)
    assert r.brake_bound_s == round(brake_time_bound(FR3), 4)
    assert not r.limit_violations and max(r.limit_ratio.values()) <= 1.0


def test_the_single_overrun_is_reported_on_the_robot_paced_loop_as_in_simulated_time(records):
    r = records["single_overrun-rest-lift_and_turn-s1"]
    assert r.codes == ["FLT508"] and r.latency_ticks == 2  # the scripted tick is the next one; its run ends after it
    assert r.injection["compute_s"] == pytest.approx(0.0015) and r.injection["paced"] is True


def test_twenty_scripted_misses_in_motion_brake_on_the_robot(records):
    r = records["consecutive_misses-approach-lift_and_turn-s1"]
    assert r.codes == ["FLT509"] and r.latency_ticks == 20  # ticks k+1 .. k+20 scripted, FLT509 at the 20th
    assert r.franka["stop_ticks"] > 10  # the arm was moving: a real brake, not an instant rest
    assert max(r.max_dq) > 0.0


@pytest.mark.parametrize("argv, phrase", [
    (["--jobs", "2"], "one case at a time"),
    (["--ray"], "one case at a time"),
    (["--faults", "push_light"], "needs the simulated world"),
    (["--arm", "panda"], "cannot drive a Panda"),
])
def test_the_cli_refuses_what_the_franka_path_does_not_take(argv, phrase, capsys):
    assert main(["faults", "--robot", "franka:127.0.0.1", *argv]) == 2
    err = capsys.readouterr().err
    assert err.startswith("famhri faults: ") and phrase in err and "Traceback" not in err


def test_the_cli_refuses_the_fr3_on_the_simulated_panda(capsys):
    assert main(["faults", "--robot", "sim", "--arm", "fr3"]) == 2
    assert "--arm fr3 needs --robot franka:HOST" in capsys.readouterr().err
