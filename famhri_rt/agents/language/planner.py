"""The embedded planner: clauses, intents and referred targets compiled into DSL steps.

Input: the command's :class:`~.reading.Reading` (its clauses and their intents)
and the :class:`~famhri_rt.agents.contracts.PlanRequest` (the analysis, from any
backend, and what each target is in the robot view). Each analysis entry falls
in the clause that holds its word; its role there comes from the preposition in
front of it (destination: "on", "onto", "there"; source: "from"; companion:
"with", "using"). The plan starts with ``open_gripper`` and tracks what the
hand holds; per clause intent:

=======  =========================================================================
pick     pick + close_gripper the clause's object (lifted and held)
put/eat  for each (object, destination) pair: pick + close (unless held), put, open;
         objects before a destination go to it ("the mango and the apple on the plate")
pour     pick + close the source (the pourable target, a "from" one first), pour onto the destination
         (an "on"/"over" target, else another, else what was last put down); stays closed
swap     swap the two objects
show     move_to the target
move     move by the spoken distance along the spoken direction (default up), the clause's object picked first
turn     rotate by the spoken angle (+ = counter-clockwise; "clockwise", "right" negate), object picked first
=======  =========================================================================

When eating (or putting with no destination said), a receptacle of the scene
(a plate) is the destination whatever its preposition: "eat this off the
plate", "I will use the plate". A clause with no intent passes its targets on to the next clause that acts
("I want some fruit, I think this is better, I want to eat with the plate").
Distances are metres in the move frame (up, right, forward); angles degrees.
"""

from __future__ import annotations

from dataclasses import dataclass, field
from typing import Any

from ..contracts import PlanRequest, Referred
from .clauses import Clause, Token, lemma
from .lexicon import CLOCKWISE, COUNTER_CLOCKWISE, DIRECTIONS, FIRST_CLAUSE_WORDS
from .mentions import Mention, _phrase
from .reading import Reading

Step = dict[str, Any]

_VERB_DIRECTIONS = frozenset({"lift", "raise", "elevate"})
#: Verbs whose "up"/"down" is a particle, not a direction ("pick up", "put down", "set down").
_PARTICLE_VERBS = frozenset({"pick", "scoop", "put", "set", "sit", "lay", "grab", "take", "hold", "snatch"})


@dataclass
class _Arg:
    root: int  # analysis entry without same_as
    role: str
    kind: str
    category: str


@dataclass
class _State:
    steps: list[Step] = field(default_factory=lambda: [{"action": "open_gripper"}])
    holding: int | None = None
    last_put: int | None = None
    pending: list[int] = field(default_factory=list)
    pending_dests: list[_Arg] = field(default_factory=list)
    waiting_intent: str | None = None


def _target(request: PlanRequest, root: int) -> Any:
    ref: Referred = request.referred_of(root)
    return ref if isinstance(ref, str) else ref.model_dump(mode="json")


def _args(request: PlanRequest, tokens: list[Token], clause: Clause) -> list[_Arg]:
    a = request.analysis
    out = []
    for i, t in enumerate(a.targets):
        if not clause.holds(t.index) or t.index >= len(tokens):
            continue
        _, _, _, _, _, prep = _phrase(tokens, t.index, clause.first)
        role = "dest" if t.kind == "position" else Mention("noun", t.index, t.index, 0, prep=prep).role
        root = a.root(i)
        if not any(x.root == root and x.role == role for x in out):
            out.append(_Arg(root, role, t.kind, a.targets[root].category))
    return out


def _grasp(s: _State, request: PlanRequest, root: int) -> None:
    if s.holding == root:
        return
    if s.holding is not None:  # the hand is full: set the held object back down where it is
        s.steps.append({"action": "open_gripper"})
    s.steps += [{"action": "pick", "target": _target(request, root)}, {"action": "close_gripper"}]
    s.holding = root


def _release_at(s: _State, request: PlanRequest, root: int, dest: int) -> None:
    _grasp(s, request, root)
    s.steps += [{"action": "put", "target": _target(request, dest)}, {"action": "open_gripper"}]
    s.holding, s.last_put = None, root


def _pairs(request: PlanRequest, args: list[_Arg], carried: list[int]) -> list[tuple[int, int]]:
    """(object, destination) pairs: each destination takes the objects named since the last one, and
    objects named after the last destination go there too ("onto that plate, put the peach"). A "with"
    target is a destination only when it is a receptacle ("eat this with the plate", not "the kiwi with the mango")."""
    pairs, waiting, last = [], list(carried), None
    for x in args:
        if x.role == "dest" or (x.role == "with" and _receptacle(request, x.root)):
            pairs += [(o, x.root) for o in waiting]
            waiting, last = [], x.root
        elif x.kind == "object":
            waiting.append(x.root)
    if waiting and last is not None:
        pairs += [(o, last) for o in waiting]
    return pairs


def _in_order(clauses: list[Clause], tokens: list[Token]) -> list[Clause]:
    """The clauses in the order of their steps: one opened by "once", "when" or "after" goes before the one it
    follows, and a put goes before a pour said first (the pour needs the fruit on its plate)."""
    out = list(clauses)
    for k in range(1, len(out)):
        first = out[k].first
        after_that = first + 1 < len(tokens) and tokens[first + 1].text == "that"
        if tokens[first].text in FIRST_CLAUSE_WORDS and not after_that:
            out[k - 1], out[k] = out[k], out[k - 1]
        elif out[k - 1].intent == "pour" and out[k].intent in ("put", "eat"):
            out[k - 1], out[k] = out[k], out[k - 1]  # the cream goes on once the fruit is on the plate
    return out


def _pour_roles(request: PlanRequest, args: list[_Arg], carried: list[int], s: _State) -> tuple[int | None, int | None]:
    """(source, destination) of a pour: the pourable object named (a "from" one first, else the held one);
    the destination a "on"/"over"/"with" target, else another named one, else what was last put down."""
    pourable = [x.root for x in args if x.kind == "object" and _flag(request, x.root, "pourable")]
    source = next((x.root for x in args if x.role == "source" and x.root in pourable), None)
    if source is None:
        source = pourable[0] if pourable else s.holding
    others = [x for x in args if x.root != source]
    dest = next((x.root for x in others if x.role in ("dest", "with")), None)
    if dest is None:
        dest = next((x.root for x in others), None)
    if dest is None:
        dest = next((o for o in carried if o != source), s.last_put)
    return source, dest


def _receptacles_as_destinations(request: PlanRequest, args: list[_Arg], intent: str, more: bool) -> list[_Arg]:
    """Eating "off the plate" or "using" it, and "I will use the plate": a receptacle is where the food goes."""
    if intent == "eat":  # "tuck into that one": what is eaten is no destination unless it is a receptacle
        args = [_Arg(x.root, "patient", x.kind, x.category) if x.kind == "object" and x.role == "dest"
                and not _receptacle(request, x.root) else x for x in args]
    has_dest = any(x.role in ("dest", "with") for x in args)
    if has_dest and intent != "eat":
        return args
    others = [x for x in args if x.kind == "object" and not _receptacle(request, x.root)]
    if not (others or more):
        return args
    return [_Arg(x.root, "dest", x.kind, x.category) if x.kind == "object" and _receptacle(request, x.root) else x
            for x in args]


def _receptacle(request: PlanRequest, root: int) -> bool:
    return _flag(request, root, "receptacle")


def _flag(request: PlanRequest, root: int, flag: str) -> bool:
    """The scene flag (``receptacle``, ``pourable``, ``graspable``) of what target ``root`` refers to."""
    ref = request.referred_of(root)
    obj = request.scene.object(ref) if isinstance(ref, str) else None
    return obj is not None and bool(getattr(obj, flag))


def _offset(tokens: list[Token], clause: Clause, previous: Clause | None = None) -> dict[str, float] | None:
    """The clause's distance along the sum of its direction words (a lifting verb alone means up); a clause
    that gives only the distance takes the directions of the one before ("a bit to the left, say 8 cm")."""
    length = next((q.value for q in clause.quantities if q.kind == "length"), None)
    if length is None:
        return None
    words = _direction_words(tokens, clause)
    if previous is not None and not any(w in DIRECTIONS for w in words):
        words += _direction_words(tokens, previous)
    dirs = [DIRECTIONS[w] for w in words if w in DIRECTIONS and w not in _VERB_DIRECTIONS]
    dirs = dirs or [DIRECTIONS[w] for w in words if w in _VERB_DIRECTIONS] or [(1.0, 0.0, 0.0)]
    axis = [sum(d[k] for d in dirs) for k in range(3)]
    norm = sum(a * a for a in axis) ** 0.5 or 1.0
    up, right, forward = (round(length * a / norm, 4) + 0.0 for a in axis)
    return {"up": up, "right": right, "forward": forward}


def _direction_words(tokens: list[Token], clause: Clause) -> list[str]:
    """The clause's words, with a verb's particle dropped ("pick up") and "towards me" read as back."""
    out = []
    for i in range(clause.first, clause.last + 1):
        w, prev = tokens[i].text, tokens[i - 1].text if i > 0 else ""
        if w in ("up", "down") and lemma(prev) in _PARTICLE_VERBS:
            continue
        if w in ("me", "you") and prev in ("towards", "toward", "to"):
            w = "back" if w == "me" else "forward"
        out.append(w)
    return out


def _degrees(tokens: list[Token], clause: Clause) -> float:
    angle = next((q.value for q in clause.quantities if q.kind == "angle"), None)
    words = {tokens[i].text for i in range(clause.first, clause.last + 1)}
    if angle is None:
        angle = 180.0 if "around" in words else 90.0
    if words & CLOCKWISE or ("right" in words and not words & COUNTER_CLOCKWISE):
        angle = -angle
    return float(max(-180.0, min(180.0, angle)))


def compile_plan(request: PlanRequest, reading: Reading) -> list[Step]:
    """The steps of the plan (canonical JSON dicts) for ``request`` (see the module docstring)."""
    s = _State()
    tokens = reading.tokens
    ordered = _in_order(reading.clauses, tokens)
    for k, clause in enumerate(ordered):
        previous = ordered[k - 1] if k else None
        args = _args(request, tokens, clause)
        intent = clause.intent
        objects = [x.root for x in args if x.kind == "object" and x.role in ("patient", "source")]
        if intent is None:
            s.pending += [x.root for x in args if x.kind == "object" and (x.role in ("patient", "source") or (
                x.role == "with" and not _receptacle(request, x.root)))]  # "I'd go with that"
            s.pending_dests += [_Arg(x.root, "dest", x.kind, x.category) for x in args if x.role == "dest" or (
                x.role in ("with", "source") and _receptacle(request, x.root))]
            continue
        carried, s.pending = s.pending, []
        if intent in ("put", "eat"):
            args = _receptacles_as_destinations(request, args, intent, bool(carried) or s.holding is not None)
            if not any(x.role == "dest" for x in args):
                args = args + s.pending_dests
            s.pending_dests = []
            objects = [x.root for x in args if x.kind == "object" and x.role in ("patient", "source")]
            pairs = _pairs(request, args, carried or ([s.holding] if s.holding is not None and not objects else []))
            if not pairs:  # where to comes later ("I'll have that one, on this dish please"), or never
                s.pending, s.waiting_intent = carried + objects, intent
                continue
            for obj, dest in pairs:
                if obj == dest:
                    continue
                if _flag(request, obj, "pourable") and not _receptacle(request, dest) and _flag(request, dest, "graspable"):
                    _grasp(s, request, obj)  # "dump this one all over it": a cup onto a fruit is a pour
                    s.steps.append({"action": "pour", "target": _target(request, dest)})
                else:
                    _release_at(s, request, obj, dest)
        elif intent == "pick":
            pick = (carried + objects + [x.root for x in args if x.kind == "object"])[:1]
            if pick:
                _grasp(s, request, pick[0])
        elif intent == "pour":
            food = [x.root for x in args if x.kind == "object" and x.role == "patient"
                    and not _flag(request, x.root, "pourable") and not _receptacle(request, x.root)]
            plate = next((x.root for x in args if x.role in ("dest", "with") and _receptacle(request, x.root)), None)
            if food and plate is not None:  # "that one on the plate with cream from the mug over it": put, then pour
                _release_at(s, request, food[0], plate)
                args = [x for x in args if x.root != plate]
            source, dest = _pour_roles(request, args, carried, s)
            if source is None or dest is None:
                continue
            _grasp(s, request, source)
            s.steps.append({"action": "pour", "target": _target(request, dest)})
        elif intent == "swap":
            both = list(dict.fromkeys(carried + [x.root for x in args if x.kind == "object"]))
            if len(both) >= 2:
                s.steps.append({"action": "swap", "a": _target(request, both[0]), "b": _target(request, both[1])})
        elif intent == "show":
            target = (carried + [x.root for x in args])[:1]
            if target:
                s.steps.append({"action": "move_to", "target": _target(request, target[0])})
        elif intent in ("move", "turn"):
            obj = (carried + objects)[:1]
            if obj and s.holding != obj[0]:
                _grasp(s, request, obj[0])
            if intent == "move":
                offset = _offset(tokens, clause, previous)
                if offset is not None:
                    s.steps.append({"action": "move", "offset": offset})
            else:
                s.steps.append({"action": "rotate", "degrees": _degrees(tokens, clause)})
    _flush(s, request)
    return s.steps


def _flush(s: _State, request: PlanRequest) -> None:
    """At the end: objects still waiting go to destinations still waiting ("..., this one, on the plate please");
    something to eat with nowhere said is held up."""
    pairs = _pairs(request, s.pending_dests, s.pending) if s.pending_dests else []
    for obj, dest in pairs:
        if obj != dest:
            _release_at(s, request, obj, dest)
    if not pairs and s.pending and s.waiting_intent == "eat":
        _grasp(s, request, s.pending[0])
