"""Targets of the language agents: ``famhri command`` on stdin lines, and the command-agent answer reader.

- ``command``: the whole stdin of ``famhri command`` (JSON lines of
  ``{"text"}`` or ``{"words": [...]}``) through the embedded backend; exit 0 or 1
  is an answer, every output line must be JSON, and an embedded agent that
  crashed (its error says ``embedded agent failed``) counts as a traceback.
- ``command_answer``: :func:`famhri_rt.agents.command_answer.read_analysis` on an
  LLM's answer text; it never raises.
"""

from __future__ import annotations

import argparse
import functools
import json
import random

from .. import corpus
from ..mixes import json_inputs, lines_inputs
from ..target import InternalError, Target, first_lines, mixture, register
from ..workspace import Workspace, strict_json, strict_text, text_in, text_of


@functools.lru_cache(maxsize=1)
def _backend():  # type: ignore[no-untyped-def]
    from famhri_rt.agents import make_backend

    return make_backend("embedded")


def _feed_command(data: bytes, ws: Workspace) -> str:
    from famhri_rt.commands import command

    args = argparse.Namespace(words=None, text=None, categories=None, json=False, backend="embedded", replay=None,
                              base_url=None, model=None, timeout=None, record=None)
    out = strict_text()
    code = command.run(args, stdin=text_in(data), stdout=out, backend=_backend())  # the model loads once
    for line in text_of(out).splitlines():
        row = strict_json(line)
        if "embedded agent failed" in str(row.get("error", "")):
            raise InternalError(row["error"])
    if code not in (0, 1):
        raise AssertionError(f"famhri command exited {code}")
    return "answer" if code == 0 else "error"


def _text_lines(rng: random.Random) -> bytes:
    """Command text: known commands, shuffled, repeated or spliced with odd words, one JSON line each."""
    lines = []
    for _ in range(rng.choice((1, 1, 2, 3))):
        words = " ".join(rng.choice(corpus.COMMAND_TEXTS) for _ in range(rng.choice((1, 1, 2, 5)))).split()
        for _ in range(rng.randint(0, 4)):
            words.insert(rng.randint(0, len(words)), rng.choice(("", "\u200b", "it's", "'", "10", "-1e309", "nan",
                                                                 "cm", "\u00e9t\u00e9", "x" * rng.choice((50, 5000)))))
        if rng.random() < 0.1:
            words = words * rng.choice((20, 200))
        lines.append(json.dumps({"text": " ".join(words)}))
    return "\n".join(lines).encode("utf-8")


def _feed_answer(data: bytes, ws: Workspace) -> str:
    from famhri_rt.agents.command_answer import read_analysis
    from famhri_rt.agents.text_words import words_from_text

    words = words_from_text("put this cup on that plate")
    read = read_analysis(data.decode("utf-8", "replace"), words, ("cup", "plate", "fruit"))
    return "error" if isinstance(read, str) else "answer"


register(Target("command", "famhri command: JSON lines on stdin through the embedded agent (at most 20 lines)",
                first_lines(mixture((0.7, lines_inputs(corpus.COMMAND_LINES, corpus.COMMAND_VOCABULARY, max_lines=20)),
                                    (0.3, _text_lines)), 20),
                _feed_command, suffix=".jsonl", setup=_backend))
register(Target("command_answer", "command-agent answer reader (an LLM's JSON, both shapes)",
                json_inputs(corpus.COMMAND_ANSWERS, corpus.ANSWER_VOCABULARY, prose=True), _feed_answer, suffix=".txt",
                setup=lambda: __import__("famhri_rt.agents.command_answer")))
