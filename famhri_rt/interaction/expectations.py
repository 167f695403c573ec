"""What the user meant, as effects to judge (``famhri interact --expect``, the ``famhri eval`` templates).

An expectation is ``KIND:ARGS`` (objects by scene id, numbers in m or degrees):

=================  ======================================  ===============================
``on:A,B``         A rests on B                             "put A on B"
``at:A,X,Y``       A rests within 5 cm of (X, Y)            "put A there"
``poured:C,T``     C poured onto T                          "... then pour from C on it"
``swapped:A,B``    A and B exchanged places                 "swap A and B"
``held:A``         A held and lifted                        "pick up A"
``tcp_at:A``       the hand hovering above A (or A held)    "show me A"
``moved:A,U,R,F``  held A moved by up/right/forward (m)     "lift it up 10 cm"
``turned:A,D``     held A turned by D degrees               "turn it 90 degrees"
=================  ======================================  ===============================

Judged from what the user meant, a plan that ran perfectly on the wrong twin
fails. :func:`parse_expect` raises ``ValueError`` naming what is wrong.
"""

from __future__ import annotations

import math
from collections.abc import Iterable

from famhri_rt.dsl.primitives import Offset
from famhri_rt.effects import Effect

#: How near the looked-at table point a "put it there" must end (m): rule C1's 5 cm.
AT_GAZE_TOL_M = 0.05

_ARITY = {"on": (2, 0), "at": (1, 2), "poured": (2, 0), "swapped": (2, 0), "held": (1, 0), "tcp_at": (1, 0),
          "moved": (1, 3), "turned": (1, 1)}


def parse_expect(text: str, known_ids: Iterable[str] | None = None) -> Effect:
    """One ``KIND:ARGS`` expectation as an :class:`~famhri_rt.effects.Effect`."""
    kind, sep, rest = text.partition(":")
    kind = kind.strip()
    if not sep or kind not in _ARITY:
        raise ValueError(f"expectation {text!r}: expected KIND:ARGS with KIND one of {', '.join(_ARITY)}")
    args = [a.strip() for a in rest.split(",") if a.strip()]
    n_ids, n_nums = _ARITY[kind]
    if len(args) != n_ids + n_nums:
        raise ValueError(f"expectation {text!r}: {kind} takes {n_ids} object id(s)" +
                         (f" and {n_nums} number(s)" if n_nums else ""))
    ids = tuple(args[:n_ids])
    ids_known = set(known_ids) if known_ids is not None else None
    for i in ids:
        if ids_known is not None and i not in ids_known:
            raise ValueError(f"expectation {text!r}: unknown object {i!r}; the scene has {', '.join(sorted(ids_known))}")
    try:
        nums = [float(a) for a in args[n_ids:]]
    except ValueError:
        raise ValueError(f"expectation {text!r}: {', '.join(args[n_ids:])} must be numbers") from None
    if not all(math.isfinite(x) for x in nums):
        raise ValueError(f"expectation {text!r}: numbers must be finite")
    if kind == "at":  # a point shown by gaze: within the 5 cm of rule C1 (the gaze's 1.6 cm and the placing's)
        return Effect("at", ids, point=(nums[0], nums[1]), tol=AT_GAZE_TOL_M)
    if kind == "moved":
        return Effect("moved", ids, offset=Offset(up=nums[0], right=nums[1], forward=nums[2]).base_vector())
    if kind == "turned":
        return Effect("turned", ids, degrees=nums[0])
    return Effect(kind, ids)  # type: ignore[arg-type]
