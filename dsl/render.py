"""Diagnostics as text, JSON lines and SARIF 2.1.0."""

from __future__ import annotations

import json
from collections.abc import Iterable, Sequence

from . import codes as code_table
from .diagnostics import Diagnostic

SARIF_SCHEMA = "https://json.schemastore.org/sarif-2.1.0.json"


def text_line(d: Diagnostic, filename: str) -> str:
    """``plan.json:14:9: FAM101 error [/steps/3/target]: message``.

    Exactly that shape, one line per finding, with the pointer as it is (``[]`` for
    the whole document); the hint is in the ``json`` and SARIF renderings. Always
    encodable as UTF-8: a lone surrogate (a key written ``"\\udfff"``) is escaped.
    """
    line = f"{filename}:{d.line or 1}:{d.column or 1}: {d.code} {d.severity.value} [{d.pointer}]: {d.message}"
    return line.encode("utf-8", "backslashreplace").decode("utf-8")  # a lone surrogate from a JSON escape prints as \udfff


def to_text(diagnostics: Iterable[Diagnostic], filename: str) -> str:
    """One text line per diagnostic."""
    return "\n".join(text_line(d, filename) for d in diagnostics)


def to_json_lines(diagnostics: Iterable[Diagnostic], filename: str) -> str:
    """One JSON object per line, with ``file`` added."""
    return "\n".join(json.dumps({**d.as_dict(), "file": filename}) for d in diagnostics)


def to_sarif(diagnostics: Sequence[Diagnostic], filename: str, version: str) -> str:
    """A SARIF 2.1.0 log with one run of ``famhri-lint``."""
    used = sorted({d.code for d in diagnostics})
    rules = [
        {"id": c, "shortDescription": {"text": code_table.CODES[c].title}, "defaultConfiguration": {"level": code_table.CODES[c].severity.value}}
        for c in used
    ]
    index = {c: k for k, c in enumerate(used)}
    results = []
    for d in diagnostics:
        msg = d.message + (f" (hint: {d.hint})" if d.hint else "")
        results.append(
            {
                "ruleId": d.code,
                "ruleIndex": index[d.code],
                "level": d.severity.value,
                "message": {"text": msg},
                "locations": [
                    {
                        "physicalLocation": {
                            "artifactLocation": {"uri": filename},
                            "region": {"startLine": d.line or 1, "startColumn": d.column or 1},
                        },
                        "logicalLocations": [{"fullyQualifiedName": d.pointer or "/", "kind": "member"}],
                    }
                ],
                "properties": {"pointer": d.pointer, "step": d.step},
            }
        )
    log = {
        "$schema": SARIF_SCHEMA,
        "version": "2.1.0",
        "runs": [{"tool": {"driver": {"name": "famhri-lint", "version": version, "rules": rules}}, "results": results}],
    }
    return json.dumps(log, indent=2)
