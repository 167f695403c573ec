"""The chat messages a chat-completions backend sends for one :class:`~.backend.AgentRequest`.

- system: the agent's prompt, ``prompts/command.md`` or ``prompts/plan.md``
  (package data, read once with :mod:`importlib.resources` and cached);
- user: the request's input as one JSON document (:func:`command_input`,
  :func:`plan_input`): for the command agent the words with their 0-based
  index and time span (s) and the scene's categories; for the planning agent
  the command text, the targets with what each refers to in the robot view
  (an object id or ``{"table": [x, y]}``, m), the scene objects (id, category,
  centre and size in m, flags) and the table and workspace;
- on a regeneration (``attempt > 1``): the previous answer as an assistant
  message, when there was one, then a user message listing every feedback
  finding (code, JSON pointer, message, hint) and asking for a corrected answer.

The same request always gives the same messages. Nothing here raises for a
well-formed request; a missing prompt file (a broken install) raises
:class:`~.errors.AgentConfigError`.
"""

from __future__ import annotations

import json
from collections.abc import Sequence
from functools import lru_cache
from importlib import resources
from typing import Any

from .backend import AgentName, AgentRequest
from .contracts import STUFF, TABLE, CommandRequest, PlanRequest
from .errors import AgentConfigError

Message = dict[str, str]

#: Decimals kept for lengths (m) in the rendered scene: 0.1 mm.
_DECIMALS = 4


@lru_cache(maxsize=None)
def prompt_text(agent: AgentName) -> str:
    """The system prompt of ``agent`` ("command" or "plan"), read once from the package."""
    name = {"command": "command.md", "plan": "plan.md"}.get(agent)
    if name is None:
        raise AgentConfigError(f"no prompt for agent {agent!r}; expected 'command' or 'plan'")
    try:
        return resources.files("famhri_rt.agents").joinpath("prompts", name).read_text(encoding="utf-8").strip()
    except OSError as exc:
        raise AgentConfigError(f"cannot read the {agent} prompt famhri_rt/agents/prompts/{name}: {exc}") from None


def _r(values: Sequence[float]) -> list[float]:
    return [round(float(v), _DECIMALS) for v in values]


def command_input(request: CommandRequest) -> dict[str, Any]:
    """The command agent's input as plain JSON: the text, the indexed words with times (s), the categories."""
    return {
        "command": request.text,
        "words": [{"index": i, "word": w.word, "start": w.start, "end": w.end} for i, w in enumerate(request.words)],
        "categories": list(request.scene_categories()),
        "also_allowed": {STUFF: "only a pronoun or 'one' refers to the target", TABLE: "a place on the table"},
    }


def plan_input(request: PlanRequest) -> dict[str, Any]:
    """The planning agent's input as plain JSON: command, targets with what they refer to, the scene."""
    targets = []
    for i, t in enumerate(request.analysis.targets):
        referred = request.referred_of(i)
        entry: dict[str, Any] = {"entry": i, "word": t.word, "noun": t.noun, "category": t.category, "kind": t.kind,
                                 "refers_to": referred if isinstance(referred, str) else referred.model_dump(mode="json")}
        if t.same_as is not None:
            entry["same_as"] = t.same_as
        targets.append(entry)
    scene = request.scene
    objects = [{"id": o.id, "category": o.category, "shape": o.shape, "position": _r(o.position), "size": _r(o.size),
                "yaw": round(o.yaw, _DECIMALS), "graspable": o.graspable, "receptacle": o.receptacle,
                "pourable": o.pourable} for o in scene.objects]
    rendered: dict[str, Any] = {"table_height": scene.table_height,
                                "workspace": {"min": _r(scene.workspace.min), "max": _r(scene.workspace.max)},
                                "objects": objects}
    if scene.gripper is not None:
        rendered["gripper"] = scene.gripper.model_dump(mode="json")
    return {"command": request.text, "targets": targets, "scene": rendered}


def user_content(request: AgentRequest) -> str:
    """The first user message: what the agent is asked, then its input as JSON."""
    if request.agent == "command":
        assert isinstance(request.input, CommandRequest)
        head = 'Find the targets of this command. Answer with one JSON object {"targets": [...]}.'
        body = command_input(request.input)
    else:
        assert isinstance(request.input, PlanRequest)
        head = 'Write the plan for this command. Answer with one JSON object {"steps": [...]}.'
        body = plan_input(request.input)
    return f"{head}\n\n{json.dumps(body, ensure_ascii=False)}"


def _finding(d: dict[str, Any]) -> str:
    where = d.get("pointer")
    line = f"- {d.get('code', '?')}" + (f" at {where}" if where else "") + f": {d.get('message', '')}"
    hint = d.get("hint")
    return line + (f" (hint: {hint})" if hint else "")


def feedback_content(request: AgentRequest) -> str:
    """The regeneration message: every finding on one line, and what to answer."""
    shape = '{"targets": [...]}' if request.agent == "command" else '{"steps": [...]}'
    lines = "\n".join(_finding(d) for d in request.feedback)
    return (f"Your previous answer was rejected (attempt {request.attempt - 1}). The findings, each with its code, "
            f"JSON pointer, message and hint:\n{lines}\n\nFix every finding and answer again with the whole "
            f"corrected answer: one JSON object {shape}, nothing else.")


def messages_for(request: AgentRequest) -> list[Message]:
    """The chat messages of ``request``: system prompt, input and, on a regeneration, answer and findings."""
    messages: list[Message] = [{"role": "system", "content": prompt_text(request.agent)},
                               {"role": "user", "content": user_content(request)}]
    if request.attempt > 1 and request.previous is not None:
        messages.append({"role": "assistant", "content": request.previous})
    if request.attempt > 1 and request.feedback:
        messages.append({"role": "user", "content": feedback_content(request)})
    return messages
