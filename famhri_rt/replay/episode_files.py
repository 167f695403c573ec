"""What ``famhri replay`` reads of an episode folder, checked before anything runs.

Needed (paths relative to the episode, format in :mod:`famhri_rt.interaction.episode`):

- ``manifest.json``: the episode is complete;
- ``inputs/``: the recording as read (words, MPS eye gaze, trajectory, online calibration);
- ``extra/user.json``: scenario, seed, the command, the looks, the expectations and the synthetic
  user's file (``user_file``: its glasses camera ``T_device_rgb``);
- ``extra/sim_state.json``: the MuJoCo state at the start of the attempt (:mod:`famhri_rt.sim_state`);
- ``agents.jsonl``: the agents' recorded requests and answers;
- ``outcome.json``: what came out, with the confirmations' answers as given.

Anything missing or unreadable is an :class:`EpisodeError` naming the file
and what is wrong with it (``famhri replay`` exits 2 on it).
"""

from __future__ import annotations

import json
from dataclasses import dataclass
from pathlib import Path
from typing import Any

import numpy as np

from famhri_rt.interaction.episode import is_complete
from famhri_rt.interaction.recording import CALIBRATION_FILE, GAZE_FILE, TRAJECTORY_FILE, WORDS_FILE


class EpisodeError(ValueError):
    """An episode folder that cannot be replayed; the message names the file."""


@dataclass(frozen=True)
class EpisodeFiles:
    """The parsed documents of one episode (see the module docstring)."""

    folder: Path
    manifest: dict[str, Any]
    user: dict[str, Any]
    user_file: dict[str, Any]
    sim_state: dict[str, Any]
    outcome: dict[str, Any]

    @property
    def inputs(self) -> Path:
        """The recording folder."""
        return self.folder / "inputs"

    @property
    def agents(self) -> Path:
        """The agents' recorded calls."""
        return self.folder / "agents.jsonl"

    @property
    def scenario(self) -> str:
        """The scenario the episode ran in."""
        return str(self.user["scenario"])

    @property
    def seed(self) -> int:
        """The scene seed."""
        return int(self.user["seed"])

    @property
    def T_device_rgb(self) -> np.ndarray:
        """The glasses RGB camera in the device frame (4x4, m), from the synthetic user's file."""
        return np.asarray(self.user_file["T_device_rgb"], dtype=float)

    @property
    def confirmations(self) -> list[dict[str, Any]]:
        """The questions asked and the answers given, in order (object, question, answer)."""
        return list(self.outcome.get("confirmations") or [])


def _read_json(folder: Path, rel: str) -> Any:
    path = folder / rel
    if not path.is_file():
        raise EpisodeError(f"{folder}: {rel} is missing")
    try:
        return json.loads(path.read_text(encoding="utf-8"))
    except (OSError, UnicodeDecodeError) as exc:
        raise EpisodeError(f"{path}: cannot read it ({exc})") from None
    except json.JSONDecodeError as exc:
        raise EpisodeError(f"{path}: invalid JSON at line {exc.lineno} column {exc.colno}: {exc.msg}") from None


def _object(value: Any, where: str, keys: tuple[str, ...]) -> dict[str, Any]:
    if not isinstance(value, dict):
        raise EpisodeError(f"{where}: expected a JSON object, got {type(value).__name__}")
    for k in keys:
        if k not in value:
            raise EpisodeError(f"{where}: missing {k!r}")
    return value


def _check_looks(looks: Any, where: Path) -> None:
    """Each look is an object id or a table point ``[x, y]`` (m)."""
    if not isinstance(looks, list) or not looks:
        raise EpisodeError(f"{where}: 'looks' must be a non-empty list")
    for k, lk in enumerate(looks):
        point = isinstance(lk, list) and len(lk) == 2 and all(
            isinstance(v, (int, float)) and not isinstance(v, bool) for v in lk)
        if not (isinstance(lk, str) or point):
            raise EpisodeError(f"{where}: looks[{k}] must be an object id or [x, y] in metres, got {lk!r}")


def load_episode(folder: str | Path) -> EpisodeFiles:
    """The episode in ``folder``, every needed file present and readable; raises :class:`EpisodeError`."""
    f = Path(folder)
    if not f.is_dir():
        raise EpisodeError(f"{f}: no such episode folder")
    if not (f / "manifest.json").is_file():
        raise EpisodeError(f"{f}: manifest.json is missing (not a complete episode: a crashed writer's "
                           "folder, or not an episode)")
    if not is_complete(f):
        raise EpisodeError(f"{f}: a partial episode (its writer never finished)")
    manifest = _object(_read_json(f, "manifest.json"), f"{f / 'manifest.json'}", ("format",))
    for name in (WORDS_FILE, GAZE_FILE, TRAJECTORY_FILE, CALIBRATION_FILE):
        if not (f / "inputs" / name).is_file():
            raise EpisodeError(f"{f}: inputs/{name} is missing")
    if not (f / "agents.jsonl").is_file():
        raise EpisodeError(f"{f}: agents.jsonl is missing")
    user = _object(_read_json(f, "extra/user.json"), f"{f / 'extra/user.json'}",
                   ("scenario", "seed", "say", "looks", "user_file"))
    for key in ("seed", "user_seed"):
        v = user.get(key, 0)
        if not isinstance(v, int) or isinstance(v, bool) or v < 0:
            raise EpisodeError(f"{f / 'extra/user.json'}: {key!r} must be an integer >= 0, got {v!r}")
    _check_looks(user["looks"], f / "extra/user.json")
    if not isinstance(user["say"], str) or not isinstance(user["scenario"], str):
        raise EpisodeError(f"{f / 'extra/user.json'}: 'say' and 'scenario' must be strings")
    try:
        user_file = json.loads(user["user_file"])
    except (TypeError, json.JSONDecodeError) as exc:
        raise EpisodeError(f"{f / 'extra/user.json'}: 'user_file' is not the synthetic user's JSON ({exc})") from None
    user_file = _object(user_file, f"{f / 'extra/user.json'} user_file", ("T_device_rgb",))
    T = np.asarray(user_file["T_device_rgb"], dtype=object)
    if T.shape != (4, 4):
        raise EpisodeError(f"{f / 'extra/user.json'}: user_file T_device_rgb must be 4x4, got shape {T.shape}")
    sim_state = _object(_read_json(f, "extra/sim_state.json"), f"{f / 'extra/sim_state.json'}", ("spec", "state"))
    outcome = _object(_read_json(f, "outcome.json"), f"{f / 'outcome.json'}",
                      ("referred", "plan", "success", "failure_stage", "confirmations"))
    if not isinstance(outcome["confirmations"], list) or not all(
            isinstance(c, dict) and "answer" in c for c in outcome["confirmations"]):
        raise EpisodeError(f"{f / 'outcome.json'}: 'confirmations' must be a list of objects with 'answer'")
    return EpisodeFiles(f, manifest, user, user_file, sim_state, outcome)
