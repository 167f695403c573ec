"""Combining the two witnesses: the table plane and the box votes.

For candidates ``i = 1..n`` with plane distances ``d_i`` (units of each
candidate's half width, see :mod:`.plane`) and box votes ``v_i``:

    log L_plane(i) = log(eps + exp(-d_i^2 / (2 sigma^2)))    (0 when the plane is not trusted)
    log L_votes(i) = v_i log(rho)
    P(i) = exp(log L_plane(i) + log L_votes(i)) / sum_j (same)

The plane term is a Gaussian on the footprint error with an outlier floor
``eps``: when the mapped footprint is near no candidate (a wrong fit that still
passed the checks) every candidate gets about ``eps`` and the plane stops
counting. The vote term is the likelihood of independent votes that each
land on the right object with odds ``rho`` against a twin; votes cluster on a
few texture spots and twins attract false votes, so ``rho`` is small (1.6): ten
votes to none weigh as much as a plane distance of about 2.4 sigma. The
plane, where it is trusted, therefore decides between twins, and the votes
decide when the plane is missing, or agrees with them.

The choice is ``argmax P``, the confidence ``max P``. ``decided_by`` compares
the log-likelihood margins of the winner over the runner-up: both positive is
``plane+votes``, otherwise the larger one names the evidence. The result is
weak when the confidence is below ``min_confidence`` (a near tie, e.g. twins
with split votes and no plane), or when neither witness is usable on its own
(plane not trusted and fewer than ``min_votes`` votes).
"""

from __future__ import annotations

from dataclasses import dataclass

import numpy as np

from famhri_rt.alignment.box_votes import BoxVotes
from famhri_rt.alignment.params import AlignmentParams
from famhri_rt.alignment.plane import PlaneEvidence
from famhri_rt.alignment.result import Evidence

__all__ = ["Combined", "combine"]


@dataclass(frozen=True)
class Combined:
    """Posterior over the candidates, the winner's index, the deciding evidence, and why it is weak ("" if not)."""

    posterior: tuple[float, ...]
    index: int
    decided_by: Evidence
    weak_reason: str


def plane_log_likelihood(distances: np.ndarray, sigma: float, eps: float) -> np.ndarray:
    """``log(eps + exp(-d^2 / (2 sigma^2)))`` per candidate."""
    d = np.asarray(distances, dtype=float)
    return np.log(eps + np.exp(-0.5 * (d / sigma) ** 2))


def combine(ids: tuple[str, ...], plane: PlaneEvidence | None, plane_ok: bool, plane_reason: str, votes: BoxVotes,
            params: AlignmentParams) -> Combined:
    """The combined decision (see the module docstring); needs at least two candidates."""
    n = len(ids)
    lp = np.zeros(n)
    if plane_ok and plane is not None:
        lp = plane_log_likelihood(np.asarray(plane.distances), params.plane_sigma, params.plane_eps)
    lv = np.asarray(votes.votes, dtype=float) * np.log(params.vote_odds)
    total = lp + lv
    post = np.exp(total - total.max())
    post /= post.sum()
    order = np.argsort(-total, kind="stable")
    win, second = int(order[0]), int(order[1])
    dp, dv = lp[win] - lp[second], lv[win] - lv[second]
    decided: Evidence
    if dp <= 0.0 and dv <= 0.0:
        decided = "none"
    elif dp > 0.0 and dv > 0.0:
        decided = "plane+votes"
    else:
        decided = "plane" if dp >= dv else "votes"
    reasons = []
    if not plane_ok and votes.total < params.min_votes:
        reasons.append(f"no usable evidence: plane not trusted ({plane_reason or 'no fit'}), "
                       f"{votes.total} box votes (< {params.min_votes})")
    conf = float(post[win])
    if conf < params.min_confidence:
        reasons.append(f"near tie between {ids[win]} ({conf:.2f}) and {ids[second]} ({post[second]:.2f})")
    return Combined(tuple(float(p) for p in post), win, decided, "; ".join(reasons))
