"""Where a fuzz input meets a reader: a scratch folder and captured standard streams.

The captured streams encode strictly as UTF-8, as a terminal's do: text a
reader cannot print (a lone surrogate from a ``"\\ud800"`` escape) fails here
as it would in a shell, instead of passing silently through a ``StringIO``.
"""

from __future__ import annotations

import contextlib
import io
import json
import shutil
import tempfile
from collections.abc import Iterator
from pathlib import Path


class Workspace:
    """A temporary folder for input files, removed by :meth:`close`."""

    def __init__(self) -> None:
        self.root = Path(tempfile.mkdtemp(prefix="famhri-fuzz-"))

    def write(self, name: str, data: bytes) -> Path:
        """Write ``data`` to ``name`` inside the folder (subfolders made as needed); the path."""
        path = self.root / name
        path.parent.mkdir(parents=True, exist_ok=True)
        path.write_bytes(data)
        return path

    def close(self) -> None:
        """Remove the folder."""
        shutil.rmtree(self.root, ignore_errors=True)


def strict_text() -> io.TextIOWrapper:
    """A text stream over bytes that encodes as strict UTF-8 (what a UTF-8 terminal gives)."""
    return io.TextIOWrapper(io.BytesIO(), encoding="utf-8", errors="strict", newline="\n", write_through=True)


def text_in(data: bytes) -> io.TextIOWrapper:
    """``data`` as a text stdin that decodes strict UTF-8 (``sys.stdin`` in a UTF-8 locale)."""
    return io.TextIOWrapper(io.BytesIO(data), encoding="utf-8", errors="strict")


@contextlib.contextmanager
def captured() -> Iterator[tuple[io.TextIOWrapper, io.TextIOWrapper]]:
    """``sys.stdout`` and ``sys.stderr`` redirected to strict UTF-8 streams for the block."""
    out, err = strict_text(), strict_text()
    with contextlib.redirect_stdout(out), contextlib.redirect_stderr(err):
        yield out, err


def text_of(stream: io.TextIOWrapper) -> str:
    """What was written to a stream made by :func:`strict_text`."""
    stream.flush()
    buf = stream.buffer
    assert isinstance(buf, io.BytesIO)
    return buf.getvalue().decode("utf-8")


def _no_constant(name: str) -> None:
    raise InvalidOutput(f"output holds {name}, which is not JSON")


class InvalidOutput(Exception):
    """A reader printed something that is not the strict JSON its format promises."""


def strict_json(line: str) -> object:
    """``line`` decoded as strict JSON (no ``NaN``/``Infinity``); :class:`InvalidOutput` otherwise."""
    try:
        return json.loads(line, parse_constant=_no_constant)
    except json.JSONDecodeError as exc:
        raise InvalidOutput(f"output line is not JSON ({exc.msg}): {line[:80]!r}") from None
