"""Builders shared by the fusion tests: square candidates, gaze around a point, gaze along a line."""

from __future__ import annotations

import numpy as np

from famhri_rt.fusion import Candidate


def square(cid: str, cx: float, cy: float, half: float = 20.0, mask: bool = False) -> Candidate:
    """A candidate whose box (and optional square mask) is centred at (cx, cy) px."""
    box = (cx - half, cy - half, cx + half, cy + half)
    poly = np.array([[box[0], box[1]], [box[2], box[1]], [box[2], box[3]], [box[0], box[3]]]) if mask else None
    return Candidate(id=cid, box=box, mask=poly)


def around(rng: np.random.Generator, centre: tuple[float, float], n: int, sigma: float = 4.0) -> np.ndarray:
    """n gaze points around ``centre`` with Gaussian jitter ``sigma`` px per axis."""
    return np.asarray(centre, dtype=float) + rng.normal(0.0, sigma, (n, 2))


def line(a: tuple[float, float], b: tuple[float, float], n: int) -> np.ndarray:
    """n points evenly spaced from a to b (inclusive), px."""
    t = np.linspace(0.0, 1.0, n)[:, None]
    return (1 - t) * np.asarray(a, dtype=float) + t * np.asarray(b, dtype=float)
