"""``benchmarks/bench_verify.py`` runs and answers in its documented shape (no timing is asserted)."""

from __future__ import annotations

import contextlib
import importlib.util
import io
import json
from pathlib import Path


def test_bench_verify_json_output(repo_root: Path) -> None:
    spec = importlib.util.spec_from_file_location("bench_verify", repo_root / "benchmarks" / "bench_verify.py")
    assert spec is not None and spec.loader is not None
    bench = importlib.util.module_from_spec(spec)
    spec.loader.exec_module(bench)
    for extra in ([], ["--paper"], ["--broken"]):
        out = io.StringIO()
        with contextlib.redirect_stdout(out):
            assert bench.main(["--runs", "20", "--warmup", "2", "--json", *extra]) == 0
        (line,) = out.getvalue().splitlines()
        result = json.loads(line)
        assert result["steps"] == 20 and result["runs"] == 20
        assert 0 < result["median_us"] <= result["p99_us"]
        assert (result["diagnostics"] > 0) is ("--broken" in extra)
