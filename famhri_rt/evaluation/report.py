"""The measured evaluation beside the paper's: one summary, rendered as JSON, text, Markdown and a PNG chart.

:func:`summarise` groups the trial dicts of :mod:`.run` by template key:
scenarios (S1-S4) and per-command rows. Per group: trials, successes, success
(share, 0-1) beside the paper's; medians over the successful trials (over all
trials when none succeeded) of the interaction time (s: speech + processing +
hovers + answers, robot execution excluded; ``speech_processing_s`` without the
confirmations' hovers and answers), the processing time (ms) and its
split by stage (ms): ``command``, ``detection`` (the glasses frames' and the
robot view's detector), ``fusion``, ``alignment``, ``planning`` (with the
kinematic pass, also shown on its own), and the execution time (s); and every
failure with its stage and reason. The ablation line is the share of successes
over the rows' rule-based and fuzzy commands beside the paper's.
Paper numbers: SPEC.md (comparison table, appendix per-command table, ablation).
"""

from __future__ import annotations

import statistics
from collections.abc import Sequence
from pathlib import Path
from typing import Any

from .ablation import PAPER_ABLATION
from .rows import TEMPLATES

STAGES: tuple[str, ...] = ("command", "detection", "fusion", "alignment", "planning")
Summary = dict[str, Any]


def _median(xs: Sequence[float]) -> float | None:
    return round(float(statistics.median(xs)), 3) if xs else None


def _stage(r: dict[str, Any], name: str) -> float:
    ms = r.get("stage_ms") or {}
    return ms.get(name, 0.0) + (ms.get("robot_view", 0.0) if name == "detection" else 0.0)


def group(results: Sequence[dict[str, Any]]) -> dict[str, Any]:
    """The summary of one group of trial dicts of one template."""
    t = TEMPLATES[results[0]["key"]]
    ok = [r for r in results if r.get("success")]
    base = ok or [r for r in results if "stage_ms" in r]
    return {
        "scenario": t.scenario, "style": t.style, "text": t.text, "trials": len(results), "successes": len(ok),
        "success": round(len(ok) / len(results), 3), "paper_success": t.paper_success / 100.0,
        "interaction_time_s": _median([r["interaction_time_s"] for r in base]), "paper_interaction_time_s": t.paper_time_s,
        "speech_processing_s": _median([r["speech_s"] + r["processing_ms"] / 1e3 for r in base if "speech_s" in r]),
        "processing_ms_median": _median([r["processing_ms"] for r in base]),
        "stage_ms_median": {s: _median([_stage(r, s) for r in base]) for s in STAGES},
        "kinematic_ms_median": _median([r["kinematic_ms"] for r in base]),
        "execution_s": _median([r["execution_s"] for r in base if r.get("execution_s")]),
        "failures": [{"seed": r["seed"], "say": r.get("say"), "stage": r.get("failure_stage"), "reason": r.get("failure")}
                     for r in results if not r.get("success")],
    }


def summarise(results: Sequence[dict[str, Any]], ablation: str = "full") -> Summary:
    """``{"scenarios": {S1: ...}, "commands": {row: ...}, "ablation": {...}}`` (see the module docstring)."""
    by_key: dict[str, list[dict[str, Any]]] = {}
    for r in results:
        by_key.setdefault(r["key"], []).append(r)
    scenarios = {k: group(v) for k, v in by_key.items() if k in ("S1", "S2", "S3", "S4")}
    commands = {k: group(v) for k, v in by_key.items() if k not in scenarios}
    rows = [r for r in results if r["key"] in commands]
    share = {s: (round(sum(bool(r.get("success")) for r in rs) / len(rs), 3) if rs else None)
             for s, rs in (("rule", [r for r in rows if r["style"] == "rule"]),
                           ("fuzzy", [r for r in rows if r["style"] == "fuzzy"]))}
    paper = PAPER_ABLATION[ablation]
    return {"scenarios": scenarios, "commands": commands,
            "ablation": {"name": ablation, **share, "paper_rule": paper[0], "paper_fuzzy": paper[1]}}


def _fmt(x: float | None, spec: str = ".1f") -> str:
    return "-" if x is None else format(x, spec)


def _lines(summary: Summary) -> tuple[list[str], list[list[str]]]:
    head = ["group", "success %", "paper %", "interaction s", "paper s", "speech+proc s", "processing ms", *[f"{s} ms" for s in STAGES],
            "kinematic ms", "execution s", "n"]
    body = []
    for part in ("scenarios", "commands"):
        for key, g in summary[part].items():
            body.append([key, f"{100 * g['success']:.0f}", f"{100 * g['paper_success']:.0f}", _fmt(g["interaction_time_s"], ".2f"),
                         _fmt(g["paper_interaction_time_s"]), _fmt(g["speech_processing_s"], ".2f"),
                         _fmt(g["processing_ms_median"], ".0f"),
                         *[_fmt(g["stage_ms_median"][s], ".0f") for s in STAGES], _fmt(g["kinematic_ms_median"], ".0f"),
                         _fmt(g["execution_s"], ".1f"), str(g["trials"])])
    return head, body


def _ablation_line(summary: Summary) -> str:
    a = summary["ablation"]
    if a["rule"] is None and a["fuzzy"] is None:
        return f"ablation {a['name']} (run --commands paper to score it on the rows' rule-based and fuzzy commands)"
    return (f"ablation {a['name']}: rule {_fmt(a['rule'], '.2f')} | fuzzy {_fmt(a['fuzzy'], '.2f')} "
            f"(paper {a['paper_rule']:.2f} | {a['paper_fuzzy']:.2f})")


def _failures(summary: Summary) -> list[str]:
    return [f"{key} seed {f['seed']} [{f['stage']}] {f['reason']} ({f['say']!r})"
            for part in ("scenarios", "commands") for key, g in summary[part].items() for f in g["failures"]]


def text_table(summary: Summary) -> str:
    """A fixed-width table, the ablation line and the failures."""
    head, body = _lines(summary)
    width = [max(len(r[k]) for r in [head, *body]) for k in range(len(head))]
    rows = ["  ".join(c.rjust(w) if k else c.ljust(w) for k, (c, w) in enumerate(zip(r, width))) for r in [head, *body]]
    fails = _failures(summary)
    return "\n".join(rows + ["", _ablation_line(summary)] + (["", "failures:"] + ["  " + f for f in fails] if fails else []))


def markdown_table(summary: Summary) -> str:
    """The same as Markdown."""
    head, body = _lines(summary)
    out = ["| " + " | ".join(head) + " |", "|" + "---|" * len(head)] + ["| " + " | ".join(r) + " |" for r in body]
    out += ["", _ablation_line(summary)]
    fails = _failures(summary)
    return "\n".join(out + (["", "Failures:", ""] + [f"- {f}" for f in fails] if fails else [])) + "\n"


def chart(summary: Summary, path: str | Path) -> Path:
    """A PNG (matplotlib, Agg) of success % and interaction time, measured beside the paper's, per group."""
    import matplotlib

    matplotlib.use("Agg")
    import matplotlib.pyplot as plt
    import numpy as np

    groups = [(k, g) for part in ("scenarios", "commands") for k, g in summary[part].items()]
    y = np.arange(len(groups))
    fig, axes = plt.subplots(1, 2, figsize=(12, 1.2 + 0.38 * len(groups)), sharey=True)
    panels = (("success %", lambda g: 100 * g["success"], lambda g: 100 * g["paper_success"]),
              ("interaction time s (median)", lambda g: g["interaction_time_s"] or 0.0,
               lambda g: g["paper_interaction_time_s"] or 0.0))
    for ax, (title, ours, paper) in zip(axes, panels):
        ax.barh(y - 0.2, [ours(g) for _, g in groups], 0.4, label="measured", color="#3b7dd8")
        ax.barh(y + 0.2, [paper(g) for _, g in groups], 0.4, label="paper (FAM-HRI)", color="#bbbbbb")
        ax.set_title(title)
        ax.grid(axis="x", alpha=0.3)
    axes[0].set_yticks(y, [k for k, _ in groups])
    axes[0].invert_yaxis()
    axes[0].legend(loc="lower left", fontsize=8)
    fig.suptitle(_ablation_line(summary), fontsize=9)
    fig.tight_layout()
    out = Path(path)
    fig.savefig(out, dpi=110)
    plt.close(fig)
    return out
