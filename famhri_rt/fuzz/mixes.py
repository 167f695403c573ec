"""The input mixtures shared by the targets: JSON documents, JSON lines, CSV files.

Each returns a :data:`~.target.Generate` mixing, by weight: a good seed as is,
tree mutations of a seed, byte mutations, random documents over the format's
vocabulary, deep nesting, very long strings, and random bytes.
"""

from __future__ import annotations

import json
import random
from collections.abc import Sequence

from . import json_text
from .mutate import mutate_bytes, mutate_lines, mutate_tree
from .target import Generate, mixture, pick

#: The largest inputs made are about this many bytes (1 MB: a plan or a calibration is 1,000 times smaller).
MAX_BYTES = 1_000_000


def random_bytes(rng: random.Random) -> bytes:
    """0 to 4,096 random bytes (sometimes after a UTF-8 byte-order mark)."""
    data = bytes(rng.randrange(256) for _ in range(rng.choice((0, 1, 7, 64, rng.randint(0, 4096)))))
    return (b"\xef\xbb\xbf" + data) if rng.random() < 0.1 else data


def _decoded(seeds: Sequence[str]) -> list[object]:
    out = []
    for s in seeds:
        try:
            out.append(json.loads(s))
        except ValueError:  # prose around the JSON: mutated as bytes only
            pass
    return out


def json_inputs(seeds: Sequence[str], vocabulary: tuple[str, ...], *, prose: bool = False) -> Generate:
    """JSON documents: seeds, their mutations, random and deep documents, long strings, bytes.

    ``prose`` adds documents wrapped as an LLM writes them: in a code fence, after a
    sentence, or two of them.
    """
    raw = tuple(s.encode("utf-8") for s in seeds)
    trees = _decoded(seeds)

    def tree(rng: random.Random) -> bytes:
        v = mutate_tree(rng, rng.choice(trees), vocabulary)
        return json_text.dump(v, indent=rng.choice((None, None, 1, 2))).encode("utf-8", "surrogatepass")

    def byte(rng: random.Random) -> bytes:
        return mutate_bytes(rng, rng.choice(raw), raw)

    def fresh(rng: random.Random) -> bytes:
        return json_text.dump(json_text.value(rng, vocabulary)).encode("utf-8", "surrogatepass")

    def deep(rng: random.Random) -> bytes:
        return json_text.deep(rng, rng.choice(("1", "[]", '"cup_1"', "{}", ""))).encode()

    def long(rng: random.Random) -> bytes:
        n = rng.choice((10_000, 100_000, MAX_BYTES, rng.randint(1, MAX_BYTES)))
        word = rng.choice(vocabulary or ("x",))
        doc = rng.choice(('[{"action": "%s"}]', '{"%s": 1}', '["%s"]', '"%s"', '{"steps": [{"pick": "%s"}]}',
                          '[{"%s": [[1, 2]]}]'))
        filler = (word * (n // max(1, len(word)) + 1))[:n] if rng.random() < 0.5 else rng.choice("a \u00e9,[") * (n // 2)
        return (doc % filler.replace('"', "'")).encode("utf-8")

    def wrapped(rng: random.Random) -> bytes:
        body = (tree(rng) if trees and rng.random() < 0.7 else rng.choice(raw)).decode("utf-8", "surrogatepass")
        form = rng.randrange(4)
        if form == 0:
            text = f"```json\n{body}\n```"
        elif form == 1:
            text = f"Here is the plan: {body} Let me know."
        elif form == 2:
            text = f"```\n{body}\n```\nor\n```json\n{body}\n```"
        else:
            text = body + " and " + body
        return text.encode("utf-8", "surrogatepass")

    parts: list[tuple[float, Generate]] = [(0.05, pick(raw)), (0.2, byte), (0.12, fresh), (0.08, deep), (0.05, long),
                                           (0.05, random_bytes)]
    if trees:
        parts.append((0.35, tree))
    if prose:
        parts.append((0.1, wrapped))
    return mixture(*parts)


def lines_inputs(seeds: Sequence[str], vocabulary: tuple[str, ...], *, sep: str = ",", max_lines: int = 20_000) -> Generate:
    """CSV or JSON-lines files: seeds, line and field edits, byte edits, tree edits of JSON lines, bytes.

    ``max_lines`` bounds the long files made by repeating a row (a stream of cases or
    commands is many inputs in one: keep it short there).
    """
    raw = tuple(s.encode("utf-8") for s in seeds)
    json_lines = [json.loads(line) for s in seeds for line in s.splitlines() if line.startswith("{")]

    def lines(rng: random.Random) -> bytes:
        return mutate_lines(rng, rng.choice(seeds), sep).encode("utf-8", "surrogatepass")

    def byte(rng: random.Random) -> bytes:
        return mutate_bytes(rng, rng.choice(raw), raw)

    def tree_line(rng: random.Random) -> bytes:
        base = rng.choice(seeds).splitlines()
        k = rng.randrange(len(base))
        v = mutate_tree(rng, rng.choice(json_lines), vocabulary) if rng.random() < 0.8 else json_text.value(rng, vocabulary)
        base[k] = json_text.dump(v)
        return "\n".join(base).encode("utf-8", "surrogatepass")

    def deep_line(rng: random.Random) -> bytes:
        return json_text.deep(rng).encode() + b"\n" + rng.choice(raw)

    def many(rng: random.Random) -> bytes:
        head, *body = rng.choice(seeds).splitlines() or [""]
        row = rng.choice(body) if body else head
        count = min(rng.choice((1000, 20_000)), max_lines, MAX_BYTES // (len(row.encode()) + 1))
        return "\n".join([head] + [row] * count).encode("utf-8")

    parts: list[tuple[float, Generate]] = [(0.05, pick(raw)), (0.4, lines), (0.3, byte), (0.05, random_bytes), (0.02, many)]
    if json_lines:
        parts += [(0.3, tree_line), (0.05, deep_line)]
    return mixture(*parts)
