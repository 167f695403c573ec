"""The robot camera's frame, prepared once for every alignment against it.

The robot camera is fixed: its frame changes when a new one arrives, not
when a command ends. Everything :func:`~famhri_rt.alignment.align` and
:func:`~famhri_rt.alignment.map_table_point` need from that frame alone is
computed here, once per frame, off the path from the last word to the first
motion:

* the gray image and its size ``(W, H)`` (px), the range the table plane's
  mapped points are checked against;
* per match pass ``k`` (:class:`~famhri_rt.alignment.params.MatchPass`) and
  simulated view ``j`` of its ``robot_views``
  (:class:`~famhri_rt.alignment.affine_view.AffineView`), the features of the
  whole image seen through that view at the pass's ``robot_scale`` and
  ``dense`` setting (keypoints in full-image px), with their positions sorted
  by column ``u`` so that the keypoints of a window are found by two binary
  searches instead of a test of every keypoint (passes that share a scale,
  ``dense`` setting and view share the set, and its window subsets);
* the window subsets already asked for (one per pass and set of windows),
  kept for the next target of the same category in the same frame;
* with the robot-view detections of each category (``candidates``), those
  subsets and their search structures (the backend's kd-trees) made ahead,
  so that an alignment against the frame starts matching at once.

A set's features are computed on first use unless the view is built with
``eager=True`` (what a running system does when the frame arrives: every
view of every pass is then ready). A view belongs to one backend and one
:class:`~famhri_rt.alignment.params.AlignmentParams`; aligning with others
raises :class:`~famhri_rt.alignment.errors.InputError`.
"""

from __future__ import annotations

from collections.abc import Iterable, Sequence
from dataclasses import dataclass, field

import numpy as np

from famhri_rt.alignment.affine_view import AffineView, view_features
from famhri_rt.alignment.backend import MatcherBackend, SiftBackend
from famhri_rt.alignment.errors import InputError
from famhri_rt.alignment.features import Features, to_gray
from famhri_rt.alignment.geometry import Rect, merge_windows, window_around
from famhri_rt.alignment.inputs import Candidate
from famhri_rt.alignment.params import AlignmentParams, MatchPass

__all__ = ["PreparedRobotView", "default_backend", "prepare_robot_view", "robot_windows"]

_DEFAULT_BACKEND: SiftBackend | None = None


def default_backend(backend: MatcherBackend | None = None) -> MatcherBackend:
    """``backend``, or the shared default :class:`SiftBackend` (built once per process)."""
    global _DEFAULT_BACKEND
    if backend is not None:
        return backend
    if _DEFAULT_BACKEND is None:
        _DEFAULT_BACKEND = SiftBackend()
    return _DEFAULT_BACKEND


def robot_windows(shape: tuple[int, ...], candidates: Sequence[Candidate], mp: MatchPass) -> list[Rect]:
    """Disjoint windows covering the context squares of pass ``mp`` around every candidate box (px)."""
    return merge_windows(window_around(c.box, mp.robot_grow, mp.robot_min_half, shape) for c in candidates)


@dataclass
class _ViewFeatures:
    """One (pass, view)'s whole-image features, sorted by ``u`` (px), and the window subsets asked for so far."""

    feats: Features
    u_sorted: np.ndarray
    windows: dict[tuple[Rect, ...], Features] = field(default_factory=dict)


@dataclass
class PreparedRobotView:
    """A robot frame prepared for alignment (see the module docstring); build it with :func:`prepare_robot_view`.

    Attributes:
        gray: the frame as 8-bit gray ``(H, W)``.
        params: the parameters whose passes the features follow.
        backend: the matcher the features were computed with.
    """

    gray: np.ndarray
    params: AlignmentParams
    backend: MatcherBackend
    _sets: dict[tuple[float, bool, AffineView], _ViewFeatures] = field(default_factory=dict, repr=False)

    @property
    def size(self) -> tuple[int, int]:
        """``(W, H)`` of the frame (px)."""
        return int(self.gray.shape[1]), int(self.gray.shape[0])

    @property
    def shape(self) -> tuple[int, int]:
        """``(H, W)`` of the frame (px)."""
        return int(self.gray.shape[0]), int(self.gray.shape[1])

    def check(self, params: AlignmentParams, backend: MatcherBackend | None) -> None:
        """Raise :class:`InputError` unless this view was prepared with ``params`` and ``backend``."""
        if params != self.params:
            raise InputError("the robot view was prepared with other AlignmentParams than this call's")
        if backend is not None and backend is not self.backend:
            raise InputError(f"the robot view was prepared with the {self.backend.name!r} backend, "
                             f"not this call's {backend.name!r}")

    def pass_features(self, k: int, j: int = 0) -> Features:
        """Whole-image features of pass ``k`` seen through its view ``j`` (computed on first use)."""
        return self._set(k, j).feats

    def features_in(self, k: int, rects: Sequence[Rect], j: int = 0) -> Features:
        """The keypoints of pass ``k``, view ``j``, inside the windows ``rects`` (a point at ``[x0, x1] x [y0, y1]``)."""
        vf = self._set(k, j)
        key = tuple(rects)
        hit = vf.windows.get(key)
        if hit is not None:
            return hit
        pts = vf.feats.points
        parts = []
        for r in rects:
            lo = int(np.searchsorted(vf.u_sorted, r.x0, side="left"))
            hi = int(np.searchsorted(vf.u_sorted, r.x1, side="right"))
            v = pts[lo:hi, 1]
            parts.append(np.arange(lo, hi)[(v >= r.y0) & (v <= r.y1)])
        keep = np.unique(np.concatenate(parts)) if parts else np.zeros(0, np.int64)
        out = vf.feats.subset(keep)
        vf.windows[key] = out
        return out

    def warm(self, candidates: Sequence[Candidate]) -> None:
        """Make ahead, for one category's robot-view detections ``candidates``, every (pass, view)'s window
        subset and its search structure (the backend's ``prepare``, when it has one: :class:`SiftBackend`'s
        kd-trees)."""
        if len(candidates) < 2 or not self.gray.size:
            return  # one candidate or none: align decides without matching
        prepare = getattr(self.backend, "prepare", None)
        for k, mp in enumerate(self.params.passes):
            rects = robot_windows(self.gray.shape, candidates, mp)
            for j in range(len(mp.robot_views)):
                feats = self.features_in(k, rects, j)
                if prepare is not None and len(feats):
                    prepare(feats)

    def _set(self, k: int, j: int) -> _ViewFeatures:
        if not 0 <= k < len(self.params.passes):
            raise InputError(f"pass {k} does not exist (the params have {len(self.params.passes)})")
        mp = self.params.passes[k]
        if not 0 <= j < len(mp.robot_views):
            raise InputError(f"view {j} of pass {k} does not exist (the pass has {len(mp.robot_views)})")
        key = (mp.robot_scale, mp.dense, mp.robot_views[j])
        vf = self._sets.get(key)
        if vf is None:
            feats = view_features(self.backend, self.gray, mp.robot_views[j], mp.robot_scale, mp.dense)
            order = np.argsort(feats.points[:, 0], kind="stable")
            feats = feats.subset(order)
            vf = _ViewFeatures(feats, np.ascontiguousarray(feats.points[:, 0]))
            self._sets[key] = vf
        return vf


def prepare_robot_view(robot_image: np.ndarray, params: AlignmentParams | None = None,
                       backend: MatcherBackend | None = None, eager: bool = True,
                       candidates: Iterable[Sequence[Candidate]] = ()) -> PreparedRobotView:
    """Prepare the robot frame ``robot_image`` (RGB or gray) for :func:`~famhri_rt.alignment.align`.

    Call it when the frame arrives; ``eager`` computes the features of every
    view of every pass now (else on first use). ``candidates``: the frame's detections, one
    sequence per category, whose windows are made ready too
    (:meth:`PreparedRobotView.warm`). Raises :class:`InputError` on an image
    that is not ``(H, W)`` or ``(H, W, 3|4)``.
    """
    params = params or AlignmentParams()
    img = np.asarray(robot_image)
    gray = to_gray(img) if img.size else np.zeros((0, 0), np.uint8)
    view = PreparedRobotView(gray, params, default_backend(backend))
    if eager and gray.size:
        for k, mp in enumerate(params.passes):
            for j in range(len(mp.robot_views)):
                view.pass_features(k, j)
    for group in candidates:
        view.warm(group)
    return view
