"""The pairs within the influence distance of one tick, as preallocated arrays.

Row ``k < count`` holds one pair, closest first: FCL's signed distance ``d`` (m), the witness
points ``p_robot`` and ``p_other`` (base frame, m), the robot capsule index
and the other capsule's index (``-1`` for a scene obstacle or the table), the
other body's id and centre, and the unit normal from the other body to the
robot point,

    n = sign(d) (p_robot - p_other) / |p_robot - p_other|,

or, when the two points coincide (``|.| < 1e-9`` m, touching), the direction
between the two bodies' centres; ``(0, 0, 1)`` if even that vanishes
(:func:`unit_normals`). Each pair is staged as one tuple during the FCL loop
and the tuples are written to the arrays by one :meth:`WitnessArrays.flush`
(sorted by distance, then one write per field), so a tick costs a handful of
array writes whatever the number of pairs. The arrays are overwritten every
tick; they grow only when the scene has more obstacles than they hold.
"""

from __future__ import annotations

from dataclasses import dataclass, field
from operator import itemgetter

import numpy as np

_BY_DISTANCE = itemgetter(0)


@dataclass
class WitnessArrays:
    """Rows ``[0, count)`` are valid after :meth:`flush`; see the module doc for the fields."""

    distance: np.ndarray
    p_robot: np.ndarray
    p_other: np.ndarray
    normal: np.ndarray
    robot: np.ndarray
    other: np.ndarray
    other_id: list[str] = field(default_factory=list)
    other_centre: list[np.ndarray] = field(default_factory=list)
    count: int = 0
    #: staged pairs ``(d, p_robot, p_other, robot, other, other_id, centre_other)``
    _staged: list[tuple] = field(default_factory=list, repr=False)
    _min: float = float("inf")

    @classmethod
    def empty(cls, capacity: int) -> WitnessArrays:
        """Arrays for up to ``capacity`` pairs."""
        n = max(int(capacity), 1)
        return cls(np.full(n, np.inf), np.zeros((n, 3)), np.zeros((n, 3)), np.zeros((n, 3)),
                   np.zeros(n, dtype=int), np.full(n, -1, dtype=int))

    @property
    def capacity(self) -> int:
        """How many pairs fit."""
        return len(self.distance)

    def reserve(self, capacity: int) -> None:
        """Grow (never shrink) to hold ``capacity`` pairs; drops the current rows."""
        if capacity > self.capacity:
            fresh = WitnessArrays.empty(capacity)
            self.__dict__.update(fresh.__dict__)
        self.clear()

    def clear(self) -> None:
        """No pairs."""
        self.count = 0
        self._min = float("inf")
        self._staged.clear()

    def add(self, d: float, p_robot: np.ndarray, p_other: np.ndarray, robot: int, other: int, other_id: str,
            centre_other: np.ndarray) -> None:
        """Stage one pair (written by :meth:`flush`; the normal by :func:`unit_normals`)."""
        self._staged.append((d, p_robot, p_other, robot, other, other_id, centre_other))

    def flush(self) -> None:
        """Write the staged pairs into rows ``[0, count)``, closest first (ties in staging order)."""
        staged = self._staged
        m = self.count = len(staged)
        if m == 0:
            return
        if m == 1:  # the common case: row writes, no sequence to unpack
            d0, pr0, po0, r0, o0, id0, centre0 = staged[0]
            self._min = d0
            self.distance[0], self.p_robot[0], self.p_other[0], self.robot[0], self.other[0] = d0, pr0, po0, r0, o0
            self.other_id[:], self.other_centre[:] = (id0,), (centre0,)
            return
        staged.sort(key=_BY_DISTANCE)  # stable
        d, pr, po, r, o, ids, centres = zip(*staged)
        self._min = d[0]
        self.distance[:m], self.p_robot[:m], self.p_other[:m] = d, pr, po
        self.robot[:m], self.other[:m] = r, o
        self.other_id[:], self.other_centre[:] = ids, centres

    def minimum(self) -> float:
        """Smallest distance (m) after :meth:`flush`, ``inf`` when there is no pair."""
        return self._min


def unit_normals(w: WitnessArrays, centres: np.ndarray) -> None:
    """Fill ``w.normal`` for rows ``[0, count)``; ``centres`` (n, 3) are the robot capsules' midpoints."""
    m = w.count
    if m == 0:
        return
    v = w.normal[:m]
    np.subtract(w.p_robot[:m], w.p_other[:m], out=v)
    norm = np.copysign(np.sqrt(np.einsum("ij,ij->i", v, v)), w.distance[:m])  # sign(d) |p_r - p_o|
    if np.abs(norm).min() < 1e-9:
        for k in (np.abs(norm) < 1e-9).nonzero()[0].tolist():
            f = centres[w.robot[k]] - w.other_centre[k]
            nf = float(np.sqrt(f @ f))
            v[k], norm[k] = (f, nf) if nf > 1e-12 else (np.array([0.0, 0.0, 1.0]), 1.0)
    v /= norm[:, None]
