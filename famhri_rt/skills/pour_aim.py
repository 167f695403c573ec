"""Where a tilted cup's stream lands, relative to the TCP, so the pour can be aimed.

A cup held ``g`` (m) below its rim with its axis along the TCP's -z has, for a
TCP rotation ``R``, the axis ``u = -R e_z`` (pointing out of the mouth) and
the rim centre at ``g u`` from the TCP. The liquid leaves over the lowest
point of the rim, ``g u + rho w`` with ``rho`` the cup's radius and ``w`` the
unit vector perpendicular to ``u`` that points most downward,

    w = normalise(-e_z + (e_z . u) u),

and then flies on, down the tilted wall's direction, before it falls: the
stream lands about ``throw`` (m) further along the horizontal part of ``u``.
The landing point's horizontal offset from the TCP is therefore

    d = (g u + rho w)_xy + throw * u_xy / |u_xy|,

and the TCP is placed at ``target_xy - d``.
"""

from __future__ import annotations

import numpy as np


def landing_offset(R: np.ndarray, below_rim: float, radius: float, throw: float) -> np.ndarray:
    """Horizontal offset (2,) in m from the TCP to where the stream of a cup tilted to ``R`` lands."""
    u = -np.asarray(R, dtype=float)[:, 2]
    ez = np.array([0.0, 0.0, 1.0])
    w = -ez + float(ez @ u) * u
    n = float(np.linalg.norm(w))
    lip = below_rim * u + (radius * w / n if n > 1e-9 else 0.0)
    h = u[:2]
    hn = float(np.linalg.norm(h))
    return lip[:2] + (throw * h / hn if hn > 1e-9 else 0.0)
