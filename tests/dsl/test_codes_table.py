"""The code table: every rule is tested with a failing and a passing plan; codes are stable."""

from __future__ import annotations

import re

import pytest
import test_parse_shapes
import test_rules_arguments
import test_rules_geometry
import test_rules_gripper

from famhri_rt.dsl import codes as code_table
from famhri_rt.dsl.codes import CODES, CodeInfo, Severity, register

ALL_CASES = [*test_parse_shapes.CASES, *test_rules_arguments.CASES, *test_rules_gripper.CASES, *test_rules_geometry.CASES]
BUILT_IN = {c.code: c for c in code_table._TABLE}


def test_every_code_of_the_table_has_a_failing_and_a_passing_plan() -> None:
    covered = {c.code for c in ALL_CASES}
    assert covered == set(BUILT_IN), f"untested: {sorted(set(BUILT_IN) - covered)}; unknown: {sorted(covered - set(BUILT_IN))}"


def test_codes_are_stable_and_well_formed() -> None:
    assert len(BUILT_IN) == len(code_table._TABLE)
    for code, info in BUILT_IN.items():
        assert re.fullmatch(r"FAM[0-3]\d\d", code)
        assert info.severity in (Severity.ERROR, Severity.WARNING)
        assert info.title and info.title[0].islower()
        assert CODES[code] is info


def test_warnings_are_exactly_the_advisory_rules() -> None:
    warnings = {c for c, i in BUILT_IN.items() if i.severity is Severity.WARNING}
    assert warnings == {"FAM009", "FAM010", "FAM111", "FAM208", "FAM209", "FAM210", "FAM211"}


def test_plugin_codes_register_once() -> None:
    info = CodeInfo("FAM499", Severity.ERROR, "target out of kinematic reach")
    try:
        assert register(info) is info and CODES["FAM499"] == info
        register(CodeInfo("FAM499", Severity.ERROR, "target out of kinematic reach"))  # same row: fine
        with pytest.raises(ValueError):
            register(CodeInfo("FAM499", Severity.WARNING, "something else"))
        with pytest.raises(ValueError):
            register(CodeInfo("FAM101", Severity.WARNING, "unknown object id"))
    finally:
        CODES.pop("FAM499", None)


def test_docs_list_the_same_codes(repo_root) -> None:  # type: ignore[no-untyped-def]
    """docs/codes.md names every code; where a line gives one code and a severity, they agree."""
    doc = repo_root / "docs" / "codes.md"
    if not doc.exists():
        pytest.skip("docs/codes.md is not written yet")
    text = doc.read_text(encoding="utf-8")
    missing = set(BUILT_IN) - set(re.findall(r"FAM\d{3}", text))
    assert not missing, f"missing from docs/codes.md: {sorted(missing)}"
    for line in text.splitlines():
        found, sev = set(re.findall(r"FAM\d{3}", line)), set(re.findall(r"\b(error|warning)\b", line))
        if len(found) == 1 and len(sev) == 1 and (code := found.pop()) in BUILT_IN:
            assert BUILT_IN[code].severity.value == sev.pop(), line
