"""The paper's command-processing baselines, each plugged into the same pipeline as the full method.

SPEC.md, ablation (success on rule-based | fuzzy commands): keyword trigger
0.94 | 0, fixed window N=3 0.81 | 0.79, behaviour-tree planner 0.94 | 0, full
0.98 | 0.91 (:data:`PAPER_ABLATION`). Here (:func:`make_agents`):

- ``keyword``: :class:`KeywordCommandAgent` replaces the command agent. Only
  when an action keyword (:data:`KEYWORDS`) is spoken, it lists a target for
  every exact category noun of the scene (``lexicon.CATEGORY_NOUNS``, "this
  plate" at the noun), every "this"/"that" without a noun (``stuff``) and every
  "here"/"there" (a table position); no pronoun resolution, no grounding of
  unknown names, no merging. Else it lists none.
- ``fixed3``: :class:`FixedWindowCommandAgent` wraps the command agent: each
  target's gaze window dt becomes the ``n`` (3) words before its word, ``start``
  = start of word ``index - n``, ``end`` = start of the word itself (the
  pipeline reads the mention's window with
  :func:`famhri_rt.interaction.gaze_window.mention_words`).
- ``tree``: :class:`TreePlanner` replaces the planning agent: one fixed tree per
  action keyword, clause by clause ("then" starts a clause), fed with the
  clause's referred objects in order: pick/grab -> open, pick, close;
  put/place -> (open, pick, close, put(last), open) for each object before the
  last; pour -> open, pick(source), close, pour(next referred, else the last put
  object); swap -> open, swap; lift -> move up by the spoken length (default
  0.10 m); turn -> rotate by the spoken angle (default 90 degrees). No keyword:
  no plan. The plan goes through the same verifier (static and kinematic).
- ``full``: the agents as they are.

"show" is not a keyword: the paper's fuzzy rows include "show me the <object>"
and its keyword baselines score 0 on fuzzy commands (pass ``keywords`` to add it).
"""

from __future__ import annotations

import json
import time
from collections.abc import Iterable
from typing import Any

from famhri_rt.agents import STUFF, TABLE, CommandAgent, PlanningAgent
from famhri_rt.agents.contracts import CommandAnalysis, CommandOutcome, CommandRequest, PlanOutcome, PlanRequest, TargetMention
from famhri_rt.agents.language.lexicon import CATEGORY_NOUNS
from famhri_rt.agents.language.quantities import find_quantities
from famhri_rt.agents.planning_agent import NO_EXECUTABLE_PLAN, needs_regeneration
from famhri_rt.agents.text_words import words_from_text
from famhri_rt.gaze.words import clean_word

ABLATIONS: tuple[str, ...] = ("full", "keyword", "fixed3", "tree")
#: The paper's success on (rule-based, fuzzy) commands.
PAPER_ABLATION: dict[str, tuple[float, float]] = {"keyword": (0.94, 0.0), "fixed3": (0.81, 0.79), "tree": (0.94, 0.0),
                                                  "full": (0.98, 0.91)}
#: Action keywords of the keyword trigger and the behaviour trees.
KEYWORDS: frozenset[str] = frozenset("pick put place pour swap grab lift turn".split())
CLAUSE_WORDS = frozenset({"then", "afterwards", "finally"})
Step = dict[str, Any]


def _tokens(words: Iterable[Any]) -> list[str]:
    return [clean_word(w.word).lower() for w in words]


class KeywordCommandAgent:
    """A keyword-trigger command agent (see the module docstring); never raises."""

    def __init__(self, keywords: frozenset[str] = KEYWORDS) -> None:
        self.keywords = keywords

    def analyse(self, request: CommandRequest) -> CommandOutcome:
        """Targets for exact nouns and deictic words when an action keyword is spoken, else none."""
        t0 = time.perf_counter()
        tokens = _tokens(request.words)
        nouns = {n: c for c in request.scene_categories() for n in CATEGORY_NOUNS.get(c, ())}
        targets: list[TargetMention] = []
        if self.keywords & set(tokens):
            for k, tok in enumerate(tokens):
                w = request.words[k]
                if tok in nouns:
                    category, kind, noun = nouns[tok], "object", tok
                elif tok in ("this", "that") and not (k + 1 < len(tokens) and tokens[k + 1] in nouns):
                    category, kind, noun = STUFF, "object", None
                elif tok in ("here", "there"):
                    category, kind, noun = TABLE, "position", None
                else:
                    continue
                targets.append(TargetMention(word=tok, index=k, start=w.start, end=w.end, noun=noun, category=category,
                                             kind=kind))  # type: ignore[arg-type]
        return CommandOutcome(analysis=CommandAnalysis(targets=targets), attempts=1,
                              latency_ms=(time.perf_counter() - t0) * 1e3)


class FixedWindowCommandAgent:
    """The command agent with each target's window moved to the ``n`` words before its word (s)."""

    def __init__(self, inner: CommandAgent, n: int = 3) -> None:
        self.inner, self.n = inner, n

    def analyse(self, request: CommandRequest) -> CommandOutcome:
        """The inner analysis, windows ``[start(index - n), start(index)]``; a first word keeps its own."""
        out = self.inner.analyse(request)
        if out.analysis is None:
            return out
        words = request.words
        moved = [t if t.index == 0 else t.model_copy(update={"start": words[max(0, t.index - self.n)].start,
                                                             "end": words[t.index].start})
                 for t in out.analysis.targets]
        return out.model_copy(update={"analysis": CommandAnalysis(targets=moved)})


def tree_steps(request: PlanRequest, keywords: frozenset[str] = KEYWORDS) -> list[Step] | None:
    """The behaviour trees' steps for ``request`` (see the module docstring), ``None`` without a keyword."""
    tokens = _tokens(words_from_text(request.text))
    a = request.analysis
    refs = [(a.targets[i].index, r if isinstance(r, str) else r.model_dump(mode="json"))
            for i, r in zip(a.distinct(), request.referred)]
    bounds = [0] + [k for k, t in enumerate(tokens) if t in CLAUSE_WORDS] + [len(tokens)]
    steps: list[Step] = []
    holding: Any = None
    last_put: Any = None
    for lo, hi in zip(bounds, bounds[1:]):
        mine = [r for idx, r in refs if lo <= idx < hi]
        quantities = find_quantities(tokens[lo:hi])
        for kw in (t for t in tokens[lo:hi] if t in keywords):
            if kw in ("pick", "grab") and mine:
                holding = mine.pop(0)
                steps += [{"action": "open_gripper"}, {"action": "pick", "target": holding}, {"action": "close_gripper"}]
            elif kw in ("put", "place") and mine:
                dest, objects = mine[-1], mine[:-1] or ([holding] if holding is not None else [])
                for obj in objects:
                    if obj != holding:
                        steps += [{"action": "open_gripper"}, {"action": "pick", "target": obj},
                                  {"action": "close_gripper"}]
                    steps += [{"action": "put", "target": dest}, {"action": "open_gripper"}]
                    holding, last_put = None, obj
                mine = []
            elif kw == "pour" and (mine or holding is not None):
                source = mine.pop(0) if mine else holding
                onto = mine.pop(0) if mine else last_put
                if source != holding:
                    steps += [{"action": "open_gripper"}, {"action": "pick", "target": source}, {"action": "close_gripper"}]
                holding = source
                steps.append({"action": "pour", "target": onto})
            elif kw == "swap" and len(mine) >= 2:
                steps += [{"action": "open_gripper"}, {"action": "swap", "a": mine[0], "b": mine[1]}]
                mine = mine[2:]
            elif kw in ("lift", "turn"):
                if holding is None and mine:
                    holding = mine.pop(0)
                    steps += [{"action": "open_gripper"}, {"action": "pick", "target": holding},
                              {"action": "close_gripper"}]
                q = next((x.value for x in quantities if x.kind == ("length" if kw == "lift" else "angle")), None)
                steps.append({"action": "move", "offset": {"up": q or 0.10, "right": 0.0, "forward": 0.0}} if kw == "lift"
                             else {"action": "rotate", "degrees": q or 90.0})
            elif kw == "show" and mine:
                steps.append({"action": "move_to", "target": mine.pop(0)})
    return steps or None


class TreePlanner:
    """A behaviour-tree planner verified like the planning agent (``checker.check``); one call, no regeneration."""

    def __init__(self, checker: PlanningAgent, keywords: frozenset[str] = KEYWORDS) -> None:
        self.checker, self.keywords = checker, keywords

    def plan(self, request: PlanRequest) -> PlanOutcome:
        """The trees' plan for ``request`` if it verifies, else "no executable plan"."""
        t0 = time.perf_counter()
        steps = tree_steps(request, self.keywords)
        if steps is None:
            return PlanOutcome(plan=None, verified=False, attempts=1, failure="no action keyword, so no behaviour tree",
                               latency_ms=(time.perf_counter() - t0) * 1e3)
        result, kin_ms = self.checker.check(json.dumps({"steps": steps}), request)
        diags = [d.as_dict() for d in result.diagnostics]
        ms = (time.perf_counter() - t0) * 1e3
        if result.plan is not None and not needs_regeneration(result.diagnostics):
            return PlanOutcome(plan=result.plan.model_dump(mode="json"), verified=True, attempts=1, diagnostics=diags,
                               latency_ms=ms, kinematic_ms=kin_ms, typed=result.plan)
        return PlanOutcome(plan=None, verified=False, attempts=1, diagnostics=diags, failure=NO_EXECUTABLE_PLAN,
                           latency_ms=ms, kinematic_ms=kin_ms)


def make_agents(ablation: str = "full", backend: str = "embedded") -> Any:
    """A :class:`famhri_rt.trial.Agents` with the ablation's command agent or planner in place."""
    from famhri_rt.trial import Agents

    if ablation not in ABLATIONS:
        raise ValueError(f"unknown ablation {ablation!r}; choose one of {', '.join(ABLATIONS)}")
    agents = Agents(backend)
    if ablation == "keyword":
        agents.command = KeywordCommandAgent()  # type: ignore[assignment]
    elif ablation == "fixed3":
        agents.command = FixedWindowCommandAgent(agents.command)  # type: ignore[assignment]
    elif ablation == "tree":
        agents.planning = TreePlanner(agents.planning)  # type: ignore[assignment]
    return agents
