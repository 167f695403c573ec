"""Binary STL reading with numpy (no numpy-stl or trimesh needed).

Layout: an 80-byte header, a little-endian ``uint32`` triangle count ``n``,
then ``n`` records of 50 bytes: normal (3 float32), three vertices (9 float32),
a ``uint16`` attribute. Units are those of the file (metres for the Panda).
"""

from __future__ import annotations

from pathlib import Path

import numpy as np

from famhri_rt.collision.errors import CollisionModelError

_RECORD = np.dtype([("normal", "<f4", (3,)), ("v", "<f4", (3, 3)), ("attr", "<u2")])


def read_binary_stl(path: Path | str) -> np.ndarray:
    """Triangles of a binary STL as an ``(n, 3, 3)`` float64 array (m)."""
    raw = Path(path).read_bytes()
    if len(raw) < 84:
        raise CollisionModelError(f"{path}: too short for a binary STL")
    n = int(np.frombuffer(raw, "<u4", count=1, offset=80)[0])
    if len(raw) != 84 + 50 * n:
        raise CollisionModelError(f"{path}: size {len(raw)} does not match {n} triangles (ASCII STL?)")
    rec = np.frombuffer(raw, _RECORD, count=n, offset=84)
    return rec["v"].astype(np.float64)


def unique_vertices(triangles: np.ndarray) -> np.ndarray:
    """The distinct vertices ``(m, 3)`` of a triangle array."""
    return np.unique(triangles.reshape(-1, 3), axis=0)
