"""Conflict resolution: select (C1, with confirmation), widen (C2), ask_each (C3), give_up."""

from __future__ import annotations

import numpy as np
import pytest

from fusion_helpers import around, square
from famhri_rt.fusion import AskEach, Candidate, FusionParams, GiveUp, Select, Widen, resolve

A, B, C = (100.0, 300.0), (340.0, 300.0), (580.0, 300.0)


def steady(at: tuple[float, float], n: int = 12, seed: int = 0) -> np.ndarray:
    return around(np.random.default_rng(seed), at, n, sigma=2.0)


def test_c1_select_asks_for_confirmation(row) -> None:
    d = resolve(steady(B), row)
    assert isinstance(d, Select) and d.id == "b" and d.confirm
    assert d.candidates[0] == "b" and set(d.candidates) == {"a", "b", "c"}
    assert d.distance_px == 0.0 and d.threshold_px == pytest.approx(80.0) and d.rule == "fixation"


def test_candidates_are_ordered_by_the_filters_cost(row) -> None:
    d = resolve(steady((300.0, 300.0)), row)
    assert isinstance(d, Select) and d.candidates == ("b", "a", "c")


def test_distance_is_measured_from_the_box_when_there_is_no_mask() -> None:
    cup = [square("cup", 200.0, 200.0, half=20.0)]  # box 180..220
    assert isinstance(resolve(steady((290.0, 200.0)), cup), Select)  # 70 px right of the box
    d = resolve(steady((310.0, 200.0)), cup)  # 90 px
    assert isinstance(d, Widen) and d.reason == "gaze_off_objects"


def test_distance_is_measured_from_the_mask_boundary_not_the_box() -> None:
    """An L-shaped mask in a 400 px box: gaze in the empty quarter is inside the box, 141 px from the mask."""
    ell = np.array([[0, 0], [400, 0], [400, 200], [200, 200], [200, 400], [0, 400]], dtype=float)
    with_mask = [Candidate("plate", (0.0, 0.0, 400.0, 400.0), mask=ell)]
    box_only = [Candidate("plate", (0.0, 0.0, 400.0, 400.0))]
    g = steady((300.0, 300.0))
    assert isinstance(resolve(g, box_only), Select)
    d = resolve(g, with_mask)
    assert isinstance(d, Widen)
    inside = resolve(steady((100.0, 100.0)), with_mask)
    assert isinstance(inside, Select) and inside.distance_px == 0.0


def test_threshold_scales_with_px_per_cm_and_can_be_set_in_px() -> None:
    cup = [square("cup", 200.0, 200.0, half=20.0)]
    g = steady((320.0, 200.0))  # 100 px from the box
    assert isinstance(resolve(g, cup, params=FusionParams(px_per_cm=16.0)), Widen)  # 5 cm = 80 px
    assert isinstance(resolve(g, cup, params=FusionParams(px_per_cm=24.0)), Select)  # 5 cm = 120 px
    assert isinstance(resolve(g, cup, params=FusionParams(select_distance_px=150.0)), Select)
    assert isinstance(resolve(g, cup, params=FusionParams(select_distance_cm=8.0)), Select)  # 128 px


def test_c2_no_usable_gaze_widens(row) -> None:
    for gaze in ([], [[float("nan"), 1.0]], [None, [None, None]]):
        d = resolve(gaze, row)
        assert isinstance(d, Widen) and d.reason == "no_gaze"


def test_c3_after_widening_ask_each_in_the_order_given_without_gaze(row) -> None:
    d = resolve([], row, widened=True)
    assert isinstance(d, AskEach) and d.candidates == ("a", "b", "c")


def test_c3_after_widening_ask_each_by_cost_when_gaze_is_off(row) -> None:
    d = resolve(steady((600.0, 500.0)), row, widened=True)  # 180 px below c
    assert isinstance(d, AskEach) and d.candidates == ("c", "b", "a")


def test_optics_without_a_fixation_widens(row) -> None:
    d = resolve([A, B], row, method="optics")
    assert isinstance(d, Widen) and d.reason == "no_fixation"


def test_give_up_without_candidates() -> None:
    d = resolve(steady(B), [])
    assert isinstance(d, GiveUp) and d.reason == "no_candidates"


def test_rejected_candidates_are_skipped_and_all_rejected_gives_up(row) -> None:
    d = resolve(steady((500.0, 300.0)), row, rejected=["b"])
    assert isinstance(d, Select) and d.id == "c" and d.candidates == ("c", "a")
    refused = resolve(steady(B), row, rejected=["b"], widened=True)  # looked at b, said no to b
    assert isinstance(refused, AskEach) and refused.candidates == ("a", "c")
    gone = resolve(steady(B), row, rejected=["a", "b", "c"])
    assert isinstance(gone, GiveUp) and gone.reason == "all_rejected"


def test_decisions_serialise_with_id_and_decision(row) -> None:
    for d in (resolve(steady(B), row), resolve([], row), resolve([], row, widened=True), resolve([], [])):
        out = d.to_dict()
        assert "id" in out and out["decision"] in {"select", "widen", "ask_each", "give_up"}
        if out["decision"] in {"select", "ask_each"}:
            assert isinstance(out["candidates"], list)


def test_deterministic(row) -> None:
    g = np.random.default_rng(9).uniform(0, 700, (17, 2))
    assert resolve(g, row).to_dict() == resolve(g.copy(), row).to_dict()
