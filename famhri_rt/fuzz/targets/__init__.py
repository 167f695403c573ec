"""The fuzz targets, one module per family; importing this package registers them all.

| module | targets |
|---|---|
| :mod:`.plans` | ``plan``, ``lint``, ``scene`` |
| :mod:`.fuse` | ``fuse`` |
| :mod:`.gaze` | ``words_whisper``, ``words_csv``, ``words_aea``, ``eye_gaze``, ``trajectory``, ``online_calibration``, ``recording`` |
| :mod:`.agents` | ``command``, ``command_answer`` |
| :mod:`.daemon` | ``daemon`` |

Where new readers of outside data go: a module here that builds a
:class:`~famhri_rt.fuzz.target.Target` and calls ``register``, and an import
below.
"""

from __future__ import annotations

from . import agents, daemon, fuse, gaze, plans  # noqa: F401  (each registers its targets)
