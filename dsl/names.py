"""Action names as LLMs write them, mapped to the canonical primitives.

Names match in any case and spacing: ``OpenGripper``, ``open gripper`` and
``open_gripper`` are one action. The paper's ``MoveXYZ`` and ``MoveX/Y/Z`` use
its own axes (x up, y right, z forward, metres); they become ``move`` here, the
only place where that convention is converted.
"""

from __future__ import annotations

import difflib
import functools
import re

_KEY = re.compile(r"[^a-z0-9]+")

#: Folded name -> canonical action.
ALIASES: dict[str, str] = {
    "opengripper": "open_gripper",
    "closegripper": "close_gripper",
    "pick": "pick",
    "put": "put",
    "pour": "pour",
    "swap": "swap",
    "moveto": "move_to",
    "move": "move",
    "movexyz": "move",
    "movex": "move",
    "movey": "move",
    "movez": "move",
    "rotate": "rotate",
}

#: The paper's axis names -> canonical offset components (x up, y right, z forward).
PAPER_AXES: dict[str, str] = {"x": "up", "y": "right", "z": "forward"}


#: Names longer than this are no action name: not memoised, no "did you mean" (difflib is quadratic in length).
LONGEST_NAME = 64


@functools.lru_cache(maxsize=4096)
def _fold_short(name: str) -> str:
    return _KEY.sub("", name.lower())


def fold(name: str) -> str:
    """Lower case with everything but letters and digits removed (memoised for short names: the same few keys recur)."""
    return _fold_short(name) if len(name) <= LONGEST_NAME else _KEY.sub("", name.lower())


def canonical_action(name: str) -> str | None:
    """The canonical action for ``name`` in any case or spacing, else ``None``."""
    return ALIASES.get(fold(name))


def paper_axis(name: str) -> str | None:
    """For ``MoveX``/``MoveY``/``MoveZ`` the offset component it drives, else ``None``."""
    f = fold(name)
    if f in ("movex", "movey", "movez"):
        return PAPER_AXES[f[-1]]
    return None


def suggest(name: str) -> str | None:
    """The closest known action name, for a "did you mean" hint."""
    if len(name) > LONGEST_NAME:
        return None
    canon = sorted(set(ALIASES.values()))
    match = difflib.get_close_matches(fold(name), [fold(c) for c in canon] + list(ALIASES), n=1, cutoff=0.6)
    return ALIASES.get(match[0]) if match else None
