"""Reading one fusion case (the ``famhri fuse`` JSON line) into typed inputs, with located errors.

A case is a JSON object::

    {"gaze": [[u, v], ...],                      # one word window, time order, px
     "objects": [{"id": "cup_1", "box": [x0, y0, x1, y1], "mask": [[u, v], ...]}, ...],
     "px_per_cm": 12.5,                          # optional image scale at the table
     "widened": false,                           # optional: window already widened (rule C2)
     "rejected": ["cup_2"],                      # optional: candidates the user refused
     "case": "any label"}                        # optional, echoed back

A gaze sample may be ``null`` or ``[null, null]`` (no gaze point, e.g. not
projectable); it is dropped, as are non-finite values. ``mask`` is optional
(``null`` or a polygon of >= 3 vertices). Keys not listed are ignored. Every
problem raises :class:`~famhri_rt.fusion.errors.InputError` whose ``where`` is
the path of the offending field (``objects[1].box``).
"""

from __future__ import annotations

import math
from dataclasses import dataclass
from typing import Any

import numpy as np

from famhri_rt.fusion.candidate import Candidate
from famhri_rt.fusion.errors import InputError

__all__ = ["FuseCase", "parse_case", "MAX_COORD_PX"]

#: Largest accepted coordinate magnitude (px); anything larger is not an image coordinate.
MAX_COORD_PX: float = 1e6


@dataclass(frozen=True)
class FuseCase:
    """A parsed case: usable gaze (N, 2) px, candidates, optional scale, C2 state, refusals."""

    gaze: np.ndarray
    candidates: list[Candidate]
    px_per_cm: float | None = None
    widened: bool = False
    rejected: tuple[str, ...] = ()
    label: Any = None


def _number(v: Any, where: str, allow_missing: bool = False) -> float | None:
    if v is None and allow_missing:
        return None
    if isinstance(v, bool) or not isinstance(v, (int, float)):
        raise InputError(f"expected a number, got {type(v).__name__}", where=where)
    try:
        x = float(v)
    except OverflowError:  # an integer beyond the float range: as infinite as 1e999
        x = math.inf if v > 0 else -math.inf
    if math.isnan(x) or math.isinf(x):
        if allow_missing:
            return None
        raise InputError("expected a finite number", where=where)
    if abs(x) > MAX_COORD_PX:
        raise InputError(f"value {x:g} out of range (|value| > {MAX_COORD_PX:g})", where=where)
    return x


def _points(v: Any, where: str, allow_missing: bool) -> list[tuple[float, float] | None]:
    if not isinstance(v, list):
        raise InputError(f"expected a list of [u, v] points, got {type(v).__name__}", where=where)
    out: list[tuple[float, float] | None] = []
    for i, p in enumerate(v):
        w = f"{where}[{i}]"
        if p is None and allow_missing:
            out.append(None)
            continue
        if not isinstance(p, list) or len(p) != 2:
            raise InputError("expected a point [u, v]", where=w)
        u = _number(p[0], f"{w}[0]", allow_missing)
        q = _number(p[1], f"{w}[1]", allow_missing)
        out.append(None if u is None or q is None else (u, q))
    return out


def _candidate(obj: Any, where: str) -> Candidate:
    if not isinstance(obj, dict):
        raise InputError(f"expected an object {{id, box, mask}}, got {type(obj).__name__}", where=where)
    oid = obj.get("id")
    if not isinstance(oid, str) or not oid:
        raise InputError("expected a non-empty string id", where=f"{where}.id")
    box = obj.get("box")
    if not isinstance(box, list) or len(box) != 4:
        raise InputError("expected a box [x0, y0, x1, y1]", where=f"{where}.box")
    coords = tuple(_number(c, f"{where}.box[{i}]") for i, c in enumerate(box))
    mask_in = obj.get("mask")
    mask = None
    if mask_in is not None:
        pts = _points(mask_in, f"{where}.mask", allow_missing=False)
        mask = np.asarray(pts, dtype=float).reshape(-1, 2)
    try:
        return Candidate(id=oid, box=coords, mask=mask)  # type: ignore[arg-type]
    except InputError as err:
        raise err.prefixed(where) from None


def parse_case(data: Any) -> FuseCase:
    """Validate a decoded JSON case; raises :class:`InputError` naming what and where."""
    if not isinstance(data, dict):
        raise InputError(f"a case must be a JSON object, got {type(data).__name__}")
    if "gaze" not in data:
        raise InputError("missing field", where="gaze")
    if "objects" not in data:
        raise InputError("missing field", where="objects")
    gaze_pts = [p for p in _points(data["gaze"], "gaze", allow_missing=True) if p is not None]
    objects = data["objects"]
    if not isinstance(objects, list):
        raise InputError(f"expected a list of objects, got {type(objects).__name__}", where="objects")
    candidates = [_candidate(o, f"objects[{i}]") for i, o in enumerate(objects)]
    seen: set[str] = set()
    for i, c in enumerate(candidates):
        if c.id in seen:
            raise InputError(f"duplicate id {c.id!r}", where=f"objects[{i}].id")
        seen.add(c.id)
    scale = data.get("px_per_cm")
    if scale is not None:
        scale = _number(scale, "px_per_cm")
        if scale is None or scale <= 0.0:
            raise InputError("expected a positive number (px per cm at the table)", where="px_per_cm")
    widened = data.get("widened", False)
    if not isinstance(widened, bool):
        raise InputError("expected true or false", where="widened")
    rejected = data.get("rejected", [])
    if not isinstance(rejected, list) or not all(isinstance(r, str) for r in rejected):
        raise InputError("expected a list of object ids", where="rejected")
    label = data.get("case")
    if isinstance(label, float) and not math.isfinite(label):
        raise InputError("expected a finite number, a string or true/false (it is echoed back as JSON)", where="case")
    return FuseCase(
        gaze=np.asarray(gaze_pts, dtype=float).reshape(-1, 2),
        candidates=candidates,
        px_per_cm=scale,
        widened=widened,
        rejected=tuple(rejected),
        label=label,
    )
