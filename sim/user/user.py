"""The synthetic user: wears the glasses, speaks a command, looks at what it means; writes an Aria recording.

:func:`make_user` turns a :class:`~famhri_rt.sim.world.World`, a command, the looks (one
per target meant, in order: an object id or a table point (x, y) m) and their word spans
into a :class:`SyntheticUser` over the interaction ``[t_begin, t_end]`` = 0.3 s before the
first word to 1 s after the last (device time, s; the recording's microseconds are
``round(1e6 t)``):

* speech: :func:`.speech.speak` from ``options.speech_start_s``;
* head: :func:`.head.head_trajectory`, world = robot base frame, 1 kHz, from a given
  ``HeadPose`` or one drawn (:func:`.head.draw_head_pose`) that keeps every object in view;
* gaze: in each look's window (first word start to last word end of its span) the look's
  pattern (G1-G4) onto its target, between windows saccades and fixations on other
  objects (:mod:`.gaze_timeline`), sampled at ``options.rate_hz`` from a random phase, with
  the tracker error of :mod:`.gaze_noise`; the table-frame point (cm) becomes a base point
  ``g`` at the height the gaze meets (:func:`.targets.surface_height`).

The MPS eye gaze then is ``p = (T_world_device(t) T_device_cpf)^-1 g`` in the CPF:
``yaw = atan(p_x/p_z)``, ``pitch = atan(p_y/p_z)``, ``depth = |p|`` (m), with the head pose
interpolated as the trajectory reader does. :func:`write_recording` writes the four files
in the real formats (:mod:`.aria_writer`) plus ``user.json``; the same readers load them.
Random streams (speech, head, gaze) are independent children of ``seed``: the same inputs
give the same user, and a misheard-word rate does not change the gaze.
"""

from __future__ import annotations

import json
import uuid
from collections.abc import Sequence
from dataclasses import asdict, dataclass, field
from pathlib import Path

import numpy as np

from famhri_rt.gaze.camera import CameraCalibration
from famhri_rt.gaze.cpf import yaw_pitch
from famhri_rt.gaze.online_calibration import PINHOLE_MAX_ANGLE_RAD, RGB_LABEL
from famhri_rt.gaze.se3 import inverse, transform_points
from famhri_rt.gaze.trajectory import Trajectory, poses_at
from famhri_rt.gaze.words import Word

from .. import cameras
from ..scenarios import bounding_points
from ..table import TABLE_HEIGHT
from ..world import World
from .aria_writer import write_eyegaze_csv, write_online_calibration, write_trajectory_csv, write_words_csv
from .gaze_timeline import PlannedLook, Timeline, build_timeline, plan_look
from .head import DEVICE_SUBTYPE, HeadTrajectory, draw_head_pose, head_trajectory
from .options import FILES, UserOptions, check_spans, noise_model
from .speech import Mishearing, speak
from .targets import CM_PER_M, LookSpec, LookTarget, Scene, away_grid, away_point, check_look, object_at, \
    resolve_look, scene_of, surface_height, to_world

LEAD_IN_S = 0.3
TAIL_S = 1.0
#: Half width (m on the table) of the low/high gaze bounds written: the paper's mean error.
BOUND_M = 0.0158


@dataclass(frozen=True)
class SyntheticUser:
    """Everything one synthetic interaction produced (see the module docstring); arrays per gaze sample.

    Ground truth: ``eye_world`` (N, 3) m is where the eye aims (no tracker error), ``gaze_world`` what the
    tracker measures; ``look_index`` (N,) the look whose window holds the sample (-1: none);
    ``eye_on`` / ``gaze_on`` the object whose footprint holds the eye / measured point ("" = table);
    per look the target the gaze goes to, its pattern, the point looked at and when the gaze got there.
    """

    scenario: str
    world_seed: int
    seed: int
    command: str
    words: tuple[Word, ...]
    misheard: Mishearing | None
    looks: tuple[LookSpec, ...]
    spans: tuple[tuple[int, int], ...]
    options: UserOptions
    head: HeadTrajectory
    targets: tuple[LookTarget, ...]
    gaze_targets: tuple[str, ...]
    patterns: tuple[str, ...]
    windows_s: tuple[tuple[float, float], ...]
    look_points_world: np.ndarray
    landed_s: tuple[float, ...]
    t_begin_s: float
    t_end_s: float
    t_us: np.ndarray
    eye_world: np.ndarray
    gaze_world: np.ndarray
    look_index: np.ndarray
    eye_on: tuple[str, ...]
    gaze_on: tuple[str, ...]
    yaw: np.ndarray
    pitch: np.ndarray
    depth_m: np.ndarray
    camera: CameraCalibration = field(repr=False)

    def trajectory(self) -> Trajectory:
        """The head poses as read back from ``closed_loop_trajectory.csv``."""
        return self.head.trajectory()

    @property
    def T_device_cpf(self) -> np.ndarray:
        """``T_device_cpf`` (4x4) of the glasses (Gen1 DVT-S CAD)."""
        return self.head.T_device_cpf


def glasses_camera(T_device_rgb: np.ndarray) -> CameraCalibration:
    """The simulated glasses' RGB pinhole as the gaze package sees it: ``GLASSES_INTRINSICS`` with the
    principal point moved to pixel centres at integers (``cx - 0.5``, ``cy - 0.5``)."""
    K = cameras.GLASSES_INTRINSICS
    return CameraCalibration(label=RGB_LABEL, model="pinhole", params=np.array([K.fx, K.fy, K.cx - 0.5, K.cy - 0.5]),
                             width=K.width, height=K.height, T_device_camera=np.asarray(T_device_rgb, dtype=float),
                             max_angle_rad=PINHOLE_MAX_ANGLE_RAD, serial="sim-glasses")


def _conflicts(n: int, options: UserOptions) -> list[str]:
    out = ["none"] * n
    for name, idx in (("C4", options.neighbour_looks), ("C2", options.away_looks)):
        for k in idx:
            if not 0 <= k < n:
                raise ValueError(f"{name} look index {k} is outside the {n} looks")
            if out[k] != "none":
                raise ValueError(f"look {k} cannot be both C2 and C4")
            out[k] = name
    return out


def _patterns(rng: np.random.Generator, n: int, options: UserOptions) -> list[str]:
    if options.pattern is None:
        return [str(rng.choice(["G1", "G2", "G3", "G4"])) for _ in range(n)]
    if isinstance(options.pattern, str):
        return [options.pattern] * n
    if len(options.pattern) != n:
        raise ValueError(f"{len(options.pattern)} patterns for {n} looks")
    return list(options.pattern)


def _visible(head: cameras.HeadPose, grid_cm: np.ndarray) -> np.ndarray:
    pts = to_world(grid_cm, np.zeros(len(grid_cm)))
    uv, z = cameras.project(cameras.GLASSES_INTRINSICS, cameras.glasses_pose(head), pts)
    K, m = cameras.GLASSES_INTRINSICS, 40.0
    return (z > 0) & (uv[:, 0] >= m) & (uv[:, 1] >= m) & (uv[:, 0] <= K.width - m) & (uv[:, 1] <= K.height - m)


def _plan_looks(rng: np.random.Generator, scene: Scene, targets: list[LookTarget], patterns: list[str],
                windows: list[tuple[float, float]], times_s: np.ndarray, head: HeadTrajectory,
                options: UserOptions) -> list[PlannedLook]:
    plans = []
    for k, target in enumerate(targets):
        i = int(np.clip(np.searchsorted(head.t_us, round(windows[k][0] * 1e6)), 0, len(head.t_us) - 1))
        cpf = (head.T_world_device[i] @ head.T_device_cpf)[:3, 3]
        eye_cm = np.array([cpf[0], cpf[1], cpf[2] - TABLE_HEIGHT]) * CM_PER_M
        smooth = options.sweep == "smooth" or (options.sweep == "mixed" and rng.uniform() < 0.5)
        plans.append(plan_look(rng, scene, target, patterns[k], smooth, windows[k], times_s, eye_cm))
    return plans


def make_user(world: World, command: str, looks: Sequence[LookSpec], spans: Sequence[int | tuple[int, int]],
              options: UserOptions = UserOptions(), seed: int = 0, head: cameras.HeadPose | None = None
              ) -> SyntheticUser:
    """The synthetic user of one interaction (see the module docstring).

    ``spans[k]`` is the word index (or inclusive ``(first, last)``) during which look k happens.
    Raises ``ValueError`` for an unknown object id or a point off the table in ``looks``, a span
    outside the words or out of order, bad options, a negative seed, or a head pose outside the ranges.
    """
    options.check()
    if int(seed) < 0:
        raise ValueError(f"seed {seed} must be >= 0")
    scene = scene_of(world)
    specs = [check_look(scene, look, k) for k, look in enumerate(looks)]
    if not specs:
        raise ValueError("a synthetic user needs at least one look")
    r_speech, r_head, r_gaze = (np.random.default_rng(s) for s in np.random.SeedSequence(int(seed)).spawn(3))
    words, miss = speak(command, options.speech_start_s, r_speech, options.misheard_rate)
    words = [Word(w.text, round(w.start_s * 1e6) / 1e6, round(w.end_s * 1e6) / 1e6, w.confidence, w.raw) for w in words]
    span_pairs = check_spans(spans, len(specs), len(words))
    conflicts = _conflicts(len(specs), options)
    t_begin, t_end = words[0].start_s - LEAD_IN_S, words[-1].end_s + TAIL_S
    if head is None:
        pts = np.vstack([bounding_points(world.objects[o].kind.category, tuple(world.object_pose(o)[0]))
                         for o in world.object_ids])
        head = draw_head_pose(r_head, pts)
    head.check()
    traj = head_trajectory(head, t_begin, t_end, r_head, options.max_shift_m, options.max_turn_deg)
    phase = r_gaze.uniform(0.0, 1.0 / options.rate_hz)
    t_us = np.round((t_begin + phase + np.arange(int((t_end - t_begin) * options.rate_hz) + 2) / options.rate_hz)
                    * 1e6).astype(np.int64)
    t_us = t_us[t_us <= round(t_end * 1e6)]
    times_s = t_us * 1e-6
    grid = away_grid(scene)
    visible = _visible(head, grid)
    away = away_point(scene, r_gaze, visible, grid) if "C2" in conflicts else None  # one place to look away to
    targets = [resolve_look(scene, spec, conflicts[k], away) for k, spec in enumerate(specs)]
    patterns = ["G1" if c == "C2" else p for c, p in zip(conflicts, _patterns(r_gaze, len(specs), options))]
    windows = [(words[a].start_s, words[b].end_s) for a, b in span_pairs]
    plans = _plan_looks(r_gaze, scene, targets, patterns, windows, times_s, traj, options)
    tl: Timeline = build_timeline(r_gaze, scene, plans, times_s, t_begin, noise_model(options.noise))
    z = surface_height(scene, tl.eye_cm)
    eye_w, gaze_w = to_world(tl.eye_cm, z), to_world(tl.gaze_cm, z)
    T_cpf = poses_at(traj.trajectory(), t_us).T_world_device @ traj.T_device_cpf
    p = transform_points(inverse(T_cpf), gaze_w)
    yaw, pitch = yaw_pitch(p)
    bad = p[:, 2] <= 1e-3  # not forward: an invalid row, as MPS would not give one
    yaw[bad], pitch[bad] = np.nan, np.nan
    look_pts = to_world(np.array([pl.look_cm[:2] for pl in plans]), np.array([pl.look_cm[2] for pl in plans]))
    return SyntheticUser(
        scenario=world.layout.scenario, world_seed=int(world.layout.seed), seed=int(seed), command=command,
        words=tuple(words), misheard=miss, looks=tuple(specs), spans=tuple(span_pairs), options=options, head=traj,
        targets=tuple(targets), gaze_targets=tuple(t.gaze_label(scene) for t in targets), patterns=tuple(pl.pattern for pl in plans),
        windows_s=tuple(windows), look_points_world=look_pts, landed_s=tl.landed_s, t_begin_s=t_begin, t_end_s=t_end,
        t_us=t_us, eye_world=eye_w, gaze_world=gaze_w, look_index=tl.look_index,
        eye_on=tuple(object_at(scene, tl.eye_cm)), gaze_on=tuple(object_at(scene, tl.gaze_cm)),
        yaw=yaw, pitch=pitch, depth_m=np.linalg.norm(p, axis=1), camera=glasses_camera(traj.T_device_rgb))


def write_recording(user: SyntheticUser, folder: str | Path) -> dict[str, Path]:
    """Write the user's Aria recording into ``folder`` (created): eye gaze, trajectory, calibration,
    words and ``user.json``; returns the paths by kind (``gaze``, ``trajectory``, ``calibration``,
    ``words``, ``user``)."""
    f = Path(folder)
    f.mkdir(parents=True, exist_ok=True)
    uid = str(uuid.UUID(bytes=np.random.default_rng([user.seed, 7]).bytes(16), version=4))
    half = BOUND_M / np.maximum(user.depth_m, 1e-6)
    out = {
        "gaze": write_eyegaze_csv(f / FILES["gaze"], user.t_us, user.yaw, user.pitch, user.depth_m, half, uid),
        "trajectory": write_trajectory_csv(f / FILES["trajectory"], user.head.t_us, user.head.T_world_device, uid),
        "calibration": write_online_calibration(f / FILES["calibration"], int(user.head.t_us[0]), [user.camera]),
        "words": write_words_csv(f / FILES["words"], list(user.words)),
    }
    meta = {
        "command": user.command, "scenario": user.scenario, "world_seed": user.world_seed, "seed": user.seed,
        "looks": [lk if isinstance(lk, str) else list(lk) for lk in user.looks], "spans": [list(s) for s in user.spans],
        "options": asdict(user.options), "head_pose": asdict(user.head.head), "device_subtype": DEVICE_SUBTYPE,
        "T_device_rgb": user.head.T_device_rgb.tolist(), "T_device_cpf": user.head.T_device_cpf.tolist(),
        "patterns": list(user.patterns), "conflicts": [t.conflict for t in user.targets],
        "gaze_targets": list(user.gaze_targets), "windows_s": [list(w) for w in user.windows_s],
        "look_points_m": user.look_points_world.tolist(), "landed_s": list(user.landed_s),
        "misheard": None if user.misheard is None else asdict(user.misheard),
        "interaction_s": [user.t_begin_s, user.t_end_s], "files": {k: p.name for k, p in out.items()},
    }
    out["user"] = f / FILES["user"]
    out["user"].write_text(json.dumps(meta, indent=2) + "\n", encoding="utf-8")
    return out
