"""OPTICS ordering of 2D gaze points and its clusterings at every density level.

OPTICS (Ankerst, Breunig, Kriegel, Sander 1999) with ``MinPts`` and an
infinite ``eps`` (the paper's setting) on points p_0..p_{N-1} (px):

* core distance  core(p) = distance from p to its (MinPts - 1)-th nearest other
  point (p itself counts as the first of its MinPts neighbours, the
  scikit-learn convention); with eps = inf every point is a core point;
* reachability   reach(o | p) = max(core(p), ||p - o||);
* ordering: start at the lowest-index point; repeatedly emit the unprocessed
  point of smallest reachability from the points emitted so far (ties: lowest
  index). ``reachability[order[0]]`` is inf.

One OPTICS run holds the DBSCAN(eps', MinPts) clustering for *every* eps'
(Ankerst et al. section 4.1, "ExtractDBSCAN-Clustering"): walking the
ordering, a point whose reachability exceeds eps' starts a new cluster if its
core distance is at most eps', else it is noise; any other point joins the
current cluster. The clusterings only change where eps' crosses a reachability
or core distance, so :func:`cluster_levels` returns the labels at each of those
levels at once (one row per level): the density hierarchy, from the tightest
groups to everything in one cluster. With fewer than MinPts points OPTICS
cannot run.
"""

from __future__ import annotations

from dataclasses import dataclass

import numpy as np

from famhri_rt.fusion.geometry2d import pairwise_distances

__all__ = ["OpticsResult", "optics", "extract_clusters", "cluster_levels", "NOISE"]

#: Label of points that belong to no cluster.
NOISE: int = -1

# Distances equal up to rounding (an evenly spaced sweep) must compare equal to a level.
_REL_TOL = 1e-9


@dataclass(frozen=True)
class OpticsResult:
    """OPTICS output: visiting ``order`` (N,), ``reachability`` (N,) and ``core_distance`` (N,), px.

    ``reachability`` and ``core_distance`` are indexed by sample, not by position in
    the ordering. ``distances`` is the (N, N) distance matrix the run used.
    """

    order: np.ndarray
    reachability: np.ndarray
    core_distance: np.ndarray
    distances: np.ndarray


def optics(points: np.ndarray, min_pts: int = 3) -> OpticsResult:
    """OPTICS ordering of (N, 2) points with ``min_pts`` and eps = inf.

    Raises ``ValueError`` when N < ``min_pts`` (OPTICS needs MinPts points to have
    a core distance). Cost O(N^2) time and memory; N is at most a few dozen here.
    """
    p = np.asarray(points, dtype=float)
    n = p.shape[0]
    if n < min_pts:
        raise ValueError(f"OPTICS needs at least MinPts={min_pts} points, got {n}")
    dist = pairwise_distances(p)
    core = np.sort(dist, axis=1)[:, min_pts - 1]
    reach = np.full(n, np.inf)
    processed = np.zeros(n, dtype=bool)
    order = np.empty(n, dtype=int)
    for k in range(n):
        masked = np.where(processed, np.inf, reach)
        q = int(np.argmin(masked)) if np.isfinite(masked).any() else int(np.flatnonzero(~processed)[0])
        processed[q] = True
        order[k] = q
        new_reach = np.maximum(core[q], dist[q])
        better = (~processed) & (new_reach < reach)
        reach[better] = new_reach[better]
    return OpticsResult(order=order, reachability=reach, core_distance=core, distances=dist)


def cluster_levels(result: OpticsResult, levels: np.ndarray) -> np.ndarray:
    """Cluster labels of every sample at each level eps' (px): shape (L, N), ``NOISE`` = -1.

    Row l is ExtractDBSCAN-Clustering at ``levels[l]``; a cluster is labelled by the
    position in the ordering of the point that starts it. Indexed by sample (time order).
    Values within a relative 1e-9 of a level count as equal to it (rounding).
    """
    eps = np.asarray(levels, dtype=float).reshape(-1, 1) * (1.0 + _REL_TOL)
    reach_o = result.reachability[result.order][None, :]
    core_o = result.core_distance[result.order][None, :]
    n = result.order.shape[0]
    boundary = reach_o > eps  # (L, N); the first point (reach inf) is always a boundary
    pos = np.broadcast_to(np.arange(n), boundary.shape)
    last_boundary = np.maximum.accumulate(np.where(boundary, pos, 0), axis=1)
    starts = boundary & (core_o <= eps)
    labels_o = np.where(np.take_along_axis(starts, last_boundary, axis=1), last_boundary, NOISE)
    labels = np.empty_like(labels_o)
    labels[:, result.order] = labels_o
    return labels


def extract_clusters(result: OpticsResult, eps_cut: float) -> np.ndarray:
    """Cluster label per sample (``NOISE`` = -1) from cutting the reachability plot at ``eps_cut`` px."""
    return cluster_levels(result, np.array([eps_cut]))[0]
