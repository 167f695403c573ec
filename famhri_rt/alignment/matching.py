"""Descriptor matching: k-nearest neighbours, Lowe's ratio test, mutual check.

For each human-view descriptor ``a`` with nearest robot-view neighbours
``b1, b2`` (distances ``d1 <= d2``), the pair ``(a, b1)`` is kept when
``d1 < ratio * d2`` (Lowe 2004; 0.8 rejects most false matches while keeping
most true ones). Twins carry the same texture, so a point on one twin has its
first two neighbours on the two twins at almost the same distance: the ratio
test rejects it. That is what the paper's box count suffers from, and why the
table plane is the better witness for twins. The mutual check also asks
``a`` to be ``b1``'s nearest human-view descriptor.
"""

from __future__ import annotations

from dataclasses import dataclass

import cv2
import numpy as np

from famhri_rt.alignment.features import Features

__all__ = ["KnnIndex", "Matches", "descriptor_norm", "match_features", "ratio_test"]


@dataclass(frozen=True)
class Matches:
    """Matched positions: ``human`` and ``robot`` ``(N, 2)`` px, ``ratio`` ``(N,)`` (d1/d2, lower is better)."""

    human: np.ndarray
    robot: np.ndarray
    ratio: np.ndarray

    def __len__(self) -> int:
        return int(self.human.shape[0])

    @staticmethod
    def empty() -> Matches:
        """No match."""
        return Matches(np.zeros((0, 2)), np.zeros((0, 2)), np.zeros(0))

    def subset(self, keep: np.ndarray) -> Matches:
        """The matches selected by a boolean or index array."""
        return Matches(self.human[keep], self.robot[keep], self.ratio[keep])

    @staticmethod
    def concat(parts: list[Matches]) -> Matches:
        """All matches of several sets, in order."""
        parts = [p for p in parts if len(p)]
        if not parts:
            return Matches.empty()
        return Matches(np.vstack([p.human for p in parts]), np.vstack([p.robot for p in parts]),
                       np.concatenate([p.ratio for p in parts]))


def ratio_test(d1: np.ndarray, d2: np.ndarray, ratio: float) -> np.ndarray:
    """Boolean mask of ``d1 < ratio * d2`` (a lone neighbour, ``d2 = inf``, passes)."""
    d1 = np.asarray(d1, dtype=float)
    d2 = np.asarray(d2, dtype=float)
    return d1 < ratio * d2


#: Above this many train descriptors, float descriptors are matched with FLANN
#: randomised kd-trees (approximate, about 10x faster than brute force here).
FLANN_MIN_TRAIN: int = 600
#: Seed of OpenCV's thread RNG before each kd-tree build, so that the same
#: images always give the same matches (the trees are randomised).
FLANN_SEED: int = 12345
_FLANN_INDEX = {"algorithm": 1, "trees": 4}
_FLANN_SEARCH = {"checks": 32}


class KnnIndex:
    """Nearest-neighbour search over one set of train descriptors, built on first use and then kept.

    FLANN kd-trees (OpenCV's thread RNG reset to ``FLANN_SEED`` before the build,
    so a rebuilt index is the same index) for at least ``FLANN_MIN_TRAIN`` float
    descriptors, exact brute force otherwise. Matching several query sets against
    one robot set (the tilts of a pass, the targets of one category in one frame)
    builds the trees once: the answers are those of a fresh build each time.
    """

    def __init__(self, train: np.ndarray, norm: int) -> None:
        self.train = train
        self.norm = norm
        self._matcher: cv2.DescriptorMatcher | None = None

    def build(self) -> None:
        """Build the search structure now (it is otherwise built by the first :meth:`knn`)."""
        self._built()

    def _built(self) -> cv2.DescriptorMatcher:
        if self._matcher is None:
            if self.norm == cv2.NORM_L2 and len(self.train) >= FLANN_MIN_TRAIN:
                cv2.setRNGSeed(FLANN_SEED)
                m: cv2.DescriptorMatcher = cv2.FlannBasedMatcher(_FLANN_INDEX, _FLANN_SEARCH)
                m.add([np.ascontiguousarray(self.train, np.float32)])
            else:
                m = cv2.BFMatcher(self.norm)
                m.add([np.ascontiguousarray(self.train)])
            m.train()
            self._matcher = m
        return self._matcher

    def knn(self, query: np.ndarray, k: int) -> tuple[np.ndarray, np.ndarray]:
        """Indices and distances ``(Nq, k)`` of the ``k`` nearest train rows (-1 / inf where missing)."""
        idx = np.full((len(query), k), -1, dtype=np.int64)
        dist = np.full((len(query), k), np.inf)
        if len(query) == 0 or len(self.train) == 0:
            return idx, dist
        q = np.ascontiguousarray(query, np.float32) if self.norm == cv2.NORM_L2 else np.ascontiguousarray(query)
        for i, row in enumerate(self._built().knnMatch(q, k=min(k, len(self.train)))):
            for j, m in enumerate(row):
                idx[i, j], dist[i, j] = m.trainIdx, m.distance
        return idx, dist


def _knn(query: np.ndarray, train: np.ndarray, norm: int, k: int) -> tuple[np.ndarray, np.ndarray]:
    """Indices and distances ``(Nq, k)`` of the ``k`` nearest train rows, through a one-use :class:`KnnIndex`."""
    return KnnIndex(train, norm).knn(query, k)


def _nearest_rows(rows: np.ndarray, pool: np.ndarray, norm: int) -> np.ndarray:
    """Index of the nearest ``pool`` row for each of ``rows`` (exact)."""
    if norm == cv2.NORM_L2:
        a = rows.astype(np.float32)
        b = pool.astype(np.float32)
        d2 = (b * b).sum(axis=1)[None, :] - 2.0 * (a @ b.T)
        return np.argmin(d2, axis=1)
    idx, _ = _knn(rows, pool, norm, 1)
    return idx[:, 0]


def descriptor_norm(features: Features) -> int:
    """OpenCV's norm for the descriptors of ``features``."""
    return cv2.NORM_L2 if features.norm == "l2" else cv2.NORM_HAMMING


def match_features(human: Features, robot: Features, ratio: float = 0.8, mutual: bool = True,
                   index: KnnIndex | None = None) -> Matches:
    """Human-to-robot matches that pass the ratio test (and, with ``mutual``, the mutual check).

    ``index`` is a :class:`KnnIndex` over ``robot.descriptors`` kept from an
    earlier call (built here otherwise). The mutual check runs on the
    survivors of the ratio test only: for each kept pair ``(a, b1)`` it
    searches ``b1``'s nearest neighbour among all human-view descriptors, exactly.
    """
    if len(human) == 0 or len(robot) == 0:
        return Matches.empty()
    norm = descriptor_norm(human)
    if index is None or index.train is not robot.descriptors:
        index = KnnIndex(robot.descriptors, norm)
    idx, dist = index.knn(human.descriptors, 2)
    keep = (idx[:, 0] >= 0) & ratio_test(dist[:, 0], dist[:, 1], ratio)
    q = np.flatnonzero(keep)
    t = idx[q, 0]
    if mutual and len(q):
        back = _nearest_rows(robot.descriptors[t], human.descriptors, norm)
        q, t = q[back == q], t[back == q]
    with np.errstate(divide="ignore", invalid="ignore"):
        r = np.where(np.isfinite(dist[q, 1]), dist[q, 0] / np.maximum(dist[q, 1], 1e-12), 0.0)
    return Matches(human.points[q].astype(float), robot.points[t].astype(float), r)
