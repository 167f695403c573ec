"""Reading a fuse case: what is accepted, and errors that say what and where."""

from __future__ import annotations

import pytest

from famhri_rt.fusion import InputError
from famhri_rt.fusion.case import parse_case

OK = {"gaze": [[1, 2], [3, 4]], "objects": [{"id": "cup_1", "box": [0, 0, 10, 10]}]}


def test_minimal_case() -> None:
    c = parse_case(OK)
    assert c.gaze.shape == (2, 2) and c.candidates[0].id == "cup_1" and c.px_per_cm is None
    assert not c.widened and c.rejected == ()


def test_optional_fields() -> None:
    c = parse_case({**OK, "px_per_cm": 12.5, "widened": True, "rejected": ["cup_2"], "case": "t7",
                    "objects": [{"id": "cup_1", "box": [0, 0, 10, 10], "mask": [[0, 0], [10, 0], [5, 9]]}]})
    assert c.px_per_cm == 12.5 and c.widened and c.rejected == ("cup_2",) and c.label == "t7"
    assert c.candidates[0].mask.shape == (3, 2)


def test_missing_gaze_samples_are_dropped() -> None:
    c = parse_case({**OK, "gaze": [[1, 2], None, [None, None], [float("nan"), 3], [5, 6]]})
    assert c.gaze.tolist() == [[1.0, 2.0], [5.0, 6.0]]


@pytest.mark.parametrize(
    ("case", "where"),
    [
        ({"objects": []}, "gaze"),
        ({"gaze": []}, "objects"),
        ({**OK, "gaze": "no"}, "gaze"),
        ({**OK, "gaze": [[1, 2, 3]]}, "gaze[0]"),
        ({**OK, "gaze": [[1, "x"]]}, "gaze[0][1]"),
        ({**OK, "gaze": [[1, True]]}, "gaze[0][1]"),
        ({**OK, "gaze": [[1e9, 0]]}, "gaze[0][0]"),
        ({**OK, "objects": {"id": "a"}}, "objects"),
        ({**OK, "objects": ["cup"]}, "objects[0]"),
        ({**OK, "objects": [{"box": [0, 0, 1, 1]}]}, "objects[0].id"),
        ({**OK, "objects": [{"id": "a", "box": [0, 0, 1]}]}, "objects[0].box"),
        ({**OK, "objects": [{"id": "a", "box": [0, 0, 1, None]}]}, "objects[0].box[3]"),
        ({**OK, "objects": [{"id": "a", "box": [5, 0, 1, 1]}]}, "objects[0].box"),
        ({**OK, "objects": [{"id": "a", "box": [0, 0, 1, 1], "mask": [[0, 0], [1, 1]]}]}, "objects[0].mask"),
        ({**OK, "objects": [{"id": "a", "box": [0, 0, 1, 1], "mask": [[0, 0], [1, None], [2, 2]]}]},
         "objects[0].mask[1][1]"),
        ({**OK, "objects": [{"id": "a", "box": [0, 0, 1, 1]}, {"id": "a", "box": [0, 0, 1, 1]}]}, "objects[1].id"),
        ({**OK, "px_per_cm": 0}, "px_per_cm"),
        ({**OK, "px_per_cm": "16"}, "px_per_cm"),
        ({**OK, "widened": 1}, "widened"),
        ({**OK, "rejected": "cup_1"}, "rejected"),
    ],
)
def test_errors_name_the_field(case, where: str) -> None:
    with pytest.raises(InputError) as err:
        parse_case(case)
    assert err.value.where == where
    assert str(err.value).startswith(where)


def test_not_an_object() -> None:
    with pytest.raises(InputError, match="JSON object"):
        parse_case([1, 2])
