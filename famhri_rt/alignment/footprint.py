"""Where an object stands on the table, as seen in one image: its footprint.

An upright object touches the table in a disc (a cup, a pawn base, a plate
rim) or a point (a fruit). A camera without roll sees the disc as an ellipse
whose horizontal semi-axis ``a`` is half the object's image width (a
cylinder's widest part is its diameter) and whose vertical semi-axis is
foreshortened, ``b = a sin(e)`` at elevation ``e``. The front of the disc is the
bottom of the box, so the footprint centre is

    (u_c, v_c) = ((x0 + x1) / 2, y1 - k a),   k = 0.5,

``k = sin(30 deg)``, a middle of the elevations a table is seen at (glasses
15-70 deg, robot camera about 48 deg). We tried fitting ``b`` to the lower edge
of the mask: perspective slants tall objects away from the image centre in a
wide-angle view, the edge is no longer a symmetric half ellipse, and the fit
was worse than the fixed ``k``. On the simulator's renders the error of this
centre against the true contact point, in units of ``a``, has a median of
0.1-0.3 and a 90th percentile below 0.5 for pawns, cups, fruits and plates in
both cameras, far below the gap between two objects (at least 2.4 ``a`` for
plates, 3.5 ``a`` for cups and fruits, 10 ``a`` for pawns).
"""

from __future__ import annotations

from dataclasses import dataclass

import numpy as np

from famhri_rt.alignment.geometry import Box

__all__ = ["FOOTPRINT_ASPECT", "Footprint", "footprint"]

#: ``b / a`` of the footprint ellipse.
FOOTPRINT_ASPECT: float = 0.5


@dataclass(frozen=True)
class Footprint:
    """Footprint ellipse in one image: ``centre`` ``(u, v)``, semi-axes ``a`` (horizontal) and ``b`` (vertical), px.

    ``contact`` is the bottom centre of the box, ``(u_c, y1)``.
    """

    centre: tuple[float, float]
    a: float
    b: float
    contact: tuple[float, float]

    def distance(self, point: np.ndarray) -> float:
        """Distance of ``point`` from the centre in units of ``a`` (a table distance up to the view's foreshortening)."""
        return float(np.hypot(float(point[0]) - self.centre[0], float(point[1]) - self.centre[1]) / max(self.a, 1e-6))

    def contains(self, point: np.ndarray) -> bool:
        """Whether ``point`` lies inside the ellipse."""
        du = (float(point[0]) - self.centre[0]) / max(self.a, 1e-6)
        dv = (float(point[1]) - self.centre[1]) / max(self.b, 1e-6)
        return du * du + dv * dv <= 1.0

    def polygon(self, n: int = 24) -> np.ndarray:
        """``n`` points ``(n, 2)`` on the ellipse (px)."""
        t = 2.0 * np.pi * np.arange(n) / n
        return np.stack([self.centre[0] + self.a * np.cos(t), self.centre[1] + self.b * np.sin(t)], axis=1)


def footprint(box: Box, aspect: float = FOOTPRINT_ASPECT) -> Footprint:
    """Footprint ellipse of an object with image ``box`` (px); see the module docstring."""
    x0, y0, x1, y1 = (float(v) for v in box)
    a = max(0.5 * (x1 - x0), 0.5)
    b = min(aspect * a, max(y1 - y0, 0.5))
    xc = 0.5 * (x0 + x1)
    return Footprint((xc, y1 - b), a, b, (xc, y1))
