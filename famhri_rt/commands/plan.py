"""``famhri plan``: the planning agent on JSON lines from stdin, against one scene.

Each line: ``{"text": "...", "words"?: [...], "targets": [...as famhri command
prints...], "referred": ["fruit_1", {"table": [0.5, -0.1]}, ...]}`` with one
``referred`` item per target without ``same_as``, in order. Each prints
``{"plan": {"steps": [...]}, "verified": true, "attempts": n, "diagnostics": [...],
"latency_ms": ...}``, or ``"plan": null, "verified": false`` with the last
diagnostics and ``"failure": "no executable plan"``. A line that cannot be read
prints ``{"error": "..."}``. The kinematic pass (FAM401-404) runs unless
``--no-kinematic``. Exit status: 0 when every line gave a verified plan, 1
otherwise, 2 for a usage or I/O error.
"""

from __future__ import annotations

import argparse
import json
import sys
from typing import IO, Any

from pydantic import ValidationError

from famhri_rt.agents import CommandAnalysis, PlanningAgent, PlanRequest
from famhri_rt.agents.errors import AgentError
from famhri_rt.dsl.scene import Scene
from famhri_rt.dsl.scene_io import load_scene

from .agent_options import add_backend_arguments, backend_from


def register(subparsers: Any) -> None:
    """Add the ``plan`` subcommand."""
    p = subparsers.add_parser("plan", help="write verified plans for analysed commands (planning agent, JSON lines)",
                              description=__doc__.split("\n\n")[0])
    p.add_argument("--scene", required=True, help="scene JSON (as famhri scene prints, or examples/scene.json)")
    p.add_argument("--no-kinematic", action="store_true", help="skip the kinematic pass FAM401-404")
    add_backend_arguments(p)
    p.set_defaults(func=run)


def request_from(line: str, scene: Scene) -> PlanRequest:
    """A :class:`PlanRequest` from one input line (raises ``ValueError``/``ValidationError``)."""
    data = json.loads(line)
    if not isinstance(data, dict):
        raise ValueError("expected an object {\"text\", \"targets\", \"referred\"}")
    text = data.get("text")
    if not isinstance(text, str) or not text.strip():
        words = data.get("words")
        if not isinstance(words, list) or not words:
            raise ValueError("needs a non-empty 'text' (or 'words')")
        text = " ".join(str(w.get("word", "")).strip() for w in words if isinstance(w, dict))
    analysis = CommandAnalysis.model_validate({"targets": data.get("targets", [])})
    return PlanRequest(text=text, analysis=analysis, referred=data.get("referred", []), scene=scene)


def run(args: argparse.Namespace, stdin: IO[str] | None = None, stdout: IO[str] | None = None) -> int:
    """Plan every stdin line against ``--scene``; returns the exit status."""
    stdin, stdout = stdin or sys.stdin, stdout or sys.stdout
    try:
        scene = load_scene(args.scene)
        agent = PlanningAgent(backend_from(args), kinematic=not args.no_kinematic)
    except (AgentError, ValueError, OSError) as exc:  # the scene loader's errors are ValueErrors with the file
        sys.stderr.write(f"famhri plan: {exc}\n")
        return 2
    status = 0
    for n, line in enumerate(stdin, 1):
        if not line.strip():
            continue
        try:
            result: dict[str, Any] = agent.plan(request_from(line, scene)).to_json()
        except ValidationError as exc:
            e = exc.errors()[0]
            where = ".".join(str(p) for p in e["loc"])
            msg = str(e["msg"]).removeprefix("Value error, ")
            result = {"error": f"line {n}: {where + ': ' if where else ''}{msg}"}
        except json.JSONDecodeError as exc:
            result = {"error": f"line {n}: invalid JSON: {exc.msg} at column {exc.colno}"}
        except ValueError as exc:
            result = {"error": f"line {n}: {exc}"}
        if not result.get("verified"):
            status = 1
        stdout.write(json.dumps(result) + "\n")
        stdout.flush()
    return status
