"""Run a list of cases through the shared runner and collect their judged records.

:func:`run_campaign` spreads the cases with :func:`famhri_rt.parallel.run_tasks`
(in this process, ``jobs`` worker processes, or Ray tasks) and returns the
records in the order of the cases, with the executor recorders of the
unexpected cases that asked for plots. Each record is re-judged here from
its data, so the verdict never depends on where the case ran. Progress goes
to stderr. With ``franka`` (a :class:`~.run_case_franka.FrankaTarget`) the
cases run one at a time on that robot instead (:mod:`.run_case_franka`).
Raises only ``RuntimeError`` when Ray is asked for and missing.
"""

from __future__ import annotations

import json
from pathlib import Path
from typing import Any

from .cases import Case
from .judge import judge
from .record import CaseRecord
from .run_case import run_case


def _describe(r: dict[str, Any]) -> str:
    got = ",".join(r.get("codes") or []) or ("completed" if r.get("completed") else "-")
    return f"{r['case_id']}: {got} {'ok' if r.get('as_expected') else 'UNEXPECTED'}"


def run_campaign(cases: list[Case], jobs: int = 1, use_ray: bool = False, ray_address: str | None = None,
                 progress: bool = True, stream: Path | None = None,
                 franka: Any = None) -> tuple[list[CaseRecord], dict[str, Any]]:
    """The judged records of ``cases`` (in order) and ``{case_id: recorder}`` for plots.

    With ``stream``, every record is appended to that JSON-lines file as it
    arrives (in the order they finish), so a campaign cut short keeps its cases.
    """
    from famhri_rt.parallel import progress_printer, run_tasks

    tick = progress_printer(len(cases), _describe, "case", lambda r: bool(r.get("as_expected"))) if progress else None
    if stream is not None:
        stream.parent.mkdir(parents=True, exist_ok=True)
        stream.write_text("", encoding="utf-8")

    def arrived(r: dict[str, Any]) -> None:
        if stream is not None:
            with stream.open("a", encoding="utf-8") as f:
                f.write(json.dumps({k: v for k, v in r.items() if not k.startswith("_")}) + "\n")
        if tick is not None:
            tick(r)

    if franka is not None:
        from .run_case_franka import run_franka_cases

        raw = run_franka_cases(cases, franka, on_result=arrived)
    else:
        raw = run_tasks(run_case, cases, jobs=jobs, use_ray=use_ray, ray_address=ray_address, on_result=arrived)
    recorders: dict[str, Any] = {}
    records = []
    for r in raw:
        rec_obj = r.pop("_recorder", None)
        rec = judge(CaseRecord.from_dict(r))
        if rec_obj is not None:
            recorders[rec.case_id] = rec_obj
        records.append(rec)
    return records, recorders
