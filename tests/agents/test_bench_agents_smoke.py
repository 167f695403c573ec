"""Smoke test of benchmarks/bench_agents.py: three labelled commands, ``--json --no-kinematic``, the keys are there.

It loads the embedded backend's model (about 5 s of its about 7 s); not marked slow while it stays under 10 s.
"""

from __future__ import annotations

import importlib.util
import json
import sys
from pathlib import Path

import pytest

ROOT = Path(__file__).resolve().parents[2]
KEYS = {"rule_accuracy", "fuzzy_accuracy", "frozen_rule_accuracy", "frozen_fuzzy_accuracy", "command_ms_median",
        "command_ms_p99", "plan_ms_median", "plan_ms_p99", "kinematic_ms_median", "kinematic_ms_p99", "model_load_s",
        "counts", "failures", "loadavg"}


def _bench():  # type: ignore[no-untyped-def]
    spec = importlib.util.spec_from_file_location("bench_agents", ROOT / "benchmarks" / "bench_agents.py")
    assert spec is not None and spec.loader is not None
    mod = importlib.util.module_from_spec(spec)
    sys.modules["bench_agents"] = mod  # its dataclasses look their module up there
    spec.loader.exec_module(mod)
    return mod


def test_bench_agents_json_on_three_commands(tmp_path: Path, capsys: pytest.CaptureFixture[str]) -> None:
    lines = (ROOT / "benchmarks" / "agents" / "commands.jsonl").read_text().splitlines()
    picked = [lines[0], lines[5], lines[-1]]  # a pick, a put on a plate, a fuzzy put at a table point
    path = tmp_path / "three.jsonl"
    path.write_text("\n".join(picked) + "\n")
    assert _bench().main(["--set", str(path), "--json", "--no-kinematic"]) == 0
    out = json.loads(capsys.readouterr().out)
    assert KEYS <= out.keys()
    c = out["counts"]
    assert c["project"]["rule"] + c["project"]["fuzzy"] == 3 and c["frozen"]["rule"] + c["frozen"]["fuzzy"] == 0
    assert out["frozen_rule_accuracy"] is None and out["kinematic_ms_median"] is None
    assert out["command_ms_median"] is not None and len(out["loadavg"]) == 3
    assert len(out["failures"]) == 3 - c["project"]["rule_right"] - c["project"]["fuzzy_right"]
    assert all({"text", "stage", "reason"} <= f.keys() for f in out["failures"])
