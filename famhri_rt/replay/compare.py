"""Whether a replay came out as its episode did: referred objects, plan and outcome.

Both sides are the ``famhri interact --json`` object (``outcome.json`` of the
episode, and the replay's own). Three comparisons, each ``{"same": bool,
"recorded": ..., "replayed": ..., "why": str}``:

- ``referred``: the same list; object ids equal, table points ``{"table": [x, y]}``
  within ``tol_m`` (m, Euclidean);
- ``plan``: the same steps; every string, boolean and key equal, every number within
  ``tol_m``. Plan numbers are metres (table positions, offsets) or degrees (rotations),
  and robot-image points are pixels, so 5 mm is 0.005 deg or 0.005 px there: in
  practice those must be equal;
- ``outcome``: the same ``success`` and ``failure_stage``, the same fault codes in
  order, and the same confirmations (objects asked about, answers) in order.

Never raises on what the documents hold: an odd value is a difference.
"""

from __future__ import annotations

import math
from typing import Any

#: Default tolerance on plan numbers and table points (m).
TOL_M = 0.005


def _close(a: Any, b: Any, tol: float, path: str) -> str:
    """``""`` when ``a`` and ``b`` agree (numbers within ``tol``), else where and how they differ."""
    where = path or "/"
    if isinstance(a, bool) or isinstance(b, bool) or not all(isinstance(x, (int, float, dict, list)) for x in (a, b)):
        return "" if a == b and type(a) is type(b) else f"{where}: {a!r} != {b!r}"
    if isinstance(a, (int, float)) and isinstance(b, (int, float)):
        return "" if abs(float(a) - float(b)) <= tol else f"{where}: {a!r} vs {b!r} (more than {tol} apart)"
    if isinstance(a, dict) and isinstance(b, dict):
        if a.keys() != b.keys():
            return f"{where}: keys {sorted(a)} != {sorted(b)}"
        for k in a:
            why = _close(a[k], b[k], tol, f"{path}/{k}")
            if why:
                return why
        return ""
    if isinstance(a, list) and isinstance(b, list):
        if len(a) != len(b):
            return f"{where}: {len(a)} items != {len(b)}"
        for i, (x, y) in enumerate(zip(a, b)):
            why = _close(x, y, tol, f"{path}/{i}")
            if why:
                return why
        return ""
    return f"{where}: {a!r} != {b!r}"


def _table(r: Any) -> list[float] | None:
    if isinstance(r, dict) and isinstance(r.get("table"), list) and len(r["table"]) >= 2:
        try:
            return [float(v) for v in r["table"][:2]]
        except (TypeError, ValueError):
            return None
    return None


def compare_referred(recorded: Any, replayed: Any, tol_m: float = TOL_M) -> dict[str, Any]:
    """The referred objects compared (see the module docstring)."""
    why = ""
    if not isinstance(recorded, list) or not isinstance(replayed, list):
        why = "referred is not a list"
    elif len(recorded) != len(replayed):
        why = f"{len(recorded)} referred recorded, {len(replayed)} replayed"
    else:
        for k, (a, b) in enumerate(zip(recorded, replayed)):
            ta, tb = _table(a), _table(b)
            if ta is not None and tb is not None:
                d = math.dist(ta, tb)
                if d > tol_m:
                    why = f"target {k}: table points {d * 1e3:.1f} mm apart"
                    break
            elif a != b:
                why = f"target {k}: {a!r} recorded, {b!r} replayed"
                break
    return {"same": not why, "recorded": recorded, "replayed": replayed, "why": why}


def compare_plan(recorded: Any, replayed: Any, tol_m: float = TOL_M) -> dict[str, Any]:
    """The plans compared (see the module docstring); ``None`` on both sides (no plan) is the same."""
    why = _close(recorded, replayed, tol_m, "")
    return {"same": not why, "recorded": recorded, "replayed": replayed, "why": why, "tolerance_m": tol_m}


def _items(value: Any) -> list[Any]:
    return value if isinstance(value, list) else [] if value is None else [value]


def outcome_summary(doc: Any) -> dict[str, Any]:
    """What of an outcome is compared: success, failure stage, fault codes, confirmations (object, answer)."""
    d = doc if isinstance(doc, dict) else {}
    return {"success": d.get("success"), "failure_stage": d.get("failure_stage"),
            "faults": [f.get("code") if isinstance(f, dict) else f for f in _items(d.get("faults"))],
            "confirmations": [[c.get("object"), c.get("answer")] if isinstance(c, dict) else c
                              for c in _items(d.get("confirmations"))]}


def compare_outcome(recorded: dict[str, Any], replayed: dict[str, Any]) -> dict[str, Any]:
    """The outcomes compared (see the module docstring)."""
    a, b = outcome_summary(recorded), outcome_summary(replayed)
    why = next((f"{k}: {a[k]!r} recorded, {b[k]!r} replayed" for k in a if a[k] != b[k]), "")
    return {"same": not why, "recorded": a, "replayed": b, "why": why}


def compare(recorded: dict[str, Any], replayed: dict[str, Any], tol_m: float = TOL_M) -> dict[str, Any]:
    """The three comparisons and ``same`` (all three hold)."""
    out = {"referred": compare_referred(recorded.get("referred"), replayed.get("referred"), tol_m),
           "plan": compare_plan(recorded.get("plan"), replayed.get("plan"), tol_m),
           "outcome": compare_outcome(recorded, replayed)}
    return {"same": all(v["same"] for v in out.values()), **out}
