"""Time-contiguous segments of OPTICS clusters: the fixation candidates.

The gaze points of one word window are in time order, sample index
n = 0..N-1. A spatial cluster may gather samples from several visits to the
same place (look at the cup, away, back). The paper keeps "only segments
containing at least three samples" after "removing points that are not
contiguous in time": a :class:`Segment` is a maximal run of consecutive sample
indices ``start..stop-1`` that all carry the same cluster label, and runs shorter
than ``min_len`` are dropped. A noise sample (or a sample of another cluster)
between two runs ends the first one.
"""

from __future__ import annotations

from dataclasses import dataclass

import numpy as np

from famhri_rt.fusion.optics import NOISE

__all__ = ["Segment", "contiguous_segments"]


@dataclass(frozen=True)
class Segment:
    """Samples ``start`` .. ``stop - 1`` (time indices) of cluster ``label``."""

    label: int
    start: int
    stop: int

    @property
    def length(self) -> int:
        """Number of samples in the segment."""
        return self.stop - self.start

    def indices(self) -> np.ndarray:
        """Sample indices of the segment, shape (length,)."""
        return np.arange(self.start, self.stop)


def contiguous_segments(labels: np.ndarray, min_len: int = 3) -> list[Segment]:
    """Maximal runs of equal, non-noise labels in time order, of at least ``min_len`` samples.

    ``labels`` is (N,), the cluster label of each sample in time order (``NOISE`` =
    -1), or (L, N): one row per clustering (e.g. per OPTICS density level), in which
    case the distinct runs of all rows are returned (a run found in several rows
    once, labelled as in its first row). Sorted by start, then stop.
    """
    lab = np.atleast_2d(np.asarray(labels, dtype=int))
    n_rows, n = lab.shape
    if n == 0:
        return []
    change = np.ones((n_rows, n + 1), dtype=bool)
    change[:, 1:n] = lab[:, 1:] != lab[:, :-1]
    rows, cols = np.divmod(np.flatnonzero(change.ravel()), n + 1)
    same_row = rows[:-1] == rows[1:]  # consecutive boundaries of one row delimit a run
    start, stop, row = cols[:-1][same_row], cols[1:][same_row], rows[:-1][same_row]
    run_label = lab[row, start]
    keep = (run_label != NOISE) & (stop - start >= min_len)
    seen: dict[tuple[int, int], Segment] = {}
    for s0, s1, lb in zip(start[keep].tolist(), stop[keep].tolist(), run_label[keep].tolist()):
        seen.setdefault((s0, s1), Segment(label=int(lb), start=s0, stop=s1))
    return sorted(seen.values(), key=lambda sg: (sg.start, sg.stop))
