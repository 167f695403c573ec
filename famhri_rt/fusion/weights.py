"""Per-sample weights over a word window and the weighted-distance choice.

For gaze points g_0..g_{N-1} (time order, px) and candidate centres c_i (px),
a weighting w_n chooses

    i* = argmin_i  sum_n w_n ||g_n - c_i||

(the weights are normalised to sum 1, which leaves the argmin unchanged and
makes the cost a weighted mean distance in px). The paper's weighting is

    w_n = exp(alpha (n - N)),  alpha = 0 if N = 2 else min(0.60, 0.1 N),

a recency weighting whose decay grows with the window length and is capped.
N = 1 gives the single sample.

Short windows (N = 2, 3) use ``short_alpha`` = 0.6 instead (the paper's cap;
:func:`recency_alpha`). A short window is a word of 0.2-0.4 s seen at 10 Hz:
its samples are 100 ms apart, so each is a different moment of the gaze's
path, and a window that is a sweep (G4) has its first sample far from where
the gaze is heading. With the paper's 0 (N = 2) and 0.3 (N = 3) that far
sample weighs 0.50 and 0.24 of the cost, as much as or more than the arrival,
and a sweep that starts on a look-alike (the other cup, a neighbouring pawn)
goes to it: the samples along a path give every candidate on that path nearly
the same distance sum, and only the recency factor breaks the tie (at N = 2 the
paper's alpha = 0 is uniform weight, which the paper's own table shows failing
G4: 0.21). At 0.6 the last sample weighs 0.65 (N = 2) and 0.54 (N = 3); a
window that fixated the target first (G3) still wins unless its last sample
has gone most of the way to another candidate (at N = 2, 77 % of it; 50 % is
last gaze). The ablation baselines are uniform (w_n = 1),
linear (0.1 for the first sample rising to 0.49 for the last, then normalised)
and last gaze (all weight on g_{N-1}).

The fused gaze point of a weighting is the point of the image that minimises
the same cost, the weighted geometric median p* = argmin_p sum_n w_n ||g_n - p||
(Weiszfeld iterations); it is what conflict rule C1 compares with the chosen
object's mask.
"""

from __future__ import annotations

import numpy as np

__all__ = [
    "paper_alpha",
    "recency_alpha",
    "exponential_weights",
    "uniform_weights",
    "linear_weights",
    "last_weights",
    "weighted_costs",
    "weighted_median",
]


def paper_alpha(n: int, cap: float = 0.60, slope: float = 0.1) -> float:
    """The paper's recency factor: 0 if N = 2, else min(cap, slope * N) (per sample)."""
    return 0.0 if n == 2 else min(cap, slope * n)


def recency_alpha(n: int, cap: float = 0.60, slope: float = 0.1, short: float | None = None) -> float:
    """alpha for a window of n samples: ``short`` for n = 2, 3 when given, else the paper's."""
    if short is not None and 2 <= n <= 3:
        return short
    return paper_alpha(n, cap, slope)


def exponential_weights(n: int, cap: float = 0.60, slope: float = 0.1, short: float | None = None) -> np.ndarray:
    """w_n = exp(alpha (n - N)), n = 0..N-1, normalised to sum 1; shape (N,)."""
    alpha = recency_alpha(n, cap, slope, short)
    w = np.exp(alpha * (np.arange(n) - n))
    return w / w.sum() if n else w


def uniform_weights(n: int) -> np.ndarray:
    """w_n = 1 / N; shape (N,)."""
    return np.full(n, 1.0 / n) if n else np.zeros(0)


def linear_weights(n: int, first: float = 0.1, last: float = 0.49) -> np.ndarray:
    """Linear from ``first`` (g_0) to ``last`` (g_{N-1}), normalised; N = 1 gives [1]."""
    if n == 0:
        return np.zeros(0)
    w = np.array([last]) if n == 1 else np.linspace(first, last, n)
    return w / w.sum()


def last_weights(n: int) -> np.ndarray:
    """All weight on the last sample; shape (N,)."""
    w = np.zeros(n)
    if n:
        w[-1] = 1.0
    return w


def weighted_costs(gaze: np.ndarray, centres: np.ndarray, weights: np.ndarray) -> np.ndarray:
    """cost_i = sum_n w_n ||g_n - c_i|| (px) for (N, 2) gaze, (M, 2) centres; shape (M,)."""
    g = np.asarray(gaze, dtype=float)
    c = np.asarray(centres, dtype=float)
    d = np.linalg.norm(g[None, :, :] - c[:, None, :], axis=2)  # (M, N)
    return d @ np.asarray(weights, dtype=float)


def weighted_median(points: np.ndarray, weights: np.ndarray, iters: int = 50, tol: float = 1e-6) -> np.ndarray:
    """Weighted geometric median argmin_p sum_n w_n ||g_n - p|| of (N, 2) points (px).

    Weiszfeld's iteration from the weighted mean; a sample hit exactly keeps the
    iteration finite (its distance is floored at ``tol``). Zero-weight samples are
    ignored. Deterministic.
    """
    p = np.asarray(points, dtype=float)
    w = np.asarray(weights, dtype=float)
    keep = w > 0
    p, w = p[keep], w[keep]
    if p.shape[0] == 1:
        return p[0].copy()
    x = (w[:, None] * p).sum(axis=0) / w.sum()
    for _ in range(iters):
        d = np.maximum(np.linalg.norm(p - x, axis=1), tol)
        a = w / d
        x_new = (a[:, None] * p).sum(axis=0) / a.sum()
        if np.linalg.norm(x_new - x) <= tol:
            return x_new
        x = x_new
    return x
