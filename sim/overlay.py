"""Pictures for people: segmentation overlays with boxes and ids, PNG writing.

The overlay blends a colour per object (by category, lighter for higher k)
over the RGB image at ``ALPHA``, draws each detection's box and writes its id
at the box's top-left corner and a dot at its centre pixel.
"""

from __future__ import annotations

from pathlib import Path

import cv2
import numpy as np

from .perception import Detection

ALPHA: float = 0.45
_CATEGORY_BGR = {"pawn": (40, 40, 230), "cup": (230, 140, 30), "fruit": (180, 40, 220), "plate": (40, 200, 60)}


def _colour(det: Detection) -> tuple[int, int, int]:
    base = np.array(_CATEGORY_BGR.get(det.category, (200, 200, 200)), dtype=float)
    k = int(det.id.rsplit("_", 1)[1]) if det.id.rsplit("_", 1)[-1].isdigit() else 1
    shade = 0.55 + 0.45 * ((k * 0.37) % 1.0)
    return tuple(int(x) for x in np.clip(base * shade + 255 * (1 - shade) * 0.3, 0, 255))  # type: ignore[return-value]


def overlay(rgb: np.ndarray, detections: list[Detection]) -> np.ndarray:
    """RGB image with each detection's mask tinted, its box drawn and its id written (returns RGB)."""
    bgr = cv2.cvtColor(rgb, cv2.COLOR_RGB2BGR).astype(float)
    tint = bgr.copy()
    for det in detections:
        tint[det.mask] = _colour(det)
    out = (1 - ALPHA) * bgr + ALPHA * tint
    img = np.clip(out, 0, 255).astype(np.uint8)
    scale = max(0.4, img.shape[0] / 1400.0)
    for det in detections:
        c = _colour(det)
        x0, y0, x1, y1 = (int(round(v)) for v in det.box)
        cv2.rectangle(img, (x0, y0), (x1 - 1, y1 - 1), c, 1, cv2.LINE_AA)
        u, v = (int(det.centre[0]), int(det.centre[1]))
        cv2.circle(img, (u, v), 3, (255, 255, 255), -1, cv2.LINE_AA)
        org = (x0, max(12, y0 - 4))
        cv2.putText(img, det.id, org, cv2.FONT_HERSHEY_SIMPLEX, scale, (0, 0, 0), 3, cv2.LINE_AA)
        cv2.putText(img, det.id, org, cv2.FONT_HERSHEY_SIMPLEX, scale, (255, 255, 255), 1, cv2.LINE_AA)
    return cv2.cvtColor(img, cv2.COLOR_BGR2RGB)


def write_png(path: Path | str, rgb: np.ndarray) -> Path:
    """Write an RGB image as PNG, best compression (creating the folder); returns the path."""
    p = Path(path)
    p.parent.mkdir(parents=True, exist_ok=True)
    if not cv2.imwrite(str(p), cv2.cvtColor(rgb, cv2.COLOR_RGB2BGR), [cv2.IMWRITE_PNG_COMPRESSION, 9]):
        raise OSError(f"could not write {p}")
    return p
