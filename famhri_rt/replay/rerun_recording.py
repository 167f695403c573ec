"""A Rerun recording (``.rrd``) of a replay, on one timeline: ``episode`` (s).

Time: the human side keeps the glasses' clock (the recording's microseconds
/ 1e6: the words start about 0.3 s in). The robot side starts when the
recording ends (``t_robot0``, the last head pose) and advances by simulated
time: the executor's run ``i`` (a hover for a question, then the plan)
starts at ``t_robot0`` plus the simulated durations of the runs before it,
and its recorder samples (every 10 ticks) are ``k dt`` after that. Wall-clock
processing between the two is not on the timeline.

Entities (pixels: rerun puts pixel centres at half-integers, like the box
convention of the detections; gaze pixels have centres at integers, so they
are drawn at ``(u + 0.5, v + 0.5)``):

- ``glasses/image``: the glasses frame of each try of each target (JPEG), with
  ``glasses/image/gaze`` (the window's gaze points, ``Points2D``, and their path,
  ``LineStrips2D``) and ``glasses/image/detections`` (``Boxes2D`` of every human-view
  detection; the chosen one green);
- ``robot/image``: the robot camera at the start (the frame the objects were aligned
  in) with ``robot/image/detections``, and again at the end of the last run;
- ``robot/tcp``: the TCP position (``Points3D``, m, robot base frame) at each sample,
  and ``robot/tcp_path``: each run's whole path (``LineStrips3D``) at its end;
- ``joints/j<i>/q``: the commanded joint position (rad) at each sample, with the Panda's
  ``joints/j<i>/q_min`` and ``q_max`` (:data:`famhri_rt.safety.limits.PANDA`) as lines.

``rerun-sdk`` is optional (the ``viz`` extra): :func:`check_rerun` raises
:class:`RerunMissing` saying how to install it.
"""

from __future__ import annotations

import importlib
from pathlib import Path
from typing import Any

import numpy as np

from famhri_rt.safety.limits import PANDA

from .run import ReplayResult

TIMELINE = "episode"
APPLICATION_ID = "famhri-replay"
CHOSEN = (0, 200, 0)
CANDIDATE = (255, 120, 0)
GAZE = (255, 220, 0)


class RerunMissing(RuntimeError):
    """``rerun-sdk`` is not installed."""


def check_rerun() -> Any:
    """The ``rerun`` module; :class:`RerunMissing` when ``rerun-sdk`` is not installed."""
    try:
        return importlib.import_module("rerun")
    except ImportError:
        raise RerunMissing("--rerun needs rerun-sdk, which is not installed: pip install 'famhri-rt[viz]' "
                           "(or pip install rerun-sdk)") from None


def _robot_start(result: ReplayResult) -> float:
    """``t_robot0`` (s): the end of the recording on the glasses' clock."""
    t = result.recording.trajectory.t_us
    return float(t[-1]) / 1e6 if len(t) else 0.0


def _image(rr: Any, rgb: np.ndarray) -> Any:
    return rr.Image(np.ascontiguousarray(rgb)).compress(jpeg_quality=90)


def _boxes(rr: Any, dets: list[Any], chosen: str | None) -> Any:
    boxes = np.array([d.box for d in dets], dtype=float).reshape(-1, 4)
    colours = [CHOSEN if d.id == chosen else CANDIDATE for d in dets]
    return rr.Boxes2D(array=boxes, array_format=rr.Box2DFormat.XYXY, labels=[d.id for d in dets], colors=colours)


def _human_side(rr: Any, rec: Any, result: ReplayResult) -> None:
    outcome = result.result.outcome
    for t in outcome.targets:
        for frame, gaze in zip(t.frames, t.windows):
            rec.set_time(TIMELINE, duration=frame.t_us / 1e6)
            rec.log("glasses/image", _image(rr, frame.rgb))
            pts = np.asarray(gaze, dtype=float).reshape(-1, 2) + 0.5
            rec.log("glasses/image/gaze", rr.Points2D(pts, colors=[GAZE], radii=[4.0]),
                    rr.LineStrips2D([pts], colors=[GAZE]))
            dets = result.detector.detect(frame, None, "human")
            rec.log("glasses/image/detections", _boxes(rr, dets, t.human_label))


def _robot_side(rr: Any, rec: Any, result: ReplayResult, t0: float) -> float:
    """Log the robot's frames, TCP and joints from ``t0``; returns the time the last run ended."""
    outcome = result.result.outcome
    if outcome.robot_frame is not None:
        rec.set_time(TIMELINE, duration=t0)
        rec.log("robot/image", _image(rr, outcome.robot_frame.rgb))
        chosen = {r for r in outcome.referred if isinstance(r, str)}
        dets = outcome.robot_detections
        rec.log("robot/image/detections", rr.Boxes2D(
            array=np.array([d.box for d in dets], dtype=float).reshape(-1, 4), array_format=rr.Box2DFormat.XYXY,
            labels=[d.id for d in dets], colors=[CHOSEN if d.id in chosen else CANDIDATE for d in dets]))
    start = t0
    times: list[np.ndarray] = []
    qs: list[np.ndarray] = []
    for run in result.cell.runs:
        r = run.recorder
        if r.t:
            t = start + np.asarray(r.t, dtype=float)
            tcp = np.asarray(r.tcp, dtype=float).reshape(-1, 3)
            rec.send_columns("robot/tcp", indexes=[rr.TimeColumn(TIMELINE, duration=t)],
                             columns=rr.Points3D.columns(positions=tcp).partition([1] * len(t)))
            rec.set_time(TIMELINE, duration=float(t[-1]))
            rec.log("robot/tcp_path", rr.LineStrips3D([tcp]))
            times.append(t)
            qs.append(np.asarray(r.q, dtype=float).reshape(-1, 7))
        start += run.duration_s
    if times:
        t_all, q_all = np.concatenate(times), np.concatenate(qs)
        ends = np.array([t_all[0], t_all[-1]])
        for j in range(7):
            base = f"joints/j{j + 1}"
            rec.log(f"{base}/q", rr.SeriesLines(names=f"q{j + 1} (rad)"), static=True)
            rec.log(f"{base}/q_min", rr.SeriesLines(names="q_min", colors=[(200, 0, 0)]), static=True)
            rec.log(f"{base}/q_max", rr.SeriesLines(names="q_max", colors=[(200, 0, 0)]), static=True)
            rec.send_columns(f"{base}/q", indexes=[rr.TimeColumn(TIMELINE, duration=t_all)],
                             columns=rr.Scalars.columns(scalars=q_all[:, j]))
            for name, value in (("q_min", PANDA.q_min[j]), ("q_max", PANDA.q_max[j])):
                rec.send_columns(f"{base}/{name}", indexes=[rr.TimeColumn(TIMELINE, duration=ends)],
                                 columns=rr.Scalars.columns(scalars=np.full(2, float(value))))
    if result.cell.runs:
        rec.set_time(TIMELINE, duration=start)
        rec.log("robot/image", _image(rr, result.frames.robot_frame().rgb))
    return start


def write_rerun(result: ReplayResult, path: str | Path) -> Path:
    """Write the recording of ``result`` (see the module docstring) to ``path``; returns it."""
    rr = check_rerun()
    out = Path(path)
    out.parent.mkdir(parents=True, exist_ok=True)
    rec = rr.RecordingStream(APPLICATION_ID)
    rec.save(str(out))
    rec.log("robot", rr.ViewCoordinates.RIGHT_HAND_Z_UP, static=True)
    _human_side(rr, rec, result)
    _robot_side(rr, rec, result, _robot_start(result))
    rec.flush()
    rec.disconnect()
    return out


def entity_paths(path: str | Path) -> list[str]:
    """The entity paths an ``.rrd`` file holds, read back with rerun's reader."""
    rr = check_rerun()
    try:
        reader = importlib.import_module("rerun.experimental").RrdReader(str(path))
        return [str(p) for p in reader.store().schema().entity_paths()]
    except (ImportError, AttributeError):
        return [str(p) for p in rr.recording.load_recording(str(path)).schema().entity_paths()]
