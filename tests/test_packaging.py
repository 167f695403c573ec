"""The distribution installs every package of the tree, and the docs' code table matches the code."""

from __future__ import annotations

import re
import tomllib
from pathlib import Path

import famhri_rt.skills.reachability  # noqa: F401  (registers the kinematic pass's FAM4xx codes)
from famhri_rt.dsl.codes import CODES
from famhri_rt.safety.faults import FAULTS

ROOT = Path(__file__).resolve().parents[1]
NAMESPACE = {"famhri_rt": "famhri_rt", "dsl": "famhri_rt.dsl", "safety": "famhri_rt.safety", "sim": "famhri_rt.sim"}


def _declared() -> set[str]:
    cfg = tomllib.loads((ROOT / "pyproject.toml").read_text())["tool"]["setuptools"]
    assert cfg["package-dir"] == {v: k for k, v in NAMESPACE.items()}
    return set(cfg["packages"])


def test_every_package_folder_is_declared() -> None:
    found = set()
    for folder, name in NAMESPACE.items():
        for init in (ROOT / folder).rglob("__init__.py"):
            rel = init.parent.relative_to(ROOT / folder).parts
            found.add(".".join((name, *rel)))
    assert found == _declared()


def test_docs_code_table_lists_exactly_the_codes() -> None:
    text = (ROOT / "docs" / "codes.md").read_text()
    rows = dict(re.findall(r"^\| ((?:FAM|FLT)\d{3}) \| (\w+) \|", text, flags=re.M))
    expected = {c.code: c.severity.value for c in CODES.values()} | {f.code: f.severity.value for f in FAULTS}
    assert rows == expected
