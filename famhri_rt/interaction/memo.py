"""Results of the per-target stages computed ahead, keyed by exactly what they were computed from.

The streaming input (:mod:`.stream`) runs a target's fusion and alignment
while the user is still speaking; the pipeline (:class:`.pipeline.Interaction`)
then takes them from a :class:`Memo` instead of computing them again. A key
holds every input the stage reads besides the recording prefix that was
already final when it ran:

- fusion of an object: ``("object", first, last, category, rejected)``
  (words ``[first, last]``, the refused human-view labels);
- fusion of a place: ``("place", first, last)``;
- alignment of an object: ``("align", frame time (us), human label, category)``;
- alignment of a place: ``("table", frame time (us), u, v)`` (px, rounded to
  1e-6).

A value is returned at most once per key; a miss means the pipeline computes
the stage itself, so a memo can only save time, never change a result.
"""

from __future__ import annotations

from collections.abc import Hashable
from typing import Any

__all__ = ["Memo"]


class Memo:
    """Stage results computed ahead (see the module docstring)."""

    def __init__(self) -> None:
        self._items: dict[Hashable, Any] = {}
        self.hits = 0
        self.misses = 0

    def put(self, key: Hashable, value: Any) -> None:
        """Keep ``value`` for ``key`` (a later put replaces it)."""
        self._items[key] = value

    def __contains__(self, key: Hashable) -> bool:
        return key in self._items

    def take(self, key: Hashable) -> Any | None:
        """The value kept for ``key`` (then forgotten), or ``None``."""
        value = self._items.pop(key, None)
        if value is None:
            self.misses += 1
        else:
            self.hits += 1
        return value
