"""Line-numbered CSV reading shared by the MPS and speech readers.

Every reader here turns a malformed file into a :class:`GazeFormatError` that
names the file and the 1-based line: the header must have the required columns,
each data row must have as many fields as the header, and numbers must parse.
Blank lines are skipped. Only the standard library is used.
"""

from __future__ import annotations

import csv
import math
from collections.abc import Iterable, Sequence
from dataclasses import dataclass
from pathlib import Path

from .errors import GazeFormatError


@dataclass(frozen=True)
class CsvTable:
    """A CSV file's header and rows, each row with its 1-based line number in the file."""

    path: str
    header: tuple[str, ...]
    rows: tuple[tuple[str, ...], ...]
    lines: tuple[int, ...]

    def has(self, column: str) -> bool:
        """Whether the header has ``column``."""
        return column in self.header

    def index(self, column: str) -> int:
        """Position of ``column`` in the header (a :class:`GazeFormatError` if absent)."""
        try:
            return self.header.index(column)
        except ValueError:
            raise GazeFormatError(self.path, 1, f"missing column {column!r}") from None

    def floats(self, column: str, *, allow_empty: bool = False) -> list[float]:
        """The column as floats; empty fields become NaN when ``allow_empty``, else an error."""
        i = self.index(column)
        out: list[float] = []
        for row, line in zip(self.rows, self.lines):
            out.append(parse_float(row[i], self.path, line, column, allow_empty=allow_empty))
        return out

    def ints(self, column: str) -> list[int]:
        """The column as 64-bit integers (a float spelling of an integer, ``"12.0"``, is accepted)."""
        i = self.index(column)
        out: list[int] = []
        for row, line in zip(self.rows, self.lines):
            text = row[i].strip()
            try:
                value: int | float = int(text)
            except ValueError:  # "12.0", or too many digits for int()
                value = parse_float(text, self.path, line, column)
                if not value.is_integer():
                    raise GazeFormatError(self.path, line, f"column {column!r}: expected an integer, got {_short(text)}") from None
            if not INT64_MIN <= value <= INT64_MAX:
                raise GazeFormatError(self.path, line, f"column {column!r}: {_short(text)} is outside the 64-bit integer range")
            out.append(int(value))
        return out

    def strings(self, column: str) -> list[str]:
        """The column's raw text."""
        i = self.index(column)
        return [row[i] for row in self.rows]


#: Range of the integer columns (timestamps in us or ns are int64 everywhere downstream).
INT64_MIN, INT64_MAX = -(2**63), 2**63 - 1


def _short(text: str, limit: int = 40) -> str:
    """``repr(text)``, cut to ``limit`` characters (a 5,000-digit field stays readable in a message)."""
    r = repr(text)
    return r if len(r) <= limit else r[: limit - 4] + "...'"


def parse_float(text: str, path: str, line: int, column: str, *, allow_empty: bool = False) -> float:
    """``float(text)``, or NaN for an empty field when ``allow_empty``; errors name file and line."""
    text = text.strip()
    if text == "":
        if allow_empty:
            return math.nan
        raise GazeFormatError(path, line, f"column {column!r} is empty")
    try:
        return float(text)
    except ValueError:
        raise GazeFormatError(path, line, f"column {column!r}: not a number: {_short(text)}") from None


def read_csv_table(path: str | Path, required: Sequence[str] = (), *, what: str = "CSV file") -> CsvTable:
    """Read ``path`` as CSV with a header row; check ``required`` columns and row lengths."""
    p = str(path)
    try:
        with open(p, newline="", encoding="utf-8-sig") as f:
            return _parse(p, csv.reader(f), required, what)
    except OSError as exc:
        raise GazeFormatError(p, None, f"cannot read {what}: {exc.strerror or exc}") from None
    except UnicodeDecodeError as exc:
        raise GazeFormatError(p, None, f"not a UTF-8 text file ({exc.reason})") from None
    except csv.Error as exc:
        raise GazeFormatError(p, None, f"not a readable CSV file: {exc}") from None


def _parse(path: str, reader: Iterable[list[str]], required: Sequence[str], what: str) -> CsvTable:
    header: tuple[str, ...] | None = None
    rows: list[tuple[str, ...]] = []
    lines: list[int] = []
    line = 0
    for fields in reader:
        line = reader.line_num if hasattr(reader, "line_num") else line + 1  # type: ignore[attr-defined]
        if not fields or all(not x.strip() for x in fields):
            continue
        if header is None:
            header = tuple(x.strip() for x in fields)
            missing = [c for c in required if c not in header]
            if missing:
                raise GazeFormatError(path, line, f"not a {what}: missing column(s) {', '.join(missing)}")
            continue
        if len(fields) != len(header):
            raise GazeFormatError(path, line, f"expected {len(header)} fields as in the header, got {len(fields)}")
        rows.append(tuple(fields))
        lines.append(line)
    if header is None:
        raise GazeFormatError(path, None, f"empty file: expected a {what} with a header row")
    return CsvTable(path=path, header=header, rows=tuple(rows), lines=tuple(lines))
