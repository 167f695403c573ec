"""Episodes: one folder per interaction, in the paper's logging formats (SPEC.md "Logging"), owned here.

Layout of an episode folder (every path relative to it):

==========================  ===============================================================
``manifest.json``           written last: format version, files, outcome summary
``words.csv``               the words, ``word,start,end`` (s)
``inputs/``                 the recording as read (MPS eye gaze, trajectory, online calibration)
``gaze/target_<i>.json``    gaze points of each try of target i: ``[[[u, v], ...], ...]`` px
``frames/human_<t>.png``    the glasses frames used (t in us); ``frames/robot.png``
``overlays/target_<i>.png`` the gaze trajectory, the candidates and the chosen one on the frame
``detections.json``         detections per frame: id, category, box (masks left out)
``agents.jsonl``            the agents' requests and answers, in the replay backend's format
``plan.json``               the plan, its attempts and the verifier's diagnostics
``outcome.json``            stages and times, targets, confirmations, execution report, failure
``extra/``                  what the caller adds (the simulation: the user's command, looks,
                            options, scenario, seed, starting state)
==========================  ===============================================================

No face or pupil image is written. The folder is filled under a temporary
name (``.<name>.partial``) and renamed when complete, so a crash never
leaves a folder that looks complete: an episode is complete exactly when its
``manifest.json`` exists.
"""

from __future__ import annotations

import csv
import json
import shutil
from collections.abc import Iterable, Mapping
from pathlib import Path
from typing import Any

import cv2
import numpy as np

from famhri_rt.gaze import Word

from .interfaces import Detection, Frame

FORMAT = "famhri-episode/1"


def _json(path: Path, value: Any) -> None:
    path.parent.mkdir(parents=True, exist_ok=True)
    path.write_text(json.dumps(value, indent=1, default=str), encoding="utf-8")


def _png(path: Path, rgb: np.ndarray) -> None:
    path.parent.mkdir(parents=True, exist_ok=True)
    cv2.imwrite(str(path), cv2.cvtColor(np.ascontiguousarray(rgb), cv2.COLOR_RGB2BGR))


def overlay(frame: Frame, gaze: list[list[float]], detections: Iterable[Detection], chosen: str | None) -> np.ndarray:
    """The frame with the gaze trajectory (yellow, in time order), the candidates (blue) and the chosen one (green)."""
    img = cv2.cvtColor(np.ascontiguousarray(frame.rgb), cv2.COLOR_RGB2BGR)
    for d in detections:
        x0, y0, x1, y1 = (int(round(v)) for v in d.box)
        colour = (0, 200, 0) if d.id == chosen else (255, 120, 0)
        cv2.rectangle(img, (x0, y0), (x1, y1), colour, 3 if d.id == chosen else 1)
        cv2.putText(img, d.id, (x0, max(12, y0 - 4)), cv2.FONT_HERSHEY_SIMPLEX, 0.5, colour, 1, cv2.LINE_AA)
    pts = [(int(round(u)), int(round(v))) for u, v in gaze]
    for a, b in zip(pts, pts[1:]):
        cv2.line(img, a, b, (0, 220, 255), 1, cv2.LINE_AA)
    for p in pts:
        cv2.circle(img, p, 4, (0, 220, 255), -1, cv2.LINE_AA)
    return cv2.cvtColor(img, cv2.COLOR_BGR2RGB)


class EpisodeWriter:
    """Collects one episode under ``root/.<name>.partial`` and publishes it as ``root/<name>`` on :meth:`close`."""

    def __init__(self, root: str | Path, name: str) -> None:
        self.final = Path(root) / name
        self.dir = Path(root) / f".{name}.partial"
        if self.dir.exists():
            shutil.rmtree(self.dir)
        self.dir.mkdir(parents=True)
        self.files: list[str] = []

    def _add(self, rel: str) -> Path:
        self.files.append(rel)
        return self.dir / rel

    def words(self, words: Iterable[Word]) -> None:
        """``words.csv``: word, start, end (s)."""
        with self._add("words.csv").open("w", newline="", encoding="utf-8") as f:
            w = csv.writer(f)
            w.writerow(["word", "start", "end"])
            for x in words:
                w.writerow([x.raw.strip() or x.text, f"{x.start_s:.6f}", f"{x.end_s:.6f}"])

    def inputs(self, files: Iterable[str | Path]) -> None:
        """Copies of the recording's files as read, under ``inputs/``."""
        for src in files:
            dst = self._add(f"inputs/{Path(src).name}")
            dst.parent.mkdir(parents=True, exist_ok=True)
            shutil.copy2(src, dst)

    def frame(self, rel: str, frame: Frame) -> None:
        """A frame as PNG (RGB only: segmentation is ground truth, not a recording)."""
        _png(self._add(rel), frame.rgb)

    def image(self, rel: str, rgb: np.ndarray) -> None:
        """Any RGB image as PNG."""
        _png(self._add(rel), rgb)

    def json(self, rel: str, value: Any) -> None:
        """Any JSON document."""
        _json(self._add(rel), value)

    def jsonl(self, rel: str, lines: Iterable[Mapping[str, Any]]) -> None:
        """One JSON object per line."""
        p = self._add(rel)
        p.parent.mkdir(parents=True, exist_ok=True)
        p.write_text("".join(json.dumps(x, ensure_ascii=False, default=str) + "\n" for x in lines), encoding="utf-8")

    def close(self, summary: Mapping[str, Any]) -> Path:
        """Write ``manifest.json`` last and publish the folder (replacing an older episode of that name)."""
        _json(self.dir / "manifest.json", {"format": FORMAT, "files": sorted(self.files), **summary})
        if self.final.exists():
            shutil.rmtree(self.final)
        self.dir.rename(self.final)
        return self.final


def is_complete(folder: str | Path) -> bool:
    """Whether ``folder`` is a published episode (it has its manifest and no partial name)."""
    f = Path(folder)
    return (f / "manifest.json").is_file() and not f.name.endswith(".partial")


def read_manifest(folder: str | Path) -> dict[str, Any]:
    """The manifest of a complete episode (``ValueError`` when the episode is not complete)."""
    if not is_complete(folder):
        raise ValueError(f"{folder}: not a complete episode (no manifest.json)")
    return json.loads((Path(folder) / "manifest.json").read_text(encoding="utf-8"))
