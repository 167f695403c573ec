"""Procedural textures: enough detail for keypoint matching, labels that tell twins apart.

Every image is ``(height, width, 3)`` uint8 RGB, row 0 at the top. Objects of
one category share the colour and the pattern (drawn from a generator seeded by
the category name, so both cups look alike); each instance adds its own small
label, a white sticker with its number, twice around the object (at u = 0.25 and
u = 0.75, which :mod:`.objects` turns towards +x and -x of the object frame).
The table carries a dense random pattern of blobs and grain (about 1 px per mm)
so that a feature matcher finds keypoints everywhere on it.
"""

from __future__ import annotations

import zlib
from functools import lru_cache

import cv2
import numpy as np

RGB = tuple[float, float, float]


def _rgb255(c: RGB) -> tuple[int, int, int]:
    return tuple(int(round(255 * max(0.0, min(1.0, x)))) for x in c)  # type: ignore[return-value]


def category_rng(category: str) -> np.random.Generator:
    """Generator seeded by the category name (stable across runs and platforms)."""
    return np.random.default_rng(zlib.crc32(category.encode()))


def blobs(
    img: np.ndarray,
    rng: np.random.Generator,
    count: int,
    palette: list[RGB],
    radius_px: tuple[int, int],
) -> np.ndarray:
    """Draw ``count`` filled ellipses of random size, angle and palette colour, in place."""
    h, w = img.shape[:2]
    for _ in range(count):
        cx, cy = int(rng.integers(0, w)), int(rng.integers(0, h))
        ax = int(rng.integers(radius_px[0], radius_px[1] + 1))
        ay = int(rng.integers(max(1, radius_px[0] // 2), radius_px[1] + 1))
        colour = _rgb255(palette[int(rng.integers(0, len(palette)))])
        cv2.ellipse(img, (cx, cy), (ax, ay), float(rng.uniform(0, 180)), 0, 360, colour, -1, cv2.LINE_AA)
    return img


def sticker(img: np.ndarray, centre: tuple[int, int], radius: int, text: str) -> np.ndarray:
    """A white round sticker with black ``text`` (the instance label), in place."""
    cv2.circle(img, centre, radius, (250, 250, 250), -1, cv2.LINE_AA)
    cv2.circle(img, centre, radius, (20, 20, 20), max(1, radius // 10), cv2.LINE_AA)
    scale = radius / 22.0
    thick = max(1, int(round(radius / 8)))
    (tw, th), _ = cv2.getTextSize(text, cv2.FONT_HERSHEY_SIMPLEX, scale, thick)
    org = (centre[0] - tw // 2, centre[1] + th // 2)
    cv2.putText(img, text, org, cv2.FONT_HERSHEY_SIMPLEX, scale, (10, 10, 10), thick, cv2.LINE_AA)
    return img


@lru_cache(maxsize=256)
def object_texture(
    category: str,
    label: str,
    base: RGB,
    palette: tuple[RGB, ...],
    size: tuple[int, int] = (256, 512),
    label_band: tuple[float, float] = (0.15, 0.55),
) -> np.ndarray:
    """Texture of one instance: category pattern plus two ``label`` stickers (cached, read-only).

    ``size`` is ``(height, width)`` px; ``label_band`` the vertical range
    (fraction of the height) where the stickers sit; an empty ``label`` or an
    empty band draws no sticker.
    """
    h, w = size
    img = np.empty((h, w, 3), dtype=np.uint8)
    img[:] = _rgb255(base)
    rng = category_rng(category)
    blobs(img, rng, count=w * h // 900, palette=list(palette), radius_px=(3, 9))
    # fine grain so that even the plain parts carry detail
    grain = rng.normal(0.0, 9.0, size=(h, w, 1))
    img = np.clip(img.astype(float) + grain, 0, 255).astype(np.uint8)
    r = int(0.5 * (label_band[1] - label_band[0]) * h)
    cy = int(0.5 * (label_band[0] + label_band[1]) * h)
    if label and r > 0:
        for u in (0.25, 0.75):
            sticker(img, (int(u * w), cy), r, label)
    img.flags.writeable = False
    return img


@lru_cache(maxsize=64)
def sticker_texture(label: str, background: RGB, size: int = 128) -> np.ndarray:
    """A square image holding one round sticker (for the flat top of an object; cached, read-only)."""
    img = np.empty((size, size, 3), dtype=np.uint8)
    img[:] = _rgb255(background)
    sticker(img, (size // 2, size // 2), int(0.42 * size), label)
    img.flags.writeable = False
    return img


@lru_cache(maxsize=4)
def table_texture(size: int = 1024, seed: int = 7) -> np.ndarray:
    """Light wood-like table top with dense blobs: about 1 px per mm on a 1 m table (cached, read-only)."""
    rng = np.random.default_rng(seed)
    y = np.arange(size)[:, None]
    x = np.arange(size)[None, :]
    grain = 0.5 + 0.5 * np.sin(2 * np.pi * (x / 37.0 + 0.8 * np.sin(y / 91.0) + 0.3 * np.sin(y / 23.0)))
    base = np.array(_rgb255((0.74, 0.60, 0.45)), dtype=float)
    img = np.clip(base[None, None, :] * (0.85 + 0.15 * grain[..., None]), 0, 255).astype(np.uint8)
    palette = [(0.55, 0.42, 0.30), (0.85, 0.74, 0.60), (0.45, 0.35, 0.28), (0.92, 0.86, 0.75)]
    blobs(img, rng, count=2500, palette=palette, radius_px=(2, 7))
    img.flags.writeable = False
    return img


def floor_texture(size: int = 256) -> np.ndarray:
    """Grey checker for the floor under the table."""
    tile = size // 8
    yy, xx = np.mgrid[0:size, 0:size]
    check = ((yy // tile + xx // tile) % 2).astype(np.uint8)
    img = np.where(check[..., None] == 1, 110, 80).astype(np.uint8)
    return np.repeat(img, 3, axis=2)
