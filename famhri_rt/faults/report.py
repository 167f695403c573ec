"""The campaign's table: one row per fault type, as text, Markdown, JSON, and a heat map.

Per fault type: ``cases``; ``as_expected`` (cases whose record meets the
expectation table); ``worst_stop_s``, the longest time from a fault to rest
over the type's stops (``None`` when none of its cases stopped);
``limit_violations``, the commanded limits broken during its stops (count of
joint x quantity breaches plus the executor's stop monitor's faults);
``unplanned_contacts``, the unplanned contact pairs during its stops. The
heat map shows the share as expected per fault type x moment (PNG,
matplotlib, Agg). Never raises.
"""

from __future__ import annotations

from pathlib import Path
from typing import Any

from .catalog import FAULT_TYPES
from .expectations import EXPECTATIONS
from .moments import MOMENTS
from .record import CaseRecord

COLUMNS = ("fault", "cases", "as_expected", "worst_stop_s", "limit_violations", "unplanned_contacts")


def rows(records: list[CaseRecord]) -> list[dict[str, Any]]:
    """One row per fault type present, in the catalog's order (see the module docstring)."""
    out = []
    for name in FAULT_TYPES:
        mine = [r for r in records if r.fault == name]
        if not mine:
            continue
        stops = [r.stop_s for r in mine if r.stopped and r.stop_s is not None]
        out.append({"fault": name, "cases": len(mine), "as_expected": sum(r.as_expected for r in mine),
                    "worst_stop_s": round(max(stops), 4) if stops else None,
                    "limit_violations": sum(len(r.limit_violations) for r in mine),
                    "unplanned_contacts": sum(len(r.unplanned_contacts) for r in mine)})
    return out


def totals(table: list[dict[str, Any]]) -> dict[str, Any]:
    """The sum row over every fault type."""
    stops = [r["worst_stop_s"] for r in table if r["worst_stop_s"] is not None]
    return {"fault": "all", "cases": sum(r["cases"] for r in table), "as_expected": sum(r["as_expected"] for r in table),
            "worst_stop_s": max(stops) if stops else None,
            "limit_violations": sum(r["limit_violations"] for r in table),
            "unplanned_contacts": sum(r["unplanned_contacts"] for r in table)}


def _cells(r: dict[str, Any]) -> list[str]:
    stop = "-" if r["worst_stop_s"] is None else f"{r['worst_stop_s']:.3f}"
    return [r["fault"], str(r["cases"]), str(r["as_expected"]), stop, str(r["limit_violations"]),
            str(r["unplanned_contacts"])]


def text_table(table: list[dict[str, Any]]) -> str:
    """Aligned plain-text table with a total line."""
    head = ["fault", "cases", "as expected", "worst stop s", "limit violations", "unplanned contacts"]
    body = [_cells(r) for r in table] + [_cells(totals(table))]
    widths = [max(len(x[i]) for x in [head, *body]) for i in range(len(head))]
    fmt = "  ".join("{:<%d}" % widths[0] if i == 0 else "{:>%d}" % w for i, w in enumerate(widths))
    lines = [fmt.format(*head), "  ".join("-" * w for w in widths)]
    lines += [fmt.format(*c) for c in body[:-1]] + ["  ".join("-" * w for w in widths), fmt.format(*body[-1])]
    return "\n".join(lines)


def markdown_table(table: list[dict[str, Any]]) -> str:
    """GitHub Markdown: the fault's row wording, its expectation, and the measured columns."""
    lines = ["| fault | expected | cases | as expected | worst stop (s) | limit violations | unplanned contacts |",
             "|---|---|---:|---:|---:|---:|---:|"]
    for r in [*table, totals(table)]:
        exp = EXPECTATIONS.get(r["fault"])
        label = exp.row if exp is not None else "**all**"
        c = _cells(r)
        lines.append(f"| {label} | {exp.expected if exp else ''} | {c[1]} | {c[2]} | {c[3]} | {c[4]} | {c[5]} |")
    return "\n".join(lines) + "\n"


def unexpected_lines(records: list[CaseRecord]) -> list[str]:
    """One line per case not as expected: its id and why."""
    return [f"{r.case_id}: {'; '.join(r.why)}" for r in records if not r.as_expected]


def heat_map(records: list[CaseRecord], path: Path) -> Path:
    """Write the share as expected, fault type x moment, to ``path`` (PNG); blank where no case ran."""
    import matplotlib

    matplotlib.use("Agg")
    import matplotlib.pyplot as plt
    import numpy as np

    faults = [f for f in FAULT_TYPES if any(r.fault == f for r in records)]
    share = np.full((len(faults), len(MOMENTS)), np.nan)
    counts = np.zeros_like(share)
    for i, f in enumerate(faults):
        for j, m in enumerate(MOMENTS):
            mine = [r for r in records if r.fault == f and r.moment == m]
            if mine:
                share[i, j] = sum(r.as_expected for r in mine) / len(mine)
                counts[i, j] = len(mine)
    fig, ax = plt.subplots(figsize=(8, 0.42 * len(faults) + 1.6))
    cmap = plt.get_cmap("RdYlGn").with_extremes(bad="#dddddd")
    im = ax.imshow(np.ma.masked_invalid(share), cmap=cmap, vmin=0.0, vmax=1.0, aspect="auto")
    for i in range(len(faults)):
        for j in range(len(MOMENTS)):
            if counts[i, j]:
                ax.text(j, i, f"{share[i, j]:.0%}\n{int(counts[i, j])}", ha="center", va="center", fontsize=7)
    ax.set_xticks(range(len(MOMENTS)), MOMENTS)
    ax.set_yticks(range(len(faults)), faults)
    ax.set_title("share of cases as expected (fault type x moment; number of cases)")
    fig.colorbar(im, ax=ax, fraction=0.03)
    fig.tight_layout()
    path.parent.mkdir(parents=True, exist_ok=True)
    fig.savefig(path, dpi=90)
    plt.close(fig)
    return path
