"""Where the Panda model lives: ``example-robot-data``'s ``panda.urdf``.

One URDF serves Pinocchio (kinematics) and MuJoCo (the simulated arm), so the
two agree exactly. The wheel installs it under ``cmeel.prefix/share``; the
URDF's ``package://`` URIs resolve against that ``share`` folder.
"""

from __future__ import annotations

import importlib.metadata
from functools import cache
from pathlib import Path

URDF_RELATIVE = Path("example-robot-data/robots/panda_description/urdf/panda.urdf")


class AssetError(RuntimeError):
    """The Panda model files cannot be found."""


@cache
def share_dir() -> Path:
    """The ``share`` folder that ``package://`` URIs of the Panda URDF resolve against."""
    try:
        dist = importlib.metadata.distribution("example-robot-data")
    except importlib.metadata.PackageNotFoundError as exc:  # pragma: no cover - install problem
        raise AssetError("example-robot-data is not installed; pip install example-robot-data==6.0.0") from exc
    share = Path(str(dist.locate_file("cmeel.prefix/share")))
    if not (share / URDF_RELATIVE).is_file():  # pragma: no cover - install problem
        raise AssetError(f"panda.urdf not found under {share}")
    return share


def panda_urdf() -> Path:
    """Absolute path of ``panda.urdf``."""
    return share_dir() / URDF_RELATIVE


def resolve_package_uri(uri: str) -> Path:
    """Turn ``package://example-robot-data/...`` into an absolute file path."""
    prefix = "package://"
    if not uri.startswith(prefix):
        return Path(uri)
    return share_dir() / uri[len(prefix):]
