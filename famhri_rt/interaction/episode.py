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
``extra/``                  what the caller adds; the simulation: ``extra/user.json`` (the
                            command, looks, expectations, scenario, seed, user seed and the
                            synthetic user's file) and ``extra/sim_state.json`` (the MuJoCo
                            state at the start of the attempt, :mod:`famhri_rt.sim_state`)
==========================  ===============================================================

The confirmations' answers as given are in ``outcome.json`` (``confirmations``,
in the order asked: object, question, answer ``true``/``false``/``null``).

No face or pupil image is written.

Crash safety: the folder is filled under a temporary name
(``.<name>.partial``); :meth:`EpisodeWriter.close` writes ``manifest.json``
last, syncs every file and the folder to disk (``fsync``), renames the folder
to ``<name>`` and syncs the parent, so after ``close`` returns the episode
survives a power cut, and before it no folder looks complete: an episode is
complete exactly when its name has no ``.partial`` and its ``manifest.json``
exists. :func:`list_episodes` lists only those; :func:`clean_partials`
removes what a killed writer left.
"""

from __future__ import annotations

import csv
import json
import os
import shutil
from collections.abc import Iterable, Mapping
from pathlib import Path
from typing import Any

import cv2
import numpy as np

from famhri_rt.gaze import Word

from .interfaces import Detection, Frame

FORMAT = "famhri-episode/1"


#: Suffix of a folder being written.
PARTIAL = ".partial"


def _json(path: Path, value: Any, indent: int | None = 1) -> None:
    path.parent.mkdir(parents=True, exist_ok=True)
    path.write_text(json.dumps(value, indent=indent, default=str), encoding="utf-8")


def _fsync(path: Path) -> None:
    """Flush ``path`` (a file or a folder) to disk; folders where the OS cannot open them are skipped."""
    flags = os.O_RDONLY | (getattr(os, "O_DIRECTORY", 0) if path.is_dir() else 0)
    try:
        fd = os.open(path, flags)
    except OSError:
        if path.is_dir():  # e.g. Windows cannot open a folder
            return
        raise
    try:
        os.fsync(fd)
    finally:
        os.close(fd)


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
        if not name or name.startswith(".") or "/" in name or "\\" in name:
            raise ValueError(f"episode name {name!r}: a plain folder name, not starting with '.'")
        self.final = Path(root) / name
        self.dir = Path(root) / f".{name}{PARTIAL}"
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

    def json(self, rel: str, value: Any, indent: int | None = 1) -> None:
        """Any JSON document (``indent=None``: one line, for long arrays)."""
        _json(self._add(rel), value, indent)

    def jsonl(self, rel: str, lines: Iterable[Mapping[str, Any]]) -> None:
        """One JSON object per line."""
        p = self._add(rel)
        p.parent.mkdir(parents=True, exist_ok=True)
        p.write_text("".join(json.dumps(x, ensure_ascii=False, default=str) + "\n" for x in lines), encoding="utf-8")

    def close(self, summary: Mapping[str, Any]) -> Path:
        """Write ``manifest.json`` last, sync everything and publish the folder (replacing an older episode of
        that name); see the module docstring."""
        _json(self.dir / "manifest.json", {"format": FORMAT, "files": sorted(self.files), **summary})
        for path in sorted(self.dir.rglob("*"), key=lambda p: len(p.parts), reverse=True):  # files, then folders
            _fsync(path)
        _fsync(self.dir)
        if self.final.exists():
            shutil.rmtree(self.final)
        self.dir.rename(self.final)
        _fsync(self.final.parent)
        return self.final


def is_complete(folder: str | Path) -> bool:
    """Whether ``folder`` is a published episode (it has its manifest and no partial name)."""
    f = Path(folder)
    return (f / "manifest.json").is_file() and not f.name.endswith(PARTIAL)


def read_manifest(folder: str | Path) -> dict[str, Any]:
    """The manifest of a complete episode (``ValueError`` when the episode is not complete)."""
    if not is_complete(folder):
        raise ValueError(f"{folder}: not a complete episode (no manifest.json)")
    return json.loads((Path(folder) / "manifest.json").read_text(encoding="utf-8"))


def list_episodes(root: str | Path) -> list[dict[str, Any]]:
    """The complete episodes under ``root``, sorted by name: each manifest with ``id`` (the folder's name) and
    ``path``. A missing ``root`` lists nothing; a partial folder or one without a readable manifest is left out."""
    r = Path(root)
    if not r.is_dir():
        return []
    out = []
    for folder in sorted(r.iterdir()):
        if not folder.is_dir() or not is_complete(folder):
            continue
        try:
            manifest = json.loads((folder / "manifest.json").read_text(encoding="utf-8"))
        except (OSError, UnicodeDecodeError, json.JSONDecodeError):
            continue
        if isinstance(manifest, dict):
            out.append({"id": folder.name, "path": str(folder), **manifest})
    return out


def clean_partials(root: str | Path) -> list[Path]:
    """Remove the ``.<name>.partial`` folders a killed writer left under ``root``; returns what was removed."""
    r = Path(root)
    if not r.is_dir():
        return []
    removed = []
    for folder in sorted(r.iterdir()):
        if folder.is_dir() and folder.name.startswith(".") and folder.name.endswith(PARTIAL):
            shutil.rmtree(folder)
            removed.append(folder)
    return removed
