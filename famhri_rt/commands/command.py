"""``famhri command``: the command agent on one command, or on JSON lines from stdin.

Input, one of: ``--words FILE`` (faster-whisper JSON, the paper's CSV, Aria's
``speech.csv``); ``--text "..."`` (each word 0.25 s, 0.05 s gaps, from 0.4 s);
otherwise JSON lines on stdin, each ``{"text": "...", "words": [{"word", "start",
"end"}, ...]}`` (``words`` may be left out: then the text is timed as with
``--text``). Each command prints ``{"targets": [...], "backend": ..., "latency_ms": ...}``
(stdin input or ``--json``), else a short table. A stdin line that cannot be
read, or whose command the agent could not analyse, prints ``{"error": "..."}``
and the others go on. Exit status: 0 when every command was analysed, 1 when
one failed, 2 for a usage or I/O error.
"""

from __future__ import annotations

import argparse
import json
import sys
from typing import IO, Any

from famhri_rt.agents import CommandAgent, CommandOutcome, SpokenWord, request_of
from famhri_rt.agents.backend import Backend
from famhri_rt.agents.command_input import CommandInputError, read_command_line
from famhri_rt.agents.errors import AgentError
from famhri_rt.agents.text_words import words_from_text
from famhri_rt.gaze.errors import GazeFormatError
from famhri_rt.gaze.words import read_words

from .agent_options import add_backend_arguments, backend_from


def register(subparsers: Any) -> None:
    """Add the ``command`` subcommand."""
    p = subparsers.add_parser("command", help="find the targets of a spoken command (command agent)",
                              description=__doc__.split("\n\n")[0])
    src = p.add_mutually_exclusive_group()
    src.add_argument("--words", metavar="FILE", help="words with timestamps (whisper JSON, word CSV, Aria speech.csv)")
    src.add_argument("--text", help="the command as text (synthetic timestamps)")
    p.add_argument("--categories", help="comma-separated scene categories (default cup,fruit,plate,pawn)")
    p.add_argument("--json", action="store_true", help="print JSON even for --words/--text")
    add_backend_arguments(p)
    p.set_defaults(func=run)


def outcome_json(outcome: CommandOutcome, backend: str) -> dict[str, Any]:
    """What one command prints: the targets, or the error."""
    if outcome.analysis is None:
        return {"error": outcome.error or "no analysis", "backend": backend, "attempts": outcome.attempts}
    return {**outcome.analysis.model_dump(mode="json"), "backend": backend, "latency_ms": round(outcome.latency_ms, 3)}


def _table(outcome: CommandOutcome, out: IO[str]) -> None:
    assert outcome.analysis is not None
    out.write(f"{'#':>2}  {'word':<10} {'index':>5}  {'window s':<13} {'noun':<12} {'category':<9} {'kind':<8} same_as\n")
    for k, t in enumerate(outcome.analysis.targets):
        out.write(f"{k:>2}  {t.word:<10} {t.index:>5}  {t.start:5.2f}-{t.end:<7.2f} {t.noun or '-':<12} {t.category:<9} "
                  f"{t.kind:<8} {'-' if t.same_as is None else t.same_as}\n")
    out.write(f"({len(outcome.analysis.targets)} targets, {outcome.latency_ms:.1f} ms)\n")


def _lines(stdin: IO[Any]) -> Any:
    """Input lines as bytes when the stream has them (each decoded on its own), else as text."""
    return getattr(stdin, "buffer", stdin)


def run(args: argparse.Namespace, stdin: IO[str] | None = None, stdout: IO[str] | None = None,
        backend: Backend | None = None) -> int:
    """Run the command agent as the options say (``backend``: an already-built one); returns the exit status."""
    stdin, stdout = stdin or sys.stdin, stdout or sys.stdout
    categories = [c.strip() for c in args.categories.split(",") if c.strip()] if args.categories else None
    try:
        backend = backend or backend_from(args)
        if args.words:
            single: list[SpokenWord] | None = [SpokenWord.of(w) for w in read_words(args.words)]
        elif args.text is not None:
            single = words_from_text(args.text)
        else:
            single = None
    except (GazeFormatError, AgentError, ValueError, OSError) as exc:
        sys.stderr.write(f"famhri command: {exc}\n")
        return 2
    agent = CommandAgent(backend)
    if single is not None:
        if not single:
            sys.stderr.write("famhri command: the command has no words\n")
            return 2
        outcome = agent.analyse(request_of(single, categories))
        if args.json or outcome.analysis is None:
            stdout.write(json.dumps(outcome_json(outcome, backend.name)) + "\n")
        else:
            _table(outcome, stdout)
        return 0 if outcome.ok else 1
    failed = False
    for n, line in enumerate(_lines(stdin), 1):
        if not line.strip():
            continue
        try:
            words = read_command_line(line, n)
        except CommandInputError as exc:
            result: dict[str, Any] = {"error": str(exc)}
        else:
            result = outcome_json(agent.analyse(request_of(words, categories)), backend.name)
        failed |= "error" in result
        stdout.write(json.dumps(result) + "\n")
        stdout.flush()
    return 1 if failed else 0
