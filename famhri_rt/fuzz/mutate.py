"""Mutations of good inputs: bytes, lines and fields, and JSON trees.

Three levels, each a pure function of a :class:`random.Random`:

- :func:`mutate_bytes`: 1-8 edits of the raw bytes (flip a bit, set a byte,
  insert an interesting token, delete, duplicate or swap a span, truncate,
  splice in a piece of another seed);
- :func:`mutate_lines`: line and field edits of CSV or JSON-lines text
  (duplicate, drop or swap lines; replace, add or drop a field with an edge
  value such as ``nan``, ``1e309``, a 5,000-digit integer or an empty field);
- :func:`mutate_tree`: edits of a decoded JSON value (replace a node by a random
  value, drop or add a key, wrap a node in a list, change a number to an edge
  value), written back with :func:`.json_text.dump`.
"""

from __future__ import annotations

import copy
import random
from typing import Any

from . import json_text

#: Byte strings worth inserting anywhere.
TOKENS: tuple[bytes, ...] = (
    b"[", b"]", b"{", b"}", b",", b":", b'"', b"\\", b"\n", b"\r", b"\r\n", b"\x00", b"\xff", b"\xc3", b"\xed\xa0\x80",
    b"\xef\xbb\xbf", b"NaN", b"-Infinity", b"1e999", b"null", b"true", b"-0", b"9" * 400, b"9" * 4301, b"```",
    b"```json\n", b"\t", b" ", b"'", b"#", b"\\ud800", b"\\u0000", b"e+", b".", b"-",
)
#: CSV field values at the edges of number and text parsing.
FIELDS: tuple[str, ...] = (
    "", " ", "nan", "NaN", "inf", "-inf", "1e309", "-1e309", "0", "-0", "1e-400", "9" * 25, "9" * 5000, "-" + "9" * 20,
    "0x10", "1_000", "\u0661\u0662", "1,5", '"', '""', "a\nb", "\x00", "\u202e", "12.0", "1e3", "+5", " 7 ", "True",
    "18446744073709551616", "-9223372036854775809", "9223372036854775807",
)


def _span(rng: random.Random, n: int) -> tuple[int, int]:
    i = rng.randint(0, n)
    return i, min(n, i + rng.choice((1, 2, 4, 8, 32, rng.randint(1, max(1, n)))))


def mutate_bytes(rng: random.Random, data: bytes, others: tuple[bytes, ...] = ()) -> bytes:
    """``data`` after 1-8 random byte-level edits (``others``: seeds to splice from)."""
    b = bytearray(data)
    for _ in range(rng.choice((1, 1, 2, 3, 4, 8))):
        op = rng.randrange(9)
        n = len(b)
        if op == 0 and n:
            i = rng.randrange(n)
            b[i] ^= 1 << rng.randrange(8)
        elif op == 1 and n:
            b[rng.randrange(n)] = rng.randrange(256)
        elif op == 2:
            i = rng.randint(0, n)
            b[i:i] = rng.choice(TOKENS)
        elif op == 3 and n:
            i, j = _span(rng, n)
            del b[i:j]
        elif op == 4 and n:
            i, j = _span(rng, n)
            b[j:j] = b[i:j] * rng.choice((1, 2, 10))
        elif op == 5 and n > 2:
            i, j = _span(rng, n // 2)
            k, m = _span(rng, n - j)
            k, m = k + j, m + j
            b[i:m] = b[k:m] + b[j:k] + b[i:j]
        elif op == 6 and n:
            del b[rng.randint(0, n):]
        elif op == 7 and others:
            src = rng.choice(others)
            i, j = _span(rng, len(src))
            k = rng.randint(0, n)
            b[k:k] = src[i:j]
        else:
            i = rng.randint(0, n)
            b[i:i] = bytes(rng.randrange(256) for _ in range(rng.randint(1, 16)))
    return bytes(b)


def mutate_lines(rng: random.Random, text: str, sep: str = ",") -> str:
    """``text`` after 1-4 line or field edits (``sep`` splits fields)."""
    lines = text.split("\n")
    for _ in range(rng.choice((1, 1, 2, 4))):
        n = len(lines)
        op = rng.randrange(8)
        i = rng.randrange(n) if n else 0
        if not n:
            lines.append(rng.choice(FIELDS))
        elif op == 0:
            lines.insert(i, lines[rng.randrange(n)])
        elif op == 1:
            del lines[i]
        elif op == 2:
            j = rng.randrange(n)
            lines[i], lines[j] = lines[j], lines[i]
        elif op in (3, 4, 5):
            fields = lines[i].split(sep)
            k = rng.randrange(len(fields))
            if op == 3:
                fields[k] = rng.choice(FIELDS)
            elif op == 4:
                fields.insert(k, rng.choice(FIELDS))
            elif len(fields) > 1:
                del fields[k]
            lines[i] = sep.join(fields)
        elif op == 6:
            lines = lines[: rng.randint(0, n)]
        else:
            lines.extend(lines[-1:] * rng.choice((10, 1000)))
    return "\n".join(lines)


def _nodes(v: Any, path: tuple[Any, ...] = ()) -> list[tuple[Any, ...]]:
    """Paths to every node of ``v`` (depth first, with a stack rather than recursion)."""
    out, todo = [], [(v, path)]
    while todo:
        node, p = todo.pop()
        out.append(p)
        if isinstance(node, dict):
            todo.extend((x, p + (k,)) for k, x in node.items())
        elif isinstance(node, list):
            todo.extend((x, p + (i,)) for i, x in enumerate(node))
    return out


def _get(v: Any, path: tuple[Any, ...]) -> Any:
    for k in path:
        v = v[k]
    return v


def mutate_tree(rng: random.Random, v: Any, vocabulary: tuple[str, ...] = ()) -> Any:
    """A deep copy of ``v`` after 1-4 node edits."""
    v = copy.deepcopy(v)
    for _ in range(rng.choice((1, 1, 2, 4))):
        paths = _nodes(v)
        path = rng.choice(paths)
        node = _get(v, path)
        op = rng.randrange(7)
        if op == 0:
            new: Any = json_text.value(rng, vocabulary, max_depth=3)
        elif op == 1:
            new = [node] if rng.random() < 0.7 else {rng.choice(vocabulary or ("k",)): node}
        elif op == 2 and isinstance(node, (int, float)) and not isinstance(node, bool):
            new = json_text.number(rng)
        elif op == 3 and isinstance(node, dict) and node:
            new = dict(node)
            del new[rng.choice(list(new))]
        elif op == 4 and isinstance(node, dict):
            new = dict(node)
            new[json_text.string(rng, vocabulary) if rng.random() < 0.5 else rng.choice(vocabulary or ("k",))] = (
                json_text.value(rng, vocabulary, max_depth=2))
        elif op == 5 and isinstance(node, list) and node:
            new = list(node)
            i = rng.randrange(len(new))
            new.insert(i, new[rng.randrange(len(new))]) if rng.random() < 0.6 else new.pop(i)
        else:
            new = json_text.string(rng, vocabulary) if rng.random() < 0.5 else json_text.number(rng)
        if not path:
            v = new
        else:
            _get(v, path[:-1])[path[-1]] = new
    return v
