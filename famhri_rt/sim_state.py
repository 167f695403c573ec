"""The simulation's state at the start of an attempt, as an episode stores it (``extra/sim_state.json``).

The state is MuJoCo's *integration state* (``mujoco.mjtState.mjSTATE_INTEGRATION``):
time, ``qpos``, ``qvel``, actuator activations, the warm start, ``ctrl``,
applied forces, active equalities, mocap poses, user data and plugin state,
everything ``mj_step`` reads. It is a flat float64 vector of
``mj_stateSize(model, spec)`` numbers; :func:`capture` takes it with
``mj_getState`` and :func:`restore` writes it back with ``mj_setState``
followed by ``mj_forward``, so positions, contacts and sensors derived from
it are recomputed. With the same MuJoCo version and the same model (the
scenario and seed rebuilt with ``build_world``) the restored world steps
exactly as the recorded one did.

The JSON document::

    {"mujoco": "4.0.0", "spec": 32767, "spec_name": "mjSTATE_INTEGRATION",
     "size": 1234, "time": 0.0, "nq": ..., "nv": ..., "state": [float, ...]}

Floats are written by ``json`` at full precision (the shortest text that reads
back to the same float64), so a round trip is exact. :func:`restore` raises
``ValueError`` naming what does not fit (size, model dimensions, a non-finite
number); a different MuJoCo version is allowed and reported by
:func:`version_note`.
"""

from __future__ import annotations

import math
from typing import Any

import mujoco
import numpy as np

#: The state components stored: everything the integrator reads.
SPEC = mujoco.mjtState.mjSTATE_INTEGRATION


def capture(model: mujoco.MjModel, data: mujoco.MjData) -> dict[str, Any]:
    """The integration state of ``data`` as the JSON document of the module docstring."""
    size = mujoco.mj_stateSize(model, SPEC)
    state = np.empty(size, dtype=np.float64)
    mujoco.mj_getState(model, data, state, SPEC)
    return {"mujoco": mujoco.__version__, "spec": int(SPEC), "spec_name": SPEC.name, "size": int(size),
            "time": float(data.time), "nq": int(model.nq), "nv": int(model.nv),
            "state": [float(x) for x in state]}


def restore(model: mujoco.MjModel, data: mujoco.MjData, doc: Any, where: str = "sim_state.json") -> None:
    """Set ``data`` to the stored state ``doc`` (``mj_setState`` + ``mj_forward``); ``ValueError`` naming
    ``where`` and the field when ``doc`` does not fit ``model``."""
    if not isinstance(doc, dict):
        raise ValueError(f"{where}: expected a JSON object, got {type(doc).__name__}")
    for key in ("spec", "state"):
        if key not in doc:
            raise ValueError(f"{where}: missing {key!r}")
    spec = doc["spec"]
    if not isinstance(spec, int) or isinstance(spec, bool):
        raise ValueError(f"{where}: 'spec' must be an integer (mjtState bits), got {spec!r}")
    if spec != int(SPEC):
        raise ValueError(f"{where}: 'spec' is {spec}; this runtime restores mjSTATE_INTEGRATION ({int(SPEC)})")
    for key, have in (("nq", model.nq), ("nv", model.nv)):
        if key in doc and doc[key] != have:
            raise ValueError(f"{where}: {key!r} is {doc[key]}, the rebuilt world has {have} (another scene?)")
    raw = doc["state"]
    if not isinstance(raw, list) or not all(isinstance(x, (int, float)) and not isinstance(x, bool) for x in raw):
        raise ValueError(f"{where}: 'state' must be a list of numbers")
    size = mujoco.mj_stateSize(model, SPEC)
    if len(raw) != size:
        raise ValueError(f"{where}: 'state' has {len(raw)} numbers, the rebuilt world needs {size} (another scene?)")
    state = np.asarray(raw, dtype=np.float64)
    if not all(math.isfinite(x) for x in state):
        raise ValueError(f"{where}: 'state' holds a number that is not finite")
    mujoco.mj_setState(model, data, state, SPEC)
    mujoco.mj_forward(model, data)


def version_note(doc: dict[str, Any]) -> str | None:
    """A sentence when the state was stored by another MuJoCo version (the replay may then drift), else None."""
    stored = doc.get("mujoco")
    if stored == mujoco.__version__:
        return None
    return f"the state was stored by MuJoCo {stored}, this is {mujoco.__version__}: the physics may differ slightly"
