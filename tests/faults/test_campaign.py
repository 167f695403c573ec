"""A small campaign on the simulated Panda: cases made, run, judged, tabled, and the same however they ran.

Three cheap cases (faults at rest or early in the approach of
``lift_and_turn``) run in this process; the same cases over two worker
processes and on a local Ray cluster of two workers must give the same
records (wall times aside): results do not depend on how they ran.
"""

from __future__ import annotations

import json
from pathlib import Path

import pytest

from famhri_rt.cli import main
from famhri_rt.faults.campaign import run_campaign
from famhri_rt.faults.cases import Case, fault_names, make_cases
from famhri_rt.faults.errors import CampaignError
from famhri_rt.faults.record import CaseRecord
from famhri_rt.faults.report import heat_map, markdown_table, rows, text_table
from famhri_rt.motion.brake import BRAKE_TIME_BOUND

SMALL = [Case("request_stop", "rest", "lift_and_turn", 1, 0), Case("sensor_bias", "rest", "lift_and_turn", 1, 3),
         Case("qp_failure", "approach", "lift_and_turn", 1, 1)]


def _comparable(records: list[CaseRecord]) -> list[dict[str, object]]:
    return [{k: v for k, v in r.to_dict().items() if k != "wall_s"} for r in records]


@pytest.fixture(scope="module")
def in_process() -> list[CaseRecord]:
    records, recorders = run_campaign(SMALL, jobs=1, progress=False)
    assert recorders == {}
    return records


def test_the_default_campaign_is_a_few_hundred_cases_over_both_plans_and_seeds() -> None:
    cases = make_cases(fault_names("all"))
    assert 200 <= len(cases) <= 400
    assert {c.plan for c in cases} == {"put_then_pour", "lift_and_turn"} and {c.seed for c in cases} == {1, 2}
    assert len({c.case_id for c in cases}) == len(cases)
    assert not [c for c in cases if c.plan == "lift_and_turn" and c.moment in ("place", "pour")]
    assert len(make_cases(fault_names("all"), full=True)) > len(cases)
    assert {c.fault for c in make_cases(fault_names("slip,obstacle"), seeds=1)} == {"slip", "obstacle"}


def test_bad_campaign_arguments_are_named() -> None:
    with pytest.raises(CampaignError, match="unknown fault 'pushy'"):
        fault_names("push_light,pushy")
    with pytest.raises(CampaignError, match="--seeds must be >= 1"):
        make_cases(["push_light"], seeds=0)


@pytest.mark.parametrize("argv", [["faults", "--faults", "gremlins"], ["faults", "--seeds", "0"], ["faults", "--jobs", "0"]])
def test_the_cli_refuses_bad_input_with_status_2(argv: list[str], capsys: pytest.CaptureFixture[str]) -> None:
    assert main(argv) == 2
    err = capsys.readouterr().err
    assert err.startswith("famhri faults: ") and "Traceback" not in err


def test_each_small_case_stops_as_its_row_says(in_process: list[CaseRecord]) -> None:
    by_fault = {r.fault: r for r in in_process}
    assert [r.codes[:1] for r in in_process] == [["FLT521"], ["FLT522"], ["FLT511"]]
    for r in in_process:
        assert r.as_expected, (r.case_id, r.why)
        assert r.injected_tick is not None and r.fault_tick is not None and r.fault_tick >= r.injected_tick
        assert r.stop_s is not None and r.stop_s <= BRAKE_TIME_BOUND
        assert r.limit_violations == [] and r.unplanned_contacts == [] and r.log_complete
        assert r.final["at_rest"] and not r.completed
    assert by_fault["request_stop"].latency_ticks is not None and by_fault["request_stop"].latency_ticks <= 2
    assert by_fault["sensor_bias"].injection == {"joint": 4, "bias_rad": 0.05}


def test_the_table_and_its_files(in_process: list[CaseRecord], tmp_path: Path) -> None:
    table = rows(in_process)
    assert [r["fault"] for r in table] == ["sensor_bias", "qp_failure", "request_stop"]  # the catalog's order
    assert all(r["cases"] == 1 and r["as_expected"] == 1 and r["limit_violations"] == 0 for r in table)
    text = text_table(table)
    assert "as expected" in text and text.splitlines()[-1].split()[:3] == ["all", "3", "3"]
    md = markdown_table(table)
    assert "| request_stop at a random tick | at rest within the brake bound | 1 | 1 |" in md
    png = heat_map(in_process, tmp_path / "heat.png")
    assert png.read_bytes()[:4] == b"\x89PNG"
    json.dumps({"rows": table})  # JSON-ready


def test_worker_processes_give_the_same_records(in_process: list[CaseRecord]) -> None:
    records, _ = run_campaign(SMALL, jobs=2, progress=False)
    assert _comparable(records) == _comparable(in_process)


@pytest.mark.slow
def test_a_local_ray_cluster_of_two_workers_gives_the_same_records(in_process: list[CaseRecord]) -> None:
    pytest.importorskip("ray")
    records, _ = run_campaign(SMALL, jobs=2, use_ray=True, progress=False)
    assert _comparable(records) == _comparable(in_process)
